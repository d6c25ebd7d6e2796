#include "ccflutter/study/runner.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>
#include <mutex>
#include <regex>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <tbb/concurrent_queue.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include "ccflutter/stability/analysis.hpp"
#include "ccflutter/study/case_key.hpp"
#include "ccflutter/study/conditions.hpp"

namespace ccflutter::study {

namespace fs = std::filesystem;

const char* to_string(CaseSource s) {
  switch (s) {
    case CaseSource::New: return "NEW";
    case CaseSource::Cached: return "CACHED";
    case CaseSource::Changed: return "CHANGED";
  }
  return "?";
}

std::string cache_entry_path(const std::string& cache_dir, const std::string& key) {
  return (fs::path(cache_dir) / (key + ".h5")).string();
}

namespace {

// ---- the id -> key manifest of a study, to tell CHANGED from NEW ------------------------------

std::string manifest_path(const std::string& cache_dir, const std::string& study) {
  return (fs::path(cache_dir) / "manifests" / (study + ".tsv")).string();
}

/// Create a folder (and its parents); an unusable path (a file, no permission) is an IoError that
/// names it, not an internal error.
void make_folder(const fs::path& dir, const char* what) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw IoError(fmt::format("cannot create the {} folder '{}': {}", what, dir.string(),
                              ec ? ec.message() : "a file of that name exists"));
}

/// Whether the cache holds an entry for `key`; an unusable cache path is an IoError naming it.
bool cache_entry_exists(const std::string& cache_dir, const std::string& key) {
  std::error_code ec;
  const bool found = fs::exists(cache_entry_path(cache_dir, key), ec);
  if (ec && ec != std::errc::no_such_file_or_directory)
    throw IoError(fmt::format("cannot use the cache folder '{}': {}", cache_dir, ec.message()));
  return found;
}

std::map<std::string, std::string> read_manifest(const std::string& path) {
  std::map<std::string, std::string> ids;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    const auto tab = line.find('\t');
    if (tab != std::string::npos) ids[line.substr(0, tab)] = line.substr(tab + 1);
  }
  return ids;
}

void write_manifest(const std::string& path, const std::map<std::string, std::string>& ids) {
  make_folder(fs::path(path).parent_path(), "cache manifest");
  const std::string tmp = fmt::format("{}.tmp.{}", path, ::getpid());
  {
    std::ofstream out(tmp);
    for (const auto& [id, key] : ids) out << id << '\t' << key << '\n';
    if (!out) throw IoError(fmt::format("cannot write '{}'", tmp));
  }
  fs::rename(tmp, path);
}

/// An exclusive lock on a study's manifest for its read-modify-write: two runs of one study on
/// one cache then both keep their ids (without it the later rename drops the other's).
class ManifestLock {
 public:
  explicit ManifestLock(const std::string& manifest) {
    make_folder(fs::path(manifest).parent_path(), "cache manifest");
    fd_ = ::open((manifest + ".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ >= 0) ::flock(fd_, LOCK_EX);  // best effort: a folder without locks still works
  }
  ~ManifestLock() {
    if (fd_ >= 0) ::close(fd_);  // releases the lock
  }
  ManifestLock(const ManifestLock&) = delete;
  ManifestLock& operator=(const ManifestLock&) = delete;

 private:
  int fd_ = -1;
};

// ---- temporaries left by killed runs ---------------------------------------------------------

// A "<name>.tmp.<pid>" file (io::atomic_write, write_manifest) is stale when its process no
// longer runs on this host and nobody has written it for a while. The age guards writes of other
// hosts sharing the folder (their pids mean nothing here); a write touches its file constantly.
constexpr auto kStaleTemporaryAge = std::chrono::minutes(10);

bool process_alive(long pid) {
  return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM);
}

/// Remove the stale temporaries in `dir` whose final name satisfies `ours`; how many.
int remove_stale_temporaries(const fs::path& dir,
                             const std::function<bool(const std::string&)>& ours) {
  static const std::regex temporary(R"((.+)\.tmp\.([0-9]{1,9}))");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return 0;
  int removed = 0;
  const auto now = fs::file_time_type::clock::now();
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::smatch m;
    const std::string name = it->path().filename().string();
    if (!std::regex_match(name, m, temporary) || !ours(m[1]) || process_alive(std::stol(m[2])))
      continue;
    std::error_code e;
    const auto written = fs::last_write_time(it->path(), e);
    if (e || now - written < kStaleTemporaryAge || !it->is_regular_file(e)) continue;
    removed += fs::remove(it->path(), e) ? 1 : 0;
  }
  return removed;
}

/// Clean what killed runs left in the cache folder, its manifests and beside the output file.
void remove_stale_temporaries(const RunOptions& options) {
  if (!options.cache_dir.empty()) {
    const auto entry = [](const std::string& n) { return fs::path(n).extension() == ".h5"; };
    remove_stale_temporaries(options.cache_dir, entry);
    const auto manifest = [](const std::string& n) { return fs::path(n).extension() == ".tsv"; };
    remove_stale_temporaries(fs::path(options.cache_dir) / "manifests", manifest);
  }
  if (!options.output.empty()) {
    const fs::path out(options.output);
    const std::string final_name = out.filename().string();
    remove_stale_temporaries(out.has_parent_path() ? out.parent_path() : fs::path("."),
                             [&](const std::string& n) { return n == final_name; });
  }
}

std::string yaml_text(const Value& v) { return v.is_scalar() ? v.text() : canonical(v); }

}  // namespace

// ---- structural models shared between cases (DESIGN §1) -------------------------------------

struct StructureCache::Impl {
  std::mutex mutex;
  std::map<std::string, std::shared_future<std::shared_ptr<const stability::StructuralCase>>> models;
};

StructureCache::StructureCache() : impl_(std::make_unique<Impl>()) {}
StructureCache::~StructureCache() = default;

std::shared_ptr<const stability::StructuralCase> StructureCache::get(
    const stability::CaseDefinition& c) {
  const std::string key = stability::structural_key(c);
  std::shared_future<std::shared_ptr<const stability::StructuralCase>> future;
  std::promise<std::shared_ptr<const stability::StructuralCase>> promise;
  bool build = false;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    auto it = impl_->models.find(key);
    if (it == impl_->models.end()) {
      future = promise.get_future().share();
      impl_->models.emplace(key, future);
      build = true;
    } else {
      future = it->second;
    }
  }
  if (build) {
    try {
      promise.set_value(std::make_shared<const stability::StructuralCase>(stability::build_structure(c)));
    } catch (...) {
      promise.set_exception(std::current_exception());
    }
  }
  return future.get();  // rethrows a failed build in every case that needs it
}

stability::CaseResult compute_case(const LoadedStudy& study, int index, StructureCache& structures) {
  const auto& c = study.configs.at(static_cast<std::size_t>(index)).definition;
  try {
    return stability::analyse_case(c, structures.get(c));
  } catch (const std::exception& e) {
    stability::CaseResult r;
    r.units = c.units;
    r.status = stability::CaseStatus::Failed;
    r.message = describe(e);
    return r;
  }
}

io::ResultCase make_result_case(const StudyCase& c, const std::string& key,
                                stability::CaseResult result) {
  io::ResultCase out;
  out.index = c.index;
  out.id = c.id;
  out.key = key;
  out.resolved_yaml = to_yaml(c.tree);
  for (const auto& [name, value] : c.parameters) out.parameters.emplace_back(name, yaml_text(value));
  out.result = std::move(result);
  return out;
}

std::vector<PlannedCase> plan_study(const LoadedStudy& study, const RunOptions& options,
                                    InputCache& cache) {
  const auto ids = options.cache_dir.empty()
                       ? std::map<std::string, std::string>{}
                       : read_manifest(manifest_path(options.cache_dir, study.study.name));
  std::vector<PlannedCase> plan;
  for (const auto& c : study.study.cases) {
    if (c.index % options.shard_count != options.shard_index) continue;
    PlannedCase p{c.index, c.id,
                  options.numerics.empty() ? case_key(c.tree, cache)
                                           : case_key(c.tree, cache, options.numerics),
                  CaseSource::New, true};
    if (!options.cache_dir.empty() && cache_entry_exists(options.cache_dir, p.key)) {
      p.source = CaseSource::Cached;
    } else {
      const auto it = ids.find(c.id);
      if (it != ids.end() && it->second != p.key) p.source = CaseSource::Changed;
    }
    p.run = options.force || p.source != CaseSource::Cached;
    plan.push_back(p);
  }
  return plan;
}

RunReport run_study_with(const LoadedStudy& study, const std::vector<PlannedCase>& plan,
                         const RunOptions& options, const RunObserver& observer,
                         const CaseExecutor& executor) {
  RunReport report;
  report.cases = static_cast<int>(plan.size());
  // Fail before computing anything when the output could never be written.
  if (!options.output.empty()) {
    std::error_code ec;
    const auto type = fs::status(options.output, ec).type();
    if (type == fs::file_type::directory)
      throw IoError(fmt::format("cannot write the result file '{}': it is a directory",
                                options.output));
    if (ec && ec != std::errc::no_such_file_or_directory)
      throw IoError(fmt::format("cannot write the result file '{}': {}", options.output,
                                ec.message()));
  }
  remove_stale_temporaries(options);
  std::vector<std::optional<io::ResultCase>> results(plan.size());
  std::vector<std::size_t> to_run;

  // Cached cases first (HDF5 is read and written by this thread only).
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const auto& p = plan[i];
    if (p.run) {
      to_run.push_back(i);
      continue;
    }
    try {
      io::ResultCase entry = io::read_case_entry(cache_entry_path(options.cache_dir, p.key));
      if (entry.key != p.key)  // a valid entry of another case copied or renamed here
        throw io::ResultFileError(fmt::format("{}: holds the case of key {}",
                                              cache_entry_path(options.cache_dir, p.key), entry.key));
      results[i] = make_result_case(study.study.cases[p.index], p.key, std::move(entry.result));
      results[i]->software_version = entry.software_version;  // a cached case keeps the
      results[i]->git_commit = entry.git_commit;              // provenance of its computation
      ++report.cached;
    } catch (const std::exception& e) {
      observer.warning(fmt::format("cache entry of case {} ({}) is unreadable, recomputing: {}",
                                   p.id, p.key.substr(0, 12), describe(e)));
      to_run.push_back(i);
    }
  }
  observer.started(report.cases, static_cast<int>(to_run.size()));

  // The result file: the cases in index order, complete when none is missing.
  const auto assemble = [&](bool take) {
    io::ResultFile file;
    file.study_name = study.study.name;
    file.study_yaml = study.study.source_text;
    file.command_line = options.command_line;
    file.swept_keys = study.study.swept_keys;
    file.study_cases = static_cast<int>(study.study.cases.size());
    file.complete = true;
    for (std::size_t i = 0; i < results.size(); ++i) {
      auto& r = results[i];
      if (!r) {
        file.complete = false;
        continue;
      }
      file.cases.push_back(take ? std::move(*r) : *r);
      // density for EAS and the available damping: the outcome tables (io/outcome_table.hpp)
      file.cases.back().conditions = case_conditions(study.configs.at(plan[i].index).definition);
    }
    return file;
  };
  const auto write = [&](const io::ResultFile& file) {
    if (options.output.empty()) return;
    if (fs::path(options.output).has_parent_path())
      make_folder(fs::path(options.output).parent_path(), "output");
    io::write_result_file(options.output, file);
  };
  const auto checkpoint = [&] {
    auto file = assemble(false);
    file.complete = false;
    write(file);
  };

  // The single writer: cache entries as results arrive.
  if (!options.cache_dir.empty()) make_folder(options.cache_dir, "cache");
  executor(to_run, [&](ComputedCase done) {
    const auto& p = plan.at(done.slot);
    if (results[done.slot]) return;  // delivered twice: keep the first
    const bool ok = done.result.status == stability::CaseStatus::Ok;
    results[done.slot] = make_result_case(study.study.cases[p.index], p.key, std::move(done.result));
    if (ok && !done.stored && !options.cache_dir.empty()) {
      try {
        io::write_case_entry(cache_entry_path(options.cache_dir, p.key), *results[done.slot]);
      } catch (const std::exception& e) {
        observer.warning(fmt::format("cannot cache case {}: {}", p.id, describe(e)));
      }
    }
    ++report.computed;
    if (!ok) ++report.failed;
    observer.finished(p, results[done.slot]->result, done.seconds);
  }, checkpoint);

  const io::ResultFile file = assemble(true);
  report.interrupted = !file.complete;
  write(file);
  if (!options.cache_dir.empty()) {
    const std::string path = manifest_path(options.cache_dir, study.study.name);
    const ManifestLock lock(path);
    auto ids = read_manifest(path);
    for (const auto& c : file.cases)
      if (c.result.status == stability::CaseStatus::Ok) ids[c.id] = c.key;
    write_manifest(path, ids);
  }
  return report;
}

RunReport run_study(const LoadedStudy& study, const std::vector<PlannedCase>& plan,
                    const RunOptions& options, const std::atomic<bool>& stop,
                    const RunObserver& observer) {
  // One case per thread on a oneTBB arena; results go through a queue to the calling thread.
  const auto threaded = [&](const std::vector<std::size_t>& to_run,
                            const std::function<void(ComputedCase)>& deliver,
                            const std::function<void()>& /*checkpoint: not needed*/) {
    const int threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
    StructureCache structures;
    tbb::concurrent_bounded_queue<ComputedCase> queue;
    std::atomic<std::size_t> next{0};
    std::thread workers([&] {
      tbb::task_arena arena(threads);
      arena.execute([&] {
        tbb::task_group group;
        for (int t = 0; t < threads; ++t)
          group.run([&] {
            for (;;) {
              if (stop.load()) return;
              const std::size_t k = next.fetch_add(1);
              if (k >= to_run.size()) return;
              const std::size_t slot = to_run[k];
              const auto start = std::chrono::steady_clock::now();
              auto result = compute_case(study, plan[slot].index, structures);
              const double seconds =
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
              queue.push(ComputedCase{slot, std::move(result), seconds, false});
            }
          });
        group.wait();
      });
      queue.push(ComputedCase{plan.size(), {}, 0.0, false});  // end marker
    });
    for (;;) {
      ComputedCase done;
      queue.pop(done);
      if (done.slot == plan.size()) break;
      deliver(std::move(done));
    }
    workers.join();
  };
  return run_study_with(study, plan, options, observer, threaded);
}

}  // namespace ccflutter::study
