#pragma once
// Stability boundaries of a tracked root locus (MODEL.md §4, DESIGN.md §3), found on the
// continuation knots (never on the output grid): every crossing of the damping threshold -zeta_s
// by an oscillatory root (flutter onset/recovery) and of zero by a real root (divergence-type),
// each mode's least damping and the structural damping that would cure it, all refined between
// the knots to kEventTolerance relative in airspeed, with consistency checks.

#include <string>
#include <vector>

#include "ccflutter/stability/case_result.hpp"
#include "ccflutter/stability/numerics.hpp"
#include "ccflutter/stability/root_locus.hpp"

namespace ccflutter::stability {

/// Relative airspeed tolerance of refined crossings and minima (the contract promises 1e-6).
constexpr double kCrossingTolerance = RootLocus::kEventTolerance;

/// The zeros and interior extrema of a piecewise smooth f over [x_0, x_N], from samples at
/// knots x_0 < ... < x_N (value and slope; a slope of +-inf or NaN where f has a square-root end)
/// and an evaluator for points between them. Each knot interval is also sampled at the
/// stationary points of its cubic Hermite model; an extremum is bracketed wherever the slope
/// changes sign between samples and refined where it could change the sign pattern of f (a
/// minimum between samples not below zero, a maximum between samples below) or, with
/// `least_wanted`, be the least value of f. Then every sign change of f between consecutive
/// samples ("below" is f < 0) is refined. So two zeros inside one knot interval, a hump narrower
/// than it and a tangency (an extremum at f = 0: a minimum, no zero) are all found.
struct EventScan {
  struct Zero {
    double x;
    bool falling;  ///< f goes below zero at x (f < 0 just after)
    Convergence status;
  };
  struct Extremum {
    Sample at;
    bool minimum;
    Convergence status;
  };
  std::vector<Zero> zeros;          ///< increasing x
  std::vector<Extremum> extrema;    ///< the refined interior extrema, increasing x
  Sample least;                     ///< least f over the samples and refined minima
  int evaluations = 0;
  /// Whether the zeros explain the signs of f at every knot and extremum: a sample below zero
  /// lies after an odd number of sign changes from a first sample not below, and so on.
  bool consistent = true;
  std::string inconsistency;        ///< what does not add up
};

EventScan scan_events(const std::vector<Sample>& knots, const ScalarFunction& f, double xtol,
                      bool least_wanted);

/// Crossings, least damping per mode and what the refinements did.
struct CaseEvents {
  std::vector<Crossing> crossings;
  std::vector<MinDamping> min_damping;  ///< one per tracked mode
  std::vector<std::string> notes;       ///< refinements that did not converge
  std::vector<std::string> failures;    ///< consistency violations: the case fails
  int evaluations = 0;                  ///< roots evaluated between knots for the events
};

CaseEvents find_events(const RootLocus& locus, double structural_damping, double speed_of_sound);

}  // namespace ccflutter::stability
