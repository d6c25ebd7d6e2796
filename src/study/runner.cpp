#include "ccflutter/study/runner.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>
#include <memory>
#include <optional>
#include <mutex>
#include <regex>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include "ccflutter/io/files.hpp"
#include "ccflutter/stability/analysis.hpp"
#include "ccflutter/study/case_key.hpp"
#include "ccflutter/study/conditions.hpp"
#include "ccflutter/study/result_store.hpp"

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

/// Whether the cache holds an entry for `key`; an unusable cache path is an IoError naming it.
bool cache_entry_exists(const std::string& cache_dir, const std::string& key) {
  std::error_code ec;
  const bool found = fs::exists(cache_entry_path(cache_dir, key), ec);
  if (ec && ec != std::errc::no_such_file_or_directory)
    throw IoError(fmt::format("cannot use the cache folder '{}': {}", cache_dir, ec.message()));
  return found;
}

// The manifest is small text (an id and a key per line); a larger file is not one.
constexpr std::size_t kMaxManifestBytes = std::size_t{256} << 20;

/// The ids of a manifest (empty if there is none). Never blocks: a FIFO or device under its
/// name is an IoError (check_run_outputs names it before anything is computed).
std::map<std::string, std::string> read_manifest(const std::string& path) {
  std::map<std::string, std::string> ids;
  if (!io::file_id(path)) return ids;
  std::string text;
  try {
    text = io::ReadableFile(path).read_all(kMaxManifestBytes);
  } catch (const IoError& e) {
    throw IoError(fmt::format("the cache manifest is unusable: {} (it only tells CHANGED from "
                              "NEW cases: remove it)",
                              e.what()));
  }
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string_view line(text.data() + start, end - start);
    const auto tab = line.find('\t');
    if (tab != std::string_view::npos)
      ids[std::string(line.substr(0, tab))] = std::string(line.substr(tab + 1));
    start = end + 1;
  }
  return ids;
}

/// Written like the result files: temporary, fsync, rename (a full disk never empties it).
void write_manifest(const std::string& path, const std::map<std::string, std::string>& ids) {
  std::string text;
  for (const auto& [id, key] : ids) text += id + '\t' + key + '\n';
  io::write_file_atomically(path, text);
}

/// An exclusive lock on a study's manifest for its read-modify-write: two runs of one study on
/// one cache then both keep their ids (without it the later rename drops the other's). Waits
/// politely: a message after a second, the stop flag checked, and after kLockPatience it gives
/// up (the manifest only tells CHANGED from NEW; the results are already written).
class ManifestLock {
 public:
  static constexpr double kLockPatience = 60.0;  // seconds

  ManifestLock(const std::string& manifest, const RunOptions& options, const RunObserver& observer) {
    const std::string lock = manifest + ".lock";
    fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NONBLOCK, 0644);
    if (fd_ < 0) {
      problem_ = fmt::format("cannot open the lock '{}': {}", lock, std::strerror(errno));
      return;
    }
    const auto start = std::chrono::steady_clock::now();
    bool told = false;
    while (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      if (errno != EWOULDBLOCK && errno != EINTR) {
        held_ = true;  // a folder without locks (some network file systems): go ahead
        return;
      }
      const double waited =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (options.stop && options.stop->load()) {
        problem_ = fmt::format("interrupted while waiting for the lock '{}'", lock);
        return;
      }
      if (waited > kLockPatience) {
        problem_ = fmt::format("the lock '{}' is still held after {:.0f} s (another ccflutter "
                               "run of this study, or a stopped one)",
                               lock, kLockPatience);
        return;
      }
      if (!told && waited > 1.0) {
        observer.warning(fmt::format("waiting for the lock '{}': another run of this study is "
                                     "updating its manifest (up to {:.0f} s)",
                                     lock, kLockPatience));
        told = true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    held_ = true;
  }
  ~ManifestLock() {
    if (fd_ >= 0) ::close(fd_);  // releases the lock
  }
  ManifestLock(const ManifestLock&) = delete;
  ManifestLock& operator=(const ManifestLock&) = delete;
  bool held() const { return held_; }
  const std::string& problem() const { return problem_; }

 private:
  int fd_ = -1;
  bool held_ = false;
  std::string problem_;
};

bool stopped(const RunOptions& o) { return o.stop && o.stop->load(); }

/// Record the ids of the file's ok cases in the study's manifest (locked read-modify-write). A
/// failure is a warning: the results are written, the manifest only tells CHANGED from NEW.
void update_manifest(const LoadedStudy& study, const io::ResultFile& file, const RunOptions& options,
                     const RunObserver& observer) {
  const std::string path = manifest_path(options.cache_dir, study.study.name);
  try {
    const ManifestLock lock(path, options, observer);
    if (!lock.held()) {
      observer.warning(fmt::format("the cache manifest '{}' is not updated: {}", path, lock.problem()));
      return;
    }
    auto ids = read_manifest(path);
    for (const auto& c : file.cases)
      if (c.result.status == stability::CaseStatus::Ok) ids[c.id] = c.key;
    write_manifest(path, ids);
  } catch (const std::exception& e) {
    observer.warning(fmt::format("the cache manifest '{}' is not updated: {}", path, describe(e)));
  }
}

// ---- temporaries left by killed runs ---------------------------------------------------------

// A "<name>.tmp.<pid>" file (io::atomic_write, write_manifest) is stale when its process no
// longer runs on this host and nobody has written it for a while. The age guards writes of other
// hosts sharing the folder (their pids mean nothing here); a write touches its file constantly.
constexpr auto kStaleTemporaryAge = std::chrono::minutes(10);

bool process_alive(long pid) {
  return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM);
}

/// Remove the stale temporaries in `dir` whose final name satisfies `ours`; how many.
/// readdir, not fs::directory_iterator, and the regex only for names with ".tmp.": the output
/// folder may be a shared /tmp of thousands of files, and a path and a regex match per name
/// were 5 % of a one-case run there (issue 14).
int remove_stale_temporaries(const fs::path& dir,
                             const std::function<bool(const std::string&)>& ours) {
  static const std::regex temporary(R"((.+)\.tmp\.([0-9]{1,9}))");
  const std::unique_ptr<DIR, int (*)(DIR*)> folder(::opendir(dir.c_str()), ::closedir);
  if (!folder) return 0;  // missing, not a folder, unreadable
  int removed = 0;
  const auto now = fs::file_time_type::clock::now();
  while (const dirent* entry = ::readdir(folder.get())) {
    if (!std::strstr(entry->d_name, ".tmp.")) continue;
    std::smatch m;
    const std::string name = entry->d_name;
    if (!std::regex_match(name, m, temporary) || !ours(m[1]) || process_alive(std::stol(m[2])))
      continue;
    const fs::path path = dir / name;
    std::error_code e;
    const auto written = fs::last_write_time(path, e);
    if (e || now - written < kStaleTemporaryAge || !fs::is_regular_file(path, e)) continue;
    removed += fs::remove(path, e) ? 1 : 0;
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
    std::error_code ec;
    for (fs::directory_iterator it(fs::path(options.cache_dir) / "studies", ec), end; !ec && it != end;
         it.increment(ec))
      remove_stale_temporaries(it->path(), entry);  // stored study results (result_store.hpp)
  }
  if (!options.output.empty()) {
    const fs::path out(options.output);
    const std::string final_name = out.filename().string();
    remove_stale_temporaries(out.has_parent_path() ? out.parent_path() : fs::path("."),
                             [&](const std::string& n) { return n == final_name; });
  }
}

std::string yaml_text(const Value& v) { return v.is_scalar() ? v.text() : canonical(v); }

/// A fully cached rerun whose result file is stored (study/result_store.hpp): that file with
/// this run's created_utc and command_line. nullopt (the entries are read) when there is none
/// or it does not hold exactly the plan's cases (a warning says why).
std::optional<RunReport> reuse_stored_result(const LoadedStudy& study,
                                             const std::vector<PlannedCase>& plan,
                                             const RunOptions& options, const RunObserver& observer,
                                             const std::string& store_key, bool cache_writable) {
  const std::string path = result_store_path(study, options, store_key);
  if (!io::file_id(path)) return std::nullopt;
  io::FileBytes bytes;
  try {
    bytes = io::reuse_result_file(
        path, options.command_line,
        [&](const std::vector<std::string>& ids, const std::vector<std::string>& keys,
            const std::string& study_key, bool complete) {
          if (!complete || study_key != options.study_key || ids.size() != plan.size() ||
              keys.size() != plan.size())
            return false;
          for (std::size_t i = 0; i < plan.size(); ++i)
            if (ids[i] != plan[i].id || keys[i] != plan[i].key) return false;
          return true;
        });
  } catch (const std::exception& e) {
    observer.warning(fmt::format("the stored result of study '{}' is unusable, reading the "
                                 "case entries: {}",
                                 study.study.name, describe(e)));
    return std::nullopt;
  }
  RunReport report;
  report.cases = report.cached = static_cast<int>(plan.size());
  observer.started(report.cases, 0);
  io::write_file_atomically(options.output, bytes.view(), io::Durability::Durable);
  if (cache_writable) {
    io::ResultFile manifest_cases;  // what update_manifest needs: ids, keys, status
    for (const auto& p : plan) {
      io::ResultCase c;
      c.id = p.id;
      c.key = p.key;
      c.result.status = stability::CaseStatus::Ok;  // a stored result holds only succeeded cases
      manifest_cases.cases.push_back(std::move(c));
    }
    update_manifest(study, manifest_cases, options, observer);
  }
  report.interrupted = stopped(options);
  return report;
}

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
                                    InputCache& cache, std::string* study_key) {
  const auto ids = options.cache_dir.empty()
                       ? std::map<std::string, std::string>{}
                       : read_manifest(manifest_path(options.cache_dir, study.study.name));
  std::vector<PlannedCase> plan;
  std::string all_keys = "ccflutter study key v1\n";
  for (const auto& c : study.study.cases) {
    const bool ours = c.index % options.shard_count == options.shard_index;
    if (!ours && !study_key) continue;
    std::string key = options.numerics.empty() ? case_key(c.tree, cache)
                                               : case_key(c.tree, cache, options.numerics);
    all_keys += fmt::format("{}\t{}\t{}\n", c.index, c.id, key);
    if (!ours) continue;
    PlannedCase p{c.index, c.id, std::move(key), CaseSource::New, true};
    if (!options.cache_dir.empty() && cache_entry_exists(options.cache_dir, p.key)) {
      p.source = CaseSource::Cached;
    } else {
      const auto it = ids.find(c.id);
      if (it != ids.end() && it->second != p.key) p.source = CaseSource::Changed;
    }
    p.run = options.force || p.source != CaseSource::Cached;
    plan.push_back(p);
  }
  if (study_key) *study_key = sha256_hex(all_keys);
  return plan;
}

std::vector<std::string> input_files(const LoadedStudy& study) {
  std::vector<std::string> inputs = study.study.input_files;
  for (const auto& c : study.configs)
    inputs.insert(inputs.end(), c.referenced_files.begin(), c.referenced_files.end());
  std::sort(inputs.begin(), inputs.end());
  inputs.erase(std::unique(inputs.begin(), inputs.end()), inputs.end());
  return inputs;
}

bool check_run_outputs(const LoadedStudy& study, const RunOptions& options, bool probe) {
  const auto inputs = input_files(study);
  if (!options.output.empty())
    io::check_output_path(options.output, "result file", "-o", inputs, probe);
  if (options.cache_dir.empty()) return true;
  std::error_code ec;
  (void)fs::status(options.cache_dir, ec);  // ec: no such file, or a name the system refuses
  if (ec && ec != std::errc::no_such_file_or_directory)
    throw IoError(fmt::format("cannot use the cache folder '{}': {}", options.cache_dir, ec.message()));
  if (!ec && !fs::is_directory(options.cache_dir, ec)) {
    const std::string kind = io::non_regular_kind(options.cache_dir);
    throw IoError(fmt::format("cannot create the cache folder '{}': it is {}", options.cache_dir,
                              kind.empty() ? "a file" : kind));
  }
  // The manifest and its lock: regular files or nothing (a FIFO there would block the run).
  const std::string manifest = manifest_path(options.cache_dir, study.study.name);
  for (const std::string& path : {manifest, manifest + ".lock"})
    io::check_output_path(path, "cache manifest", "--cache", inputs, false);
  if (!probe) return true;
  const std::string problem = io::folder_write_problem(
      (fs::path(options.cache_dir) / "manifests").string());
  if (problem.empty()) return true;
  // A cache that exists but cannot be written (read-only, shared): read it, store nothing.
  if (fs::is_directory(options.cache_dir, ec)) return false;
  throw IoError(fmt::format("cannot use the cache folder '{}': {}", options.cache_dir, problem));
}

RunReport run_study_with(const LoadedStudy& study, const std::vector<PlannedCase>& plan,
                         const RunOptions& options, const RunObserver& observer,
                         const CaseExecutor& executor) {
  RunReport report;
  report.cases = static_cast<int>(plan.size());
  // Fail before computing anything when the output could never be written.
  const bool cache_writable = check_run_outputs(study, options, true);
  bool store_entries = cache_writable && !options.cache_dir.empty();
  if (!cache_writable)
    observer.warning(fmt::format("the cache folder '{}' cannot be written ({}): cached cases are "
                                 "read from it, new results are not stored in it",
                                 options.cache_dir,
                                 io::folder_write_problem(options.cache_dir)));
  remove_stale_temporaries(options);
  // The whole result file of a fully cached rerun may be stored (study/result_store.hpp).
  const std::string store_key = options.cache_dir.empty() || options.output.empty()
                                    ? std::string()
                                    : result_store_key(study, plan, options);
  const bool all_cached = !plan.empty() && std::none_of(plan.begin(), plan.end(),
                                                        [](const PlannedCase& p) { return p.run; });
  if (all_cached && !store_key.empty() && !stopped(options))
    if (auto reused = reuse_stored_result(study, plan, options, observer, store_key, cache_writable))
      return *reused;
  std::vector<std::optional<io::ResultCase>> results(plan.size());
  std::vector<std::size_t> to_run;

  // Cached cases first (HDF5 is read and written by this thread only).
  for (std::size_t i = 0; i < plan.size() && !stopped(options); ++i) {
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
  if (stopped(options)) to_run.clear();  // stopped while reading: compute nothing more
  observer.started(report.cases, static_cast<int>(to_run.size()));

  // The result file: the cases in index order, complete when none is missing.
  const auto assemble = [&](bool take) {
    io::ResultFile file;
    file.study_name = study.study.name;
    file.study_yaml = study.study.source_text;
    file.command_line = options.command_line;
    file.swept_keys = study.study.swept_keys;
    file.study_cases = static_cast<int>(study.study.cases.size());
    file.study_key = options.study_key;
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
    if (!options.output.empty()) io::write_result_file(options.output, file);
  };
  const auto checkpoint = [&] {
    auto file = assemble(false);
    file.complete = false;
    write(file);
  };

  // The single writer: cache entries as results arrive. A cache that fails once (full, gone
  // read-only) is not tried again: one warning, not one per case.
  executor(to_run, [&](ComputedCase done) {
    const auto& p = plan.at(done.slot);
    if (results[done.slot]) return;  // delivered twice: keep the first
    const bool ok = done.result.status == stability::CaseStatus::Ok;
    results[done.slot] = make_result_case(study.study.cases[p.index], p.key, std::move(done.result));
    if (ok && !done.stored && store_entries) {
      try {
        io::write_case_entry(cache_entry_path(options.cache_dir, p.key), *results[done.slot]);
      } catch (const std::exception& e) {
        observer.warning(fmt::format("cannot cache case {}: {}; the cases after it are not "
                                     "cached either",
                                     p.id, describe(e)));
        store_entries = false;
      }
    }
    ++report.computed;
    if (!ok) ++report.failed;
    observer.finished(p, results[done.slot]->result, done.seconds);
  }, checkpoint);

  const io::ResultFile file = assemble(true);
  {
    // The manifest beside the result file: each ends with an fsync (8 to 27 ms on a VM disk),
    // so they overlap. update_manifest never throws; `file` is only read by both.
    std::thread manifest;
    if (!options.cache_dir.empty() && cache_writable)
      manifest = std::thread([&] { update_manifest(study, file, options, observer); });
    struct Join {
      std::thread& t;
      ~Join() {
        if (t.joinable()) t.join();
      }
    } join{manifest};
    if (!options.output.empty()) {
      const std::string image = io::result_file_image(options.output, file);
      io::write_file_atomically(options.output, image, io::Durability::Durable);
      const bool all_ok = std::all_of(file.cases.begin(), file.cases.end(), [](const auto& c) {
        return c.result.status == stability::CaseStatus::Ok;
      });
      if (store_entries && !store_key.empty() && file.complete && all_ok && !stopped(options)) {
        try {
          store_result_image(study, options, store_key, image);
        } catch (const std::exception& e) {
          observer.warning(fmt::format("cannot store the result of study '{}' in the cache: {}",
                                       study.study.name, describe(e)));
        }
      }
    }
  }
  report.interrupted = !file.complete || stopped(options);  // a stop may come up to the end
  return report;
}

namespace {

/// The results of the worker threads, for the calling thread; waits with a timeout, so that
/// the caller can watch the stop flag while a case computes.
struct Delivery {
  std::mutex mutex;
  std::condition_variable ready;
  std::deque<ComputedCase> done;
  int running = 0;       // workers not yet finished
  int computing = 0;     // cases being computed now
};

}  // namespace

RunReport run_study(const LoadedStudy& study, const std::vector<PlannedCase>& plan,
                    const RunOptions& options, const std::atomic<bool>& stop,
                    const RunObserver& observer) {
  RunOptions o = options;
  o.stop = &stop;
  int abandoned = 0;
  // One case per thread on a oneTBB arena; results go through `Delivery` to the calling thread.
  // After a stop, cases in flight get stop_grace_seconds to finish; then they are abandoned (a
  // case that never ends, or ends in hours, must not keep the user's completed cases hostage):
  // the workers keep running detached, on state they share (never freed), until the process ends.
  const auto threaded = [&](const std::vector<std::size_t>& to_run,
                            const std::function<void(ComputedCase)>& deliver,
                            const std::function<void()>& /*checkpoint: not needed*/) {
    const int threads = std::max(1, std::min<int>(o.threads > 0 ? o.threads : tbb::info::default_concurrency(),
                                                  static_cast<int>(std::max<std::size_t>(to_run.size(), 1))));
    struct Shared {
      std::vector<std::size_t> to_run;
      StructureCache structures;
      Delivery delivery;
      std::atomic<std::size_t> next{0};
    };
    auto shared = std::make_shared<Shared>();
    shared->to_run = to_run;
    shared->delivery.running = 1;
    std::thread workers([shared, threads, &study, &plan, &stop] {
      const auto work = [&] {
        for (;;) {
          if (stop.load()) return;
          const std::size_t k = shared->next.fetch_add(1);
          if (k >= shared->to_run.size()) return;
          const std::size_t slot = shared->to_run[k];
          const int index = plan[slot].index;
          {
            std::lock_guard<std::mutex> lock(shared->delivery.mutex);
            ++shared->delivery.computing;
          }
          const auto start = std::chrono::steady_clock::now();
          auto result = compute_case(study, index, shared->structures);
          const double seconds =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          std::lock_guard<std::mutex> lock(shared->delivery.mutex);
          --shared->delivery.computing;
          shared->delivery.done.push_back(ComputedCase{slot, std::move(result), seconds, false});
          shared->delivery.ready.notify_one();
        }
      };
      // One thread needs no pool: starting oneTBB's (its allocator and thread-binding libraries
      // loaded, its arena made) was 5 % of a one-case run (issue 14).
      if (threads == 1) {
        work();
      } else {
        tbb::task_arena arena(threads);
        arena.execute([&] {
          tbb::task_group group;
          for (int t = 0; t < threads; ++t) group.run(work);
          group.wait();
        });
      }
      std::lock_guard<std::mutex> lock(shared->delivery.mutex);
      shared->delivery.running = 0;
      shared->delivery.ready.notify_one();
    });
    std::optional<std::chrono::steady_clock::time_point> stop_seen;
    for (;;) {
      std::unique_lock<std::mutex> lock(shared->delivery.mutex);
      shared->delivery.ready.wait_for(lock, std::chrono::milliseconds(100), [&] {
        return !shared->delivery.done.empty() || shared->delivery.running == 0;
      });
      if (!shared->delivery.done.empty()) {
        ComputedCase done = std::move(shared->delivery.done.front());
        shared->delivery.done.pop_front();
        lock.unlock();
        deliver(std::move(done));
        continue;
      }
      if (shared->delivery.running == 0) break;
      if (!stop.load()) continue;
      const auto now = std::chrono::steady_clock::now();
      if (!stop_seen) stop_seen = now;
      if (std::chrono::duration<double>(now - *stop_seen).count() > o.stop_grace_seconds) {
        abandoned = shared->delivery.computing;
        lock.unlock();
        workers.detach();  // `shared` stays alive in the workers; `study` and `plan` in the caller
        observer.warning(fmt::format("{} case(s) still computing {:.1f} s after the stop are "
                                     "abandoned (not in the result file)",
                                     abandoned, o.stop_grace_seconds));
        return;
      }
    }
    workers.join();
  };
  RunReport report = run_study_with(study, plan, o, observer, threaded);
  report.abandoned = abandoned;
  return report;
}

}  // namespace ccflutter::study
