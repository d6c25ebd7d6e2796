#pragma once
// The result file of a study (DESIGN.md §5) and the one-case entries of the run cache.
//
// Layout of a result file (schema "ccflutter", schema_version "1.0"):
//   /            attrs schema, schema_version, software_version, git_commit, created_utc,
//                command_line, n_cases, n_failed, complete (0/1); extensions: study_name,
//                study_cases (cases of the whole study; a shard holds some of them), study_key
//                (hash of every case key of the whole study; merge checks it)
//   /provenance/study_yaml           the study file, verbatim
//   /study/case_id[n], case_key[n], status[n]; one dataset per swept key named by the dotted
//                key: double if every value is a plain number (attr yaml_text keeps the texts),
//                else strings; attr swept_keys lists them in order
//   /cases/<id>/ attrs id, index, key, status ("ok"/"failed"), message, units ("US"/"SI"),
//                software_version and git_commit of the build that computed the case (a case
//                from the cache keeps those of its cache entry; files without them: the root's);
//                config_yaml, velocity (dimension scale of the [nV, ...] datasets), mach,
//                eigenvalue {r, i}, damping, frequency, mode_label, natural_frequency,
//                tracking_confidence, tracking_flagged (int8), crossings and min_damping
//                (compound tables), notes; extensions: attrs density, speed_of_sound and
//                structural_damping of the case (result files only; absent when unknown)
//   /study/outcomes/  outcome tables computed from the cases (modes, cases, events) and the
//                design tables of search and refine studies (docs/OUTCOMES.md)
// Every dataset has a "units" attribute ("1" dimensionless, "" text, "config" for swept keys:
// the units of that config key, DESIGN §4). Cases are stored in index order; a failed case
// keeps its group with whatever arrays it has (zero-length datasets otherwise).

#include <cstdlib>
#include <functional>
#include <limits>
#include <memory>
#include <string_view>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ccflutter/core/error.hpp"
#include "ccflutter/io/table.hpp"
#include "ccflutter/stability/case_result.hpp"

namespace ccflutter::io {

inline constexpr const char* kResultSchema = "ccflutter";
inline constexpr const char* kCaseEntrySchema = "ccflutter-case";
/// Written by this build; any 1.x is read (minor versions only add).
inline constexpr const char* kSchemaVersion = "1.0";

/// The conditions of a case a reader of its outcomes needs (EAS, the available damping); NaN when
/// unknown (a file written before they were stored).
struct CaseConditions {
  double density = std::numeric_limits<double>::quiet_NaN();         ///< [slug/ft^3 or kg/m^3]
  double speed_of_sound = std::numeric_limits<double>::quiet_NaN();  ///< [ft/s or m/s]
  double structural_damping = std::numeric_limits<double>::quiet_NaN();  ///< zeta_s
};

/// One case of a study and its outcome.
struct ResultCase {
  int index = 0;              ///< position in the study's expansion order, 0-based
  std::string id;             ///< case id (the group name under /cases; '/' and '%' escaped)
  std::string key;            ///< case key: hash of the resolved config and numerics version
  std::string resolved_yaml;  ///< the resolved config of this case
  /// Swept key -> value as YAML text ("45", "base"); one per ResultFile::swept_keys, in its order.
  std::vector<std::pair<std::string, std::string>> parameters;
  stability::CaseResult result;
  /// The build that computed this case ("" = this build's, on writing). A cached case keeps the
  /// values of its cache entry, so old numbers never appear under a new commit.
  std::string software_version, git_commit;
  CaseConditions conditions;  ///< stored in result files, not in cache entries
};

/// The whole output of one study run (or of one shard of it).
struct ResultFile {
  std::string study_name, study_yaml, command_line;
  std::string created_utc;       ///< ISO 8601, "2026-01-31T12:00:00Z"; "" = now, on writing
  std::string software_version;  ///< "" = this build's, on writing
  std::string git_commit;        ///< "" = this build's, on writing
  bool complete = true;          ///< every case of the study (or shard) is present
  std::vector<std::string> swept_keys;
  std::vector<ResultCase> cases;  ///< in index order
  int study_cases = 0;            ///< cases in the whole study (a shard has fewer); 0 = unknown
  /// SHA-256 of every case's index, id and key in the whole study: shards of one study run with
  /// the same inputs and overrides share it ("" = not recorded; root attribute study_key).
  std::string study_key;
  /// Tables of a search or refine study (study/adaptive.hpp), stored beside the outcome tables
  /// under /study/outcomes; empty for an ordinary study.
  std::vector<OutcomeTable> design_tables;
};

/// Any problem reading an input file as a ccflutter result or case entry: missing, not HDF5,
/// another schema, unsupported schema_version, truncated, corrupted. The CLI exits 2 on it.
class ResultFileError : public IoError {
 public:
  using IoError::IoError;
};

/// Write atomically: to "<path>.tmp.<pid>" in the same folder, fsync, rename. Cases are
/// stored in index order. Error if ids or indices repeat, or a case's parameter keys are not
/// the swept keys (read back in swept_keys order); IoError if the file system fails (the temporary
/// is removed).
void write_result_file(const std::string& path, const ResultFile& file);
/// Read a result file; every field as written (doubles bit for bit). ResultFileError.
ResultFile read_result_file(const std::string& path);

/// The sealed bytes write_result_file writes to `path` (`path` is for messages).
std::string result_file_image(const std::string& path, const ResultFile& file);

/// Whether a stored result file holds the cases of this run: its /study/case_id and case_key,
/// root study_key ("" if absent) and complete.
using StoredCasesCheck =
    std::function<bool(const std::vector<std::string>& ids, const std::vector<std::string>& keys,
                       const std::string& study_key, bool complete)>;
/// A result file kept whole (the run cache's study results, study/result_store.hpp) made a result
/// file of this run: read after the checks of read_result_file (type, size, seal; an unsealed
/// file or one over 256 MB is refused), `holds` asked, then its root attributes created_utc
/// (now) and command_line replaced in memory and the bytes sealed again. ResultFileError.
struct FileBytes {
  std::unique_ptr<char, void (*)(void*)> data{nullptr, &std::free};
  std::size_t size = 0;
  std::string_view view() const { return {data.get(), size}; }
};
FileBytes reuse_result_file(const std::string& path, const std::string& command_line,
                                  const StoredCasesCheck& holds);

/// One case in its own small file (the run cache), atomically but without fsync (its seal finds
/// a torn file after a power cut), with a SHA-256 checksum of its content (attribute
/// "checksum" = "sha256:<hex>").
void write_case_entry(const std::string& path, const ResultCase& c);
/// Read a case entry; ResultFileError if truncated, corrupted, foreign or the checksum differs.
ResultCase read_case_entry(const std::string& path);

/// The current UTC time as "YYYY-MM-DDThh:mm:ssZ".
std::string utc_now();
/// The number a YAML scalar text denotes when it is a plain decimal number ("45", "-1.5e+3",
/// ".5"); nullopt otherwise ("base", "true", ".inf", "0x10").
std::optional<double> plain_number(const std::string& yaml_text);

}  // namespace ccflutter::io
