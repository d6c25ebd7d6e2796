#pragma once
// Study results in the run cache (docs/DESIGN.md §4): the last complete result file of a study
// (or shard) whose every case succeeded, kept whole beside the case entries, so that a fully
// cached rerun writes it (with this run's created_utc and command_line) instead of reading one
// entry per case and writing one group per case again (the robustness issue: a cached rerun
// of 2000 small cases cost half of computing them, almost all of it HDF5 object creation).
//
//   <cache>/studies/<study>/shard-<i>-of-<n>.<store key>.h5
//
// The store key is the SHA-256 of everything the file holds but created_utc and command_line:
// this executable (version, commit and the identity of its file: any rebuild is a miss), the study text, name, size, study_key,
// swept keys and shard, and per case its index, id, case key, resolved config, parameters and
// conditions. A stored file is a result file, sealed like one; before it is used its seal and
// size are checked (io::read_result_image) and its /study/case_id, case_key and study_key must
// be the plan's. Anything else (missing, damaged, another build, another plan) is a miss: the
// case entries are read as before. Writing one removes the older ones of that study and shard.

#include <string>
#include <vector>

#include "ccflutter/study/loader.hpp"
#include "ccflutter/study/runner.hpp"

namespace ccflutter::study {

/// The store key of the result file of `plan` (every case of it, cached or not); "" when this
/// executable cannot be read (nothing is stored or reused then).
std::string result_store_key(const LoadedStudy& study, const std::vector<PlannedCase>& plan,
                             const RunOptions& options);

/// Where the result file of that key is stored (options.cache_dir must not be empty).
std::string result_store_path(const LoadedStudy& study, const RunOptions& options,
                              const std::string& key);

/// The folder of a study's stored results.
std::string result_store_folder(const std::string& cache_dir, const std::string& study_name);

/// Store `image` (the sealed bytes of a complete result file whose cases all succeeded) under
/// `key`, atomically, and remove the older files of this study and shard. Throws IoError.
void store_result_image(const LoadedStudy& study, const RunOptions& options,
                        const std::string& key, const std::string& image);

}  // namespace ccflutter::study
