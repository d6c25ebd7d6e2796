// ccflutter run: a config (one case) or a study, through the cache, into one HDF5 result file.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <regex>

#include <fmt/format.h>

#include "commands.hpp"
#include "process.hpp"
#include "ccflutter/io/files.hpp"
#include "ccflutter/study/adaptive.hpp"
#include "ccflutter/study/mpi_runner.hpp"
#include "ccflutter/study/plan_checks.hpp"
#include "ccflutter/study/runner.hpp"

namespace ccflutter::cli {

namespace {

struct RunArgs {
  std::string file, output, shard, cache = "results/.cache", depfile;
  std::vector<std::string> sets;
  int threads = 0;
  bool force = false, dry_run = false, quiet = false, verbose = false, no_cache = false;
};

/// Progress on stderr: one updating line on a terminal, a plain line every few seconds otherwise.
class Progress {
 public:
  Progress(bool quiet, bool verbose) : quiet_(quiet), verbose_(verbose), tty_(::isatty(2)) {}

  void started(int total, int to_run) {
    total_ = total;
    to_run_ = to_run;
    cached_ = total - to_run;
    start_ = last_ = std::chrono::steady_clock::now();
    if (!quiet_)
      std::cerr << fmt::format("{} cases: {} to run, {} cached\n", total, to_run, cached_);
  }

  void finished(const study::PlannedCase& p, const stability::CaseResult& r, double seconds) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    const bool failed = r.status != stability::CaseStatus::Ok;
    if (failed) ++failed_;
    // -q silences progress, never errors: a failed case always gets its line with the reason.
    if (failed || (verbose_ && !quiet_)) {
      clear_line();
      std::cerr << fmt::format("case {} {}: {} in {:.2f} s{}{}\n", p.index, p.id,
                               stability::to_string(r.status), seconds,
                               r.message.empty() ? "" : " (" + r.message + ")",
                               r.status == stability::CaseStatus::Ok && verbose_
                                   ? fmt::format(" [{} knots, {} eigen solves, {} eigen steps]",
                                                 r.solver.knots, r.solver.eigen_solves,
                                                 r.solver.eigen_steps)
                                   : "");
    }
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    if (tty_ || std::chrono::duration<double>(now - last_).count() >= 5.0 || done_ == to_run_) {
      last_ = now;
      line(now);
    }
  }

  void warning(const std::string& text) {
    std::lock_guard<std::mutex> lock(mutex_);
    clear_line();
    std::cerr << "warning: " << text << '\n';
  }

  void end() {
    if (tty_ && !quiet_ && drawn_) std::cerr << '\n';
  }

 private:
  void clear_line() {
    if (tty_ && drawn_) std::cerr << "\r\033[K";
  }

  void line(std::chrono::steady_clock::time_point now) {
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double eta = done_ > 0 ? elapsed / done_ * (to_run_ - done_) : 0.0;
    const int percent = to_run_ > 0 ? 100 * done_ / to_run_ : 100;
    const std::string text = fmt::format("[{}/{}] {}%, ETA {:.0f} s, failed {}", done_, to_run_,
                                         percent, eta, failed_);
    if (tty_) {
      std::cerr << "\r\033[K" << text << std::flush;
      drawn_ = true;
    } else {
      std::cerr << text << '\n';
    }
  }

  bool quiet_, verbose_, tty_;
  bool drawn_ = false;
  int total_ = 0, to_run_ = 0, cached_ = 0, done_ = 0, failed_ = 0;
  std::chrono::steady_clock::time_point start_, last_;
  std::mutex mutex_;
};

// Largest -j: more threads than this is a typo, not a machine (each thread holds a case).
constexpr int kMaxThreads = 1024;

void parse_shard(const std::string& text, study::RunOptions& o) {
  std::smatch m;
  if (!std::regex_match(text, m, std::regex(R"(([0-9]{1,9})/([0-9]{1,9}))")))
    throw InputError(Diagnostic{"", 0, 0, "--shard",
                                fmt::format("'{}' must be I/N, whole numbers with 0 <= I < N <= {}",
                                            text, study::kMaxCases)});
  const long index = std::stol(m[1]), count = std::stol(m[2]);
  if (count < 1 || count > static_cast<long>(study::kMaxCases) || index >= count)
    throw InputError(Diagnostic{
        "", 0, 0, "--shard",
        fmt::format("'{}': need 0 <= I < N <= {} (case i runs on shard i mod N)", text,
                    study::kMaxCases)});
  o.shard_index = static_cast<int>(index);
  o.shard_count = static_cast<int>(count);
}

/// The make rule of the output and its inputs; written atomically (checked like the output).
void write_depfile(const std::string& path, const std::string& output,
                   const study::LoadedStudy& s) {
  const auto inputs = study::input_files(s);
  std::string text = output + ":";
  for (const auto& f : inputs) text += " \\\n  " + f;
  text += "\n";
  for (const auto& f : inputs) text += f + ":\n";  // a deleted input does not break make
  io::write_file_atomically(path, text);
}

/// -o and --depfile checked before anything is computed: not inputs, not each other, regular
/// files or nothing, in writable folders (`probe` false: only look, for a dry run).
void check_outputs(const RunArgs& a, const study::RunOptions& o, const study::LoadedStudy& loaded,
                   bool probe) {
  if (a.depfile.empty()) return;
  io::check_output_path(a.depfile, "depfile", "--depfile", study::input_files(loaded), probe);
  const auto out = io::file_id(o.output), dep = io::file_id(a.depfile);
  if (o.output == a.depfile || (out && dep && *out == *dep))
    throw InputError(Diagnostic{"", 0, 0, "--depfile",
                                fmt::format("'{}' is also the result file (-o)", a.depfile)});
}

/// A worker rank of an MPI run (rank > 0): load the same study, compute the cases rank 0 hands
/// out (-j threads, default 1). Prints nothing: rank 0 reports everything, its exit code is the job's.
int serve_mpi(const RunArgs& a, const study::mpi::Session& mpi) {
  set_graceful(true);  // a signal stops rank 0 handing out work; a worker finishes its case
  try {
    study::InputCache cache;
    std::optional<study::LoadedStudy> loaded;
    std::string error;
    try {
      loaded.emplace(study::load_and_validate(a.file, a.sets, cache));
    } catch (const InputError& e) {
      for (const auto& d : e.diagnostics()) error += (error.empty() ? "" : "\n") + d.str();
    } catch (const std::exception& e) {
      error = describe(e);
    }
    study::mpi::serve(mpi, loaded ? &*loaded : nullptr, error, cache, a.threads > 0 ? a.threads : 1);
  } catch (...) {
    return kInternalError;
  }
  return kOk;
}

int run(const RunArgs& a, const std::string& command_line) {
  // Under mpirun with K > 1 ranks (MPI build): rank 0 plans, hands out cases and writes the files,
  // the other ranks compute. With K = 1, or not under an MPI launcher: the threaded runner.
  study::mpi::Session mpi;
  if (mpi.size() > 1 && mpi.rank() != 0) return study::mpi::enabled() ? serve_mpi(a, mpi) : kOk;
  std::optional<study::mpi::Coordinator> coordinator;  // destroyed before mpi: releases workers
  if (mpi.size() > 1) {
    if (study::mpi::enabled())
      coordinator.emplace(mpi);
    else if (!a.quiet)
      std::cerr << fmt::format("warning: this ccflutter is built without MPI (CCFLUTTER_MPI=OFF): "
                               "rank 0 runs the study with threads, the other {} ranks do nothing\n",
                               mpi.size() - 1);
  }
  set_interrupt_note(" while planning: nothing was run");
  study::InputCache cache;
  const auto loaded = study::load_and_validate(a.file, a.sets, cache);
  if (coordinator) {
    const auto problems = coordinator->worker_problems();
    for (const auto& p : problems) std::cerr << "ccflutter: " << p << '\n';
    if (!problems.empty()) {
      std::cerr << "ccflutter: not every MPI rank can load the study; nothing was run\n";
      return kInternalError;
    }
  }
  study::RunOptions o;
  o.threads = a.threads;
  o.force = a.force;
  o.cache_dir = a.no_cache ? "" : a.cache;
  o.output = a.output.empty() ? "results/" + loaded.study.name + ".h5" : a.output;
  o.command_line = command_line;
  if (!a.shard.empty()) parse_shard(a.shard, o);
  study::check_run_outputs(loaded, o, !a.dry_run);
  check_outputs(a, o, loaded, !a.dry_run);
  // search: and refine: studies plan round by round (study/adaptive.hpp): the dry run shows round 1
  const bool adaptive = loaded.study.adaptive != nullptr;
  if (adaptive) {  // the study key of its sweep (merge compares the shards'); no cache look-ups
    study::RunOptions keys_only = o;
    keys_only.cache_dir.clear();
    study::plan_study(loaded, keys_only, cache, &o.study_key);
  }
  const auto plan = adaptive ? study::plan_adaptive(loaded, o, cache)
                             : study::plan_study(loaded, o, cache, &o.study_key);
  // Cases of this shard that will fail for a reason the config shows (study/plan_checks.hpp); of
  // a search or refine study, the sweep's cases its evaluations are made from.
  std::vector<study::CaseProblem> problems;
  if (adaptive) {
    for (std::size_t i = 0; i < loaded.study.cases.size(); ++i)
      if (auto problem = study::case_problem(loaded.study.cases[i], loaded.configs[i]))
        problems.push_back(std::move(*problem));
  } else {
    for (const auto& p : plan)
      if (auto problem = study::case_problem(loaded.study.cases.at(p.index), loaded.configs.at(p.index)))
        problems.push_back(std::move(*problem));
  }

  if (a.dry_run) {
    int to_run = 0;
    for (const auto& p : plan) {
      std::cout << fmt::format("{} {} {} {}\n", p.index, p.id, p.key, study::to_string(p.source));
      to_run += p.run;
    }
    std::cout << fmt::format("{} cases: {} to run, {} cached\n", plan.size(), to_run,
                             plan.size() - to_run);
    if (adaptive) std::cout << "(the first round of a search/refine study: later rounds follow from its outcomes)\n";
    if (!problems.empty()) study::throw_plan_problems(problems, plan.size());  // exit 2
    return kOk;
  }
  // A run computes the study anyway (the other cases' results are kept; these fail, exit 1),
  // but says so first, -q or not.
  for (const auto& p : problems) std::cerr << "warning: " << p.diagnostic.str() << '\n';
  if (!problems.empty())
    std::cerr << fmt::format("warning: {} of {} case(s) will fail for a reason the config shows "
                             "(ccflutter validate lists them); computing the study anyway\n",
                             problems.size(), plan.size());
  if (!a.depfile.empty()) write_depfile(a.depfile, o.output, loaded);

  // From here a signal stops the run at the next case; the completed cases are written.
  set_interrupt_note(" again: the result file being written was abandoned (completed cases are in the cache)");
  set_graceful(true);
  Progress progress(a.quiet, a.verbose);
  study::RunObserver observer;
  observer.started = [&](int total, int to_run) { progress.started(total, to_run); };
  observer.finished = [&](const study::PlannedCase& p, const stability::CaseResult& r, double s) {
    progress.finished(p, r, s);
  };
  observer.warning = [&](const std::string& w) { progress.warning(w); };
  if (adaptive && coordinator && !a.quiet)
    std::cerr << "warning: a search/refine study runs its rounds with threads on rank 0\n";
  const auto report = adaptive      ? study::run_adaptive(loaded, o, cache, stop_flag(), observer)
                      : coordinator ? coordinator->run(loaded, plan, o, stop_flag(), observer)
                                    : study::run_study(loaded, plan, o, stop_flag(), observer);
  progress.end();
  if (!a.quiet)
    std::cerr << fmt::format("{} cases: {} computed, {} cached, {} failed{} -> {}\n", report.cases,
                             report.computed, report.cached, report.failed,
                             report.interrupted ? ", INTERRUPTED (complete=false)" : "", o.output);
  if (stop_flag().load())  // even after every case: the user asked to stop, scripts must see it
    std::cerr << fmt::format("ccflutter: interrupted by {}: the completed cases are kept\n",
                             received_signal_name());
  if (report.abandoned > 0) {
    // Worker threads are still inside the abandoned cases, using `loaded` and `plan`: end the
    // process without destroying them (the result file, manifest and cache are written).
    const std::string problem = standard_output_problem();
    std::cerr << std::flush;
    std::_Exit(problem.empty() ? kInterrupted : kInternalError);
  }
  if (report.interrupted || stop_flag().load()) return kInterrupted;
  return report.failed > 0 ? kCasesFailed : kOk;
}

std::string joined_command_line(CLI::App& app) {
  (void)app;
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (auto& ch : all)
    if (ch == '\0') ch = ' ';
  while (!all.empty() && all.back() == ' ') all.pop_back();
  return all;
}

Command add_run(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "run", "Run a config (one case) or a study: root loci, crossings and damping into HDF5");
  auto a = std::make_shared<RunArgs>();
  sub->add_option("STUDY", a->file, "aircraft config or study YAML")->required();
  sub->add_option("-o,--output", a->output, "result file (default results/<study>.h5)");
  sub->add_option("-j,--threads", a->threads, "worker threads (default 0: all cores)")
      ->check(CLI::Range(0, kMaxThreads));
  sub->add_flag("--force", a->force, "recompute cached cases");
  sub->add_flag("--dry-run", a->dry_run,
                "print 'INDEX ID KEY NEW|CACHED|CHANGED' per case and the totals, run nothing; "
                "exit 2 listing the cases that will fail (as validate does)");
  sub->add_option("--shard", a->shard, "I/N: run only cases with index mod N == I (join with merge)");
  sub->add_option("--cache", a->cache, "cache folder, one file per case key")
      ->capture_default_str();
  sub->add_flag("--no-cache", a->no_cache, "neither read nor write the cache");
  sub->add_option("--set", a->sets, "override key.path=value (a YAML value) in every case");
  sub->add_option("--depfile", a->depfile, "write a make dependency file of the inputs");
  sub->add_flag("-q,--quiet", a->quiet, "no progress output (failed cases and warnings still print)");
  sub->add_flag("-v,--verbose", a->verbose, "a line per finished case");
  sub->footer(
      "Cases that will fail for a reason the config shows (an airspeed below the compressible\n"
      "model's normal Mach 0.05, C_mu or Mach off the airfoil table) are listed before the run.\n"
      "Exit codes: 0 ok, 1 some cases failed (file written, cases marked), 2 invalid input,\n"
      "3 internal or I/O error, 130 interrupted (completed cases kept in the cache and in the\n"
      "output file, marked complete=false).");
  return {sub, [a, &app] { return run(*a, joined_command_line(app)); }};
}

}  // namespace

const bool run_registered = register_command(20, add_run);

}  // namespace ccflutter::cli
