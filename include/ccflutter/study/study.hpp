#pragma once
// Studies (DESIGN.md §4): one config file (one case), or a study file with bases, overrides
// and sweeps, expanded into resolved case trees in a fixed order.

#include <string>
#include <utility>
#include <vector>

#include "ccflutter/study/value.hpp"

namespace ccflutter::study {

struct StudyCase {
  int index = 0;
  std::string id;  ///< readable and unique within the study
  std::vector<std::pair<std::string, Value>> parameters;  ///< swept key -> value of this case
  Value tree;      ///< resolved config (bases merged, overrides and sweep values applied)
};

struct Study {
  std::string name;         ///< `study:` or the file stem for a single config
  std::string path;         ///< the file given on the command line
  std::string source_text;  ///< verbatim, for provenance
  std::vector<std::string> swept_keys;
  std::vector<StudyCase> cases;
  std::vector<std::string> input_files;  ///< the study and every base file it read
};

/// Parse `key.path=value` (value in YAML) and apply it to `tree`; throws InputError.
void apply_set(Value& tree, const std::string& assignment);

/// Load and expand; throws InputError with every problem found.
Study load_study(const std::string& path, const std::vector<std::string>& set_overrides = {});

}  // namespace ccflutter::study
