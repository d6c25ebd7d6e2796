#pragma once
// Studies (DESIGN.md §4): one config file (one case), or a study file with bases, overrides
// and sweeps, expanded into resolved case trees in a fixed order.
//
// Expansion order: the cases are the Cartesian product of the sweep groups, read like nested
// loops in the order the groups are written: the first group varies slowest, the last fastest;
// within a product the last key varies fastest; a zip group is one loop over its common length.

#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "ccflutter/study/value.hpp"

namespace ccflutter::study {

struct AdaptiveSpec;  // study/adaptive.hpp

/// More cases than this is an input error, detected before any case is built.
constexpr std::size_t kMaxCases = 100'000;

struct StudyCase {
  int index = 0;
  std::string id;  ///< readable and unique within the study, characters [A-Za-z0-9_.=+-]
  std::vector<std::pair<std::string, Value>> parameters;  ///< swept key -> value of this case
  std::vector<std::string> labels;  ///< `label` of each zip group that has one, in group order
  Value tree;      ///< resolved config (bases merged, overrides and sweep values applied)
};

struct Study {
  std::string name;         ///< `study:` or the file stem for a single config
  std::string description;  ///< `description:` of a study file ("" if none)
  bool is_study = false;    ///< the file had a top-level `study:` key
  std::string path;         ///< the file given on the command line
  std::string source_text;  ///< verbatim, for provenance
  std::vector<std::string> swept_keys;  ///< in expansion order of the groups
  std::vector<StudyCase> cases;
  std::vector<std::string> input_files;  ///< the study and every base file it read
  /// `search:` or `refine:` (study/adaptive.hpp): the cases above are the sweep, the adaptive
  /// runner adds the evaluations; null for an ordinary study.
  std::shared_ptr<const AdaptiveSpec> adaptive;
};

/// Parse `key.path=value` (value in YAML) and apply it to `tree`; throws InputError.
/// A relative `...file` path given this way is taken relative to the working directory.
void apply_set(Value& tree, const std::string& assignment);

/// Load and expand; throws InputError with every problem found.
Study load_study(const std::string& path, const std::vector<std::string>& set_overrides = {});

// ---- building blocks (public for tests and tools) ------------------------------------------

/// Layering of base files: maps merge recursively, scalars and lists are replaced, and a null
/// in `over` removes the key from `base`.
void merge_layer(Value& base, const Value& over);

/// Apply a study's `set:` map in written order: each key is a dotted path; a nested map is
/// applied key by key as dotted paths (so it merges); null removes; any other value replaces.
void apply_set_map(Value& tree, const Value& set_map, const std::string& prefix = "");

/// One config file with its `base:` chain resolved (bases relative to the file naming them,
/// merged in order, the file's own keys last). A study file used as a base contributes its
/// bases and `set:`, and must not sweep. Cycles are errors naming the chain. Every file read
/// is appended to `files_read` (once). Throws InputError.
Value resolve_config_file(const std::string& path, std::vector<std::string>* files_read = nullptr);

/// `text` with every character outside [A-Za-z0-9_.=+-] replaced by '_' (HDF5 group names).
std::string sanitize_id(const std::string& text);

/// Make ids unique in order: the first of equal ids keeps it, later ones get _2, _3, ...
/// (skipping any suffix that is already someone's id).
std::vector<std::string> unique_ids(const std::vector<std::string>& ids);

}  // namespace ccflutter::study
