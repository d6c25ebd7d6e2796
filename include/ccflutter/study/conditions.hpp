#pragma once
// The conditions of a case that its outcomes are read with (density for EAS, speed of sound,
// the available structural damping), for the result file (io::CaseConditions).

#include "ccflutter/io/result_file.hpp"
#include "ccflutter/stability/case_definition.hpp"

namespace ccflutter::study {

/// From a validated case.
io::CaseConditions case_conditions(const stability::CaseDefinition& c);

/// Fill the conditions a result file does not hold (written before they were stored) from each
/// case's resolved config, by the rules of the config reader (docs/CONFIG.md): flight.density
/// and flight.speed_of_sound, else the ISA at flight.altitude (default 0); zeta_s from
/// wing.structural_damping or section.structural_damping (default 0). A config that cannot be
/// read leaves them unknown (NaN).
void fill_missing_conditions(io::ResultFile& file);

}  // namespace ccflutter::study
