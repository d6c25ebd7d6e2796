#pragma once
// From a file on the command line to validated cases: load_study() + parse_case_config() for
// every case, with all problems of all cases reported together.

#include <string>
#include <vector>

#include "ccflutter/study/config.hpp"
#include "ccflutter/study/study.hpp"

namespace ccflutter::study {

struct LoadedStudy {
  Study study;
  std::vector<CaseConfig> configs;  ///< one per study case, same order
};

/// Throws InputError listing every problem of every case (each case's messages once).
LoadedStudy load_and_validate(const std::string& path, const std::vector<std::string>& sets,
                              InputCache& cache);

}  // namespace ccflutter::study
