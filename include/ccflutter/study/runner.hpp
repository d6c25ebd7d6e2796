#pragma once
// The study runner (DESIGN.md §3, §4): plans which cases to compute from the content-hash cache,
// runs them on a oneTBB arena (one case per thread, structural models shared between cases),
// streams results to a single writer (the calling thread: HDF5 is written by one thread only),
// keeps every completed case when interrupted, and writes the result file atomically.

#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ccflutter/io/result_file.hpp"
#include "ccflutter/study/loader.hpp"

namespace ccflutter::stability {
struct StructuralCase;
}

namespace ccflutter::study {

struct RunOptions {
  int threads = 0;                           ///< 0: all cores
  bool force = false;                        ///< recompute cached cases
  int shard_index = 0, shard_count = 1;      ///< case i runs on shard i mod count
  std::string cache_dir = "results/.cache";  ///< "" disables the cache
  std::string output;                        ///< result file
  std::string command_line;                  ///< provenance
  /// Set (from a signal handler) to stop: checked while reading the cache, between cases and
  /// while waiting for the manifest lock. run_study sets it to its `stop`; null: never.
  const std::atomic<bool>* stop = nullptr;
  /// After a stop, how long cases in flight may take to finish before they are abandoned [s].
  double stop_grace_seconds = 1.0;
  /// study_key of the whole study (plan_study), recorded in the result file: merge refuses
  /// shards whose resolved cases differ ("" = not recorded).
  std::string study_key;
  /// Numerics hash the case keys are computed with; "" = this build's (ccflutter::numerics_hash()).
  /// Another value plans as a build with other numerics sources would (tests of the key).
  std::string numerics;
};

/// The files a study reads (the study, its bases, airfoil tables): no output may be one of them.
std::vector<std::string> input_files(const LoadedStudy& study);

/// Check every output of a run before anything is computed (DESIGN §5, the robustness issue):
/// the result file and the cache manifest must not be inputs (InputError), must be regular files
/// or absent, and their folders writable (IoError naming the file and the reason). A cache
/// folder that exists but cannot be written is usable for reading: returns false (warn) then.
/// `probe` false (a dry run): only look, create nothing.
bool check_run_outputs(const LoadedStudy& study, const RunOptions& options, bool probe);

enum class CaseSource { New, Cached, Changed };  ///< Changed: the id is cached under another key
const char* to_string(CaseSource s);

struct PlannedCase {
  int index;
  std::string id, key;
  CaseSource source;
  bool run;  ///< computed in this run (not cached, or --force)
};

/// What the runner tells its caller while it works (the CLI prints it).
struct RunObserver {
  std::function<void(int total, int to_run)> started = [](int, int) {};
  std::function<void(const PlannedCase&, const stability::CaseResult&, double seconds)> finished =
      [](const PlannedCase&, const stability::CaseResult&, double) {};
  std::function<void(const std::string&)> warning = [](const std::string&) {};
};

struct RunReport {
  int cases = 0;      ///< in this shard
  int computed = 0;
  int cached = 0;
  int failed = 0;
  bool interrupted = false;  ///< stopped (a signal) or some case missing from the file
  /// Cases still computing when the run stopped and gave up waiting for them: their worker
  /// threads still use `study` and `plan`, so the caller must end the process (std::_Exit)
  /// without destroying them.
  int abandoned = 0;
};

/// The cases of this shard with their keys and cache status. `study_key`, if given, receives
/// the SHA-256 of every case's index, id and key in the whole study (all shards): runs of one
/// study with other --set overrides, bases or tables have another.
std::vector<PlannedCase> plan_study(const LoadedStudy& study, const RunOptions& options,
                                    InputCache& cache, std::string* study_key = nullptr);

/// Run the plan; `stop` (set from a signal handler) stops scheduling new cases.
RunReport run_study(const LoadedStudy& study, const std::vector<PlannedCase>& plan,
                    const RunOptions& options, const std::atomic<bool>& stop,
                    const RunObserver& observer);

/// Structural models shared between the cases one process computes (DESIGN §1): each distinct
/// structure (stability::structural_key) is built once, by the first case that needs it, and
/// shared read-only. Thread-safe.
class StructureCache {
 public:
  StructureCache();
  ~StructureCache();
  StructureCache(const StructureCache&) = delete;
  StructureCache& operator=(const StructureCache&) = delete;
  /// Rethrows a failed build in every case that needs it.
  std::shared_ptr<const stability::StructuralCase> get(const stability::CaseDefinition& c);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Compute study case `index` (position in study.study.cases) exactly as run_study does. Never
/// throws: a failure is a CaseStatus::Failed result with its message.
stability::CaseResult compute_case(const LoadedStudy& study, int index, StructureCache& structures);

/// A case computed by a CaseExecutor.
struct ComputedCase {
  std::size_t slot = 0;  ///< position in the plan
  stability::CaseResult result;
  double seconds = 0.0;
  bool stored = false;  ///< its cache entry is already written (do not write it again)
};

/// Computes the plan slots `to_run` (in any order, on any threads or processes) and calls
/// `deliver` on the calling thread for each finished one; returns when nothing more will come.
/// Cases it does not deliver (stopped) are missing from the result file (complete = false).
/// `checkpoint` (calling thread) writes the result file with the cases delivered so far, marked
/// complete = false: an executor that must wait after a stop calls it first (mpirun kills soon).
using CaseExecutor = std::function<void(const std::vector<std::size_t>& to_run,
                                        const std::function<void(ComputedCase)>& deliver,
                                        const std::function<void()>& checkpoint)>;

/// run_study with another way of computing the cases (the MPI runner): reads the cached cases,
/// writes cache entries of delivered cases (unless stored), the result file and the id manifest,
/// all on the calling thread.
RunReport run_study_with(const LoadedStudy& study, const std::vector<PlannedCase>& plan,
                         const RunOptions& options, const RunObserver& observer,
                         const CaseExecutor& executor);

/// The cache entry file of a case key.
std::string cache_entry_path(const std::string& cache_dir, const std::string& key);

/// A ResultCase of one study case (id, index, key, resolved config, parameters, result).
io::ResultCase make_result_case(const StudyCase& c, const std::string& key,
                                stability::CaseResult result);

}  // namespace ccflutter::study
