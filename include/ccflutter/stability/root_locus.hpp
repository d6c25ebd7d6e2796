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

 private:
  const AeroelasticModel& model_;
  std::vector<double> velocities_;
  std::optional<NeutralSubspace> neutral_;
  ModeTracker tracker_;
  RootEvaluator eval_;
  std::vector<std::string> labels_;
  std::vector<double> natural_;
  std::vector<TrackState> states_;
};

/// Decades of density continuation at the first airspeed (from 10^-kContinuationDecades).
constexpr int kContinuationDecades = 6;
/// Step of the density continuation [decades].
constexpr double kContinuationStep = 0.25;

}  // namespace ccflutter::stability
