#pragma once
// The tracked root locus of a case: the modes followed from the in-vacuo modes (by a density
// continuation at the first airspeed) along the airspeed sweep, with queries between grid points
// for refining crossings and damping minima.

#include <string>
#include <vector>

#include "ccflutter/stability/aeroelastic_system.hpp"
#include "ccflutter/stability/roots.hpp"
#include "ccflutter/stability/tracking.hpp"

namespace ccflutter::stability {

class RootLocus {
 public:
  /// Track every mode over `velocities` (strictly increasing). Throws on invalid aerodynamics.
  RootLocus(const AeroelasticModel& model, std::vector<double> velocities);

  const std::vector<double>& velocities() const { return velocities_; }
  const std::vector<TrackState>& states() const { return states_; }
  const std::vector<std::string>& labels() const { return labels_; }
  const std::vector<double>& natural_frequencies() const { return natural_; }
  int tracked_modes() const { return static_cast<int>(labels_.size()); }

  /// The tracked root of `mode` at airspeed v, tracked from the grid point at or below v.
  TrackedRoot at(int mode, double v) const;

  /// All roots at airspeed v (for eigen residual checks and root-locus plots).
  RootSet roots(double v) const { return eval_(v); }

  /// zero_crossing_sign() (roots.hpp) at airspeed v, and at grid point k: it changes exactly
  /// where a real root crosses zero.
  bool zero_crossing_sign(double v) const;
  bool zero_crossing_sign_at(std::size_t k) const { return parity_[k]; }

 private:
  /// From `prev` to airspeed v: Newton continuation of every tracked root on the rational form
  /// when it is safe (reduced solver, all roots oscillatory, a confident unambiguous step),
  /// else the full eigen solve with assignment and local step halving.
  /// `mode` >= 0: only that mode's root is wanted (the others may stay at their prediction).
  /// `eval`: all roots at parameter v, for the eigen path (airspeed, or density at the start).
  TrackState step(const TrackState& prev, const TrackState* prev2, double v,
                  const RationalForm& form, int mode, const RootEvaluator& eval) const;
  std::optional<TrackState> newton_step(const TrackState& prev, const TrackState* prev2, double v,
                                        const RationalForm& form, int only) const;
  /// Roots from the eigensolver made accurate to rounding on the rational form.
  void polish(TrackState& s, const RationalForm& form) const;

  const AeroelasticModel& model_;
  std::vector<double> velocities_;
  std::optional<NeutralSubspace> neutral_;
  ModeTracker tracker_;
  RootEvaluator eval_;
  std::vector<std::string> labels_;
  std::vector<double> natural_;
  std::vector<TrackState> states_;
  std::vector<bool> parity_;
  bool fast_;
};

/// Decades of density continuation at the first airspeed (from 10^-kContinuationDecades).
constexpr int kContinuationDecades = 6;
/// Newton continuation hands over to the eigen path when a root comes this close to the real
/// axis (Im p <= k |p|: a pair may be about to split) or its mode shape changes this much.
constexpr double kNewtonMinImag = 0.02;
constexpr double kNewtonMinMac = 0.9;
/// Step of the density continuation [decades].
constexpr double kContinuationStep = 0.25;

}  // namespace ccflutter::stability
