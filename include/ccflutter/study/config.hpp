#pragma once
// Aircraft / cantilever / section configs (DESIGN.md §4) and airfoil table files: typed,
// validated, with every problem reported at once as `file:line:col key.path: message`.

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "ccflutter/aero/airfoil_table.hpp"
#include "ccflutter/stability/case_definition.hpp"
#include "ccflutter/study/value.hpp"

namespace ccflutter::study {

/// Collects located problems; throw_if_any() raises them together as one InputError.
class Diagnostics {
 public:
  void error(const SourceLocation& where, const std::string& key_path, std::string message);
  bool empty() const { return list_.empty(); }
  const std::vector<Diagnostic>& list() const { return list_; }
  void append(const std::vector<Diagnostic>& more);
  void throw_if_any() const;

 private:
  std::vector<Diagnostic> list_;
};

/// Files read while loading configs, shared by every case of a study: airfoil tables are
/// parsed once per distinct content, and file hashes are computed once per path.
class InputCache {
 public:
  /// The table in `path` (parsed and validated; problems go to `diag`); null on failure.
  std::shared_ptr<const aero::AirfoilTable> airfoil_table(const std::string& path,
                                                          Diagnostics& diag);
  /// SHA-256 (hex) of a file's content (throws InputError if unreadable).
  std::string content_hash(const std::string& path);

 private:
  std::mutex mutex_;
  std::map<std::string, std::string> hashes_;  // path -> content hash
  std::map<std::string, std::shared_ptr<const aero::AirfoilTable>> tables_;  // hash -> table
};

/// A parsed, validated case.
struct CaseConfig {
  stability::CaseDefinition definition;
  Value tree;                              ///< the resolved config as written (after layering)
  std::vector<std::string> referenced_files;  ///< absolute or as-resolved paths (airfoil tables)
};

/// Parse and validate one resolved config tree; throws InputError listing every problem.
CaseConfig parse_case_config(const Value& tree, InputCache& cache);

/// Parse an airfoil table file's tree (DESIGN.md §4).
std::shared_ptr<const aero::AirfoilTable> parse_airfoil_table(const Value& tree, Diagnostics& diag);

/// The keys a config may hold at `path` ("" = top level), for documentation and suggestions.
std::vector<std::string> allowed_keys(const std::string& path);

/// Whether the dotted path names a config key ("wing.chord", "wing.airfoil.file", "tail").
bool is_config_key(const std::string& dotted);
/// The keys allowed in the map at a dotted config path ("" = top level; empty if not a map).
std::vector<std::string> allowed_keys_under(const std::string& dotted_map);

/// Closest of `candidates` to `word` (edit distance <= 2 or a shared prefix), or "".
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

/// Resolve `path` relative to the folder of the file `loc` came from.
std::string resolve_relative(const std::string& path, const SourceLocation& loc);

/// Why the input file `path` (written `name` in its file; `what`: "base file", "airfoil table")
/// cannot be read, or "" when it is a regular file. Never throws: an unusable name (too long,
/// a component not a folder, no permission) is a problem like a missing file.
std::string input_file_problem(const std::string& what, const std::string& name,
                               const std::string& path);

/// Hex SHA-256 of a byte string.
std::string sha256_hex(const std::string& bytes);

/// Upper limits that keep absurd inputs from allocating the machine away.
constexpr int kMaxElements = 5000;
constexpr int kMaxAirspeeds = 1'000'000;
constexpr int kMaxElasticModes = 100;

}  // namespace ccflutter::study
