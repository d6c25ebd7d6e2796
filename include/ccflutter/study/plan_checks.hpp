#pragma once
// Checks at plan time (docs/CONFIG.md, "Checks before running"): the cases of a study that will
// fail for a reason their config alone shows, found before anything is computed. At every
// airspeed of a case the same quantities the aeroelastic model forms first are evaluated, with
// the same functions: the normal Mach number M_n = V cos(sweep) / a against the compressible
// model's lower limit (aero.low_mach: error), and the airfoil table lookups at (M_n, C_mu) of the
// blowing schedule along the span (and at C_mu = 0 for aero.pitch_rate_moment: unblown) against
// the table's grid (extrapolation: error). No structural or aerodynamic model is built.
//
// `ccflutter validate` and `ccflutter run --dry-run` list these problems and exit 2; `ccflutter
// run` lists them as warnings before it starts and computes the study (those cases fail, exit 1).

#include <optional>
#include <string>
#include <vector>

#include "ccflutter/core/error.hpp"
#include "ccflutter/study/loader.hpp"

namespace ccflutter::study {

/// A case that will fail, located at its `flight.velocity` (the key to change).
struct CaseProblem {
  int index = 0;
  std::string id;
  Diagnostic diagnostic;  ///< message: the reason, the failing airspeeds, the first valid one
};

/// Why the first computation at true airspeed `velocity` would fail, or nullopt.
std::optional<std::string> airspeed_problem(const stability::CaseDefinition& c, double velocity);

/// The problem of one case (nullopt when every airspeed passes).
std::optional<CaseProblem> case_problem(const StudyCase& c, const CaseConfig& config);

/// Every case of `study` that will fail, in case order.
std::vector<CaseProblem> plan_problems(const LoadedStudy& study);

/// The problems as one InputError (exit code 2), with a last line counting them.
[[noreturn]] void throw_plan_problems(const std::vector<CaseProblem>& problems,
                                      std::size_t total_cases);

}  // namespace ccflutter::study
