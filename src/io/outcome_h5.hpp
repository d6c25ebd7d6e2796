#pragma once
// Outcome and design tables in a result file (src/io only): /study/outcomes/<table>, one
// compound dataset per table (docs/OUTCOMES.md "HDF5 layout").

#include <vector>

#include "ccflutter/io/hdf5.hpp"
#include "ccflutter/io/table.hpp"

namespace ccflutter::io {

/// Create group "outcomes" in `study` holding `tables` (attribute "tables" lists them in order).
void write_outcome_group(const h5::Group& study, const std::vector<OutcomeTable>& tables);
/// Every table of an "outcomes" group, in its order.
std::vector<OutcomeTable> read_outcome_group(const h5::Group& outcomes);
/// The names of the tables computed from the cases ("modes", "cases", "events"): a reader of a
/// result file keeps only the others (the design tables) in ResultFile::design_tables.
bool is_computed_table(const std::string& name);

}  // namespace ccflutter::io
