#pragma once
// Summaries of a result file: the `summary --json` contract (DESIGN.md §3) and readable tables.

#include <string>

#include <nlohmann/json.hpp>

#include "ccflutter/io/result_file.hpp"

namespace ccflutter::io {

/// DESIGN §3: {"schema": "ccflutter-summary", "version": 1, "cases": [{id, index, status,
/// parameters, units {velocity, frequency}, modes [{label, natural_frequency}], crossings [{mode,
/// kind, velocity, frequency, mach, damping_threshold[, at_sweep_start: true]}], min_damping
/// [{mode, damping, velocity, required_structural_damping}]}]}. Extensions: top-level "complete"
/// and "study"; per case "key", "message" for a failed case, and "computed_by" {software_version,
/// git_commit} for a case computed by another build than the file's (one read from the cache). A parameter whose YAML text
/// is a plain number is a JSON number, anything else its text. NaN is written as null.
nlohmann::json summary_json(const ResultFile& file);

/// Per case a header line (index, id, status, parameters) and tables of modes, crossings and
/// least damping, with units; a failed case shows its message, a case computed by another build
/// than the file's names that build.
std::string summary_text(const ResultFile& file);

}  // namespace ccflutter::io
