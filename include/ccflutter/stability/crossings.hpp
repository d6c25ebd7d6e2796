#pragma once
// Stability boundaries of a tracked root locus (MODEL.md §4, DESIGN.md §3): every crossing of
// the damping threshold -zeta_s by an oscillatory root (flutter onset/recovery) and of zero by a
// real root (divergence-type), refined by bracketed root finding to 1e-6 relative in airspeed;
// and each mode's least damping with the structural damping that would cure it.

#include <vector>

#include "ccflutter/stability/case_result.hpp"
#include "ccflutter/stability/root_locus.hpp"

namespace ccflutter::stability {

/// Relative airspeed tolerance of refined crossings.
constexpr double kCrossingTolerance = 1e-6;

std::vector<Crossing> find_crossings(const RootLocus& locus, double structural_damping,
                                     double speed_of_sound);

std::vector<MinDamping> find_min_damping(const RootLocus& locus);

}  // namespace ccflutter::stability
