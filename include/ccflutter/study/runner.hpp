#pragma once
// The study runner (DESIGN.md §3, §4): plans which cases to compute from the content-hash cache,
// runs them on a oneTBB arena (one case per thread, structural models shared between cases),
// streams results to a single writer (the calling thread: HDF5 is written by one thread only),
// keeps every completed case when interrupted, and writes the result file atomically.

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "ccflutter/io/result_file.hpp"
#include "ccflutter/study/loader.hpp"

namespace ccflutter::study {

struct RunOptions {
  int threads = 0;                           ///< 0: all cores
  bool force = false;                        ///< recompute cached cases
  int shard_index = 0, shard_count = 1;      ///< case i runs on shard i mod count
  std::string cache_dir = "results/.cache";  ///< "" disables the cache
  std::string output;                        ///< result file
  std::string command_line;                  ///< provenance
};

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
  bool interrupted = false;
};

/// The cases of this shard with their keys and cache status.
std::vector<PlannedCase> plan_study(const LoadedStudy& study, const RunOptions& options,
                                    InputCache& cache);

/// Run the plan; `stop` (set from a signal handler) stops scheduling new cases.
RunReport run_study(const LoadedStudy& study, const std::vector<PlannedCase>& plan,
                    const RunOptions& options, const std::atomic<bool>& stop,
                    const RunObserver& observer);

/// The cache entry file of a case key.
std::string cache_entry_path(const std::string& cache_dir, const std::string& key);

/// A ResultCase of one study case (id, index, key, resolved config, parameters, result).
io::ResultCase make_result_case(const StudyCase& c, const std::string& key,
                                stability::CaseResult result);

}  // namespace ccflutter::study
