#pragma once
// Study-level outcome tables (docs/OUTCOMES.md): what a designer asks of a sweep, one row per
// case and mode, one row per case, one row per crossing, computed from the cases of a result file
// alone. write_result_file stores them under /study/outcomes/ (so `run` and `merge` write the
// same tables from the same cases); `ccflutter table` prints them as text, CSV or JSON.
//
// Speeds are true airspeed (TAS, the airspeed of the root locus) and equivalent airspeed
// EAS = TAS sqrt(rho / rho_SL), rho the case's density and rho_SL the ISA sea-level density of
// its unit system (0.0023769 slug/ft^3, 1.225 kg/m^3).

#include <string>
#include <vector>

#include "ccflutter/io/result_file.hpp"
#include "ccflutter/io/table.hpp"

namespace ccflutter::io {

/// The three tables computed from the cases (in case index order; a failed case has its row in
/// "cases" and none in "modes" or "events"):
///   "modes":  per case and tracked mode: swept parameters, first flutter onset (TAS, EAS, Mach,
///             frequency), last flutter recovery, first divergence onset and last recovery, least
///             damping and where (TAS, EAS), required structural damping.
///   "cases":  per case: flight condition, airspeed range, the first instability of any mode
///             (kind, mode, TAS, EAS, Mach, frequency), the largest required damping and its mode.
///   "events": per crossing of every mode: kind, occurrence, TAS, EAS, Mach, frequency.
/// Columns and their meaning: docs/OUTCOMES.md.
std::vector<OutcomeTable> outcome_tables(const ResultFile& file);

/// EAS of a true airspeed at `density` in `units` (NaN if the density is unknown).
double equivalent_airspeed(double tas, double density, UnitSystem units);

/// The value of outcome column `column` of the "modes" table (mode given) or the "cases" table
/// (mode empty) for one case, as outcome_tables() would give it; NaN if the case has no such
/// mode or the event does not occur. Throws Error for an unknown column.
double case_outcome(const ResultCase& c, const std::string& column, const std::string& mode);
/// The numeric outcome columns a search may target (docs/OUTCOMES.md), per table.
std::vector<std::string> mode_outcome_columns();
std::vector<std::string> case_outcome_columns();

/// Rows of `table` where `where` holds (docs/OUTCOMES.md "Filter expressions"); an empty
/// expression keeps every row. A malformed expression or an unknown column throws InputError
/// with the 1-based character position in the expression (key path "--where").
OutcomeTable filter_rows(const OutcomeTable& table, const std::string& where);

/// CSV (RFC 4180: header of column names, numbers in shortest round-trip form, empty for NaN,
/// texts quoted when needed): `pandas.read_csv(path)` reads it as it is.
std::string table_csv(const OutcomeTable& table);
/// {"schema": "ccflutter-outcomes", "version": 1, "table": name, "attributes": {..},
///  "columns": [{"name", "units"}], "rows": [{column: value}]}; NaN is null.
std::string table_json(const OutcomeTable& table, const std::string& study);
/// Aligned text of `columns` (all when empty), a header line with units.
std::string table_text(const OutcomeTable& table, const std::vector<std::string>& columns = {});

// ---- design tables (study/adaptive.hpp) -------------------------------------------------------
// A search or refine study stores a "tasks" table (one row per task: a combination of the other
// swept parameters; first column "task", attribute "tasks" = how many the whole study has) and
// its results table ("search" or "refine", first column "task").

/// Merge the design tables of shards: rows concatenated and ordered by their first column (the
/// task), attributes from the first shard. InputError if the shards' tables or attributes differ.
std::vector<OutcomeTable> merge_design_tables(const std::vector<std::vector<OutcomeTable>>& shards);
/// Whether the "tasks" table covers every task 0 .. tasks-1 (true when there are no tables).
bool design_tables_complete(const std::vector<OutcomeTable>& tables);

}  // namespace ccflutter::io
