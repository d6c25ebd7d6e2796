#pragma once
// The tracked root locus of a case: the modes followed from the in-vacuo modes (by a density
// continuation at the first airspeed) along the airspeed range with their own step control
// (continuation.hpp), then evaluated at the output airspeeds. The continuation knots depend only
// on the first and last airspeed, never on the output grid, so everything found on them (the
// crossings and minima of crossings.hpp) is the same for any output grid over the same range.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ccflutter/stability/aeroelastic_system.hpp"
#include "ccflutter/stability/continuation.hpp"
#include "ccflutter/stability/roots.hpp"
#include "ccflutter/stability/tracking.hpp"

namespace ccflutter::stability {

/// Airspeed family of a model: T~(p; V) at the case density (deflated for an aircraft).
class AirspeedFamily : public RootFamily {
 public:
  explicit AirspeedFamily(const AeroelasticModel& model);
  RationalForm form(double velocity) const override;
  /// form(velocity) with its exact airspeed derivative dT/dV (RationalForm::derivative).
  RationalForm form_with_derivative(double velocity) const override;
  RootSet roots(double velocity, const RationalForm& form) const override;

 private:
  const AeroelasticModel& model_;
  std::optional<NeutralSubspace> neutral_;
};

/// Density family at one airspeed: T~(p; s) at density s^2 times the case density.
class DensityFamily : public RootFamily {
 public:
  DensityFamily(const AeroelasticModel& model, double velocity);
  RationalForm form(double s) const override;
  /// form(s) with its exact derivative dT/ds.
  RationalForm form_with_derivative(double s) const override;
  RootSet roots(double s, const RationalForm& form) const override;

 private:
  const AeroelasticModel& model_;
  std::optional<NeutralSubspace> neutral_;
  double velocity_;
};

/// Every root of the state matrix at an airspeed with vectors in the form's coordinates.
RootSet roots_in_form_coordinates(const ModalSystem& system, double velocity,
                                  const std::optional<NeutralSubspace>& neutral,
                                  const RationalForm& form);

class RootLocus {
 public:
  /// Track every mode over [velocities.front(), velocities.back()] and evaluate it at
  /// `velocities` (strictly increasing). Throws on invalid aerodynamics or lost roots.
  RootLocus(const AeroelasticModel& model, std::vector<double> velocities);

  const std::vector<double>& velocities() const { return velocities_; }
  /// The tracked roots at the output airspeeds.
  const std::vector<TrackState>& states() const { return states_; }
  /// The continuation knots over the airspeed range (with slopes and zero_crossing_sign).
  const std::vector<TrackState>& knots() const { return knots_; }
  const std::vector<std::string>& labels() const { return labels_; }
  const std::vector<double>& natural_frequencies() const { return natural_; }
  int tracked_modes() const { return static_cast<int>(labels_.size()); }
  bool aircraft() const { return neutral_.has_value(); }
  /// [rad/s] floor of root magnitudes (1e-3 of the lowest elastic frequency).
  double scale() const { return scale_; }

  /// The root of `mode` at v between knots k and k + 1 (with its slope dp/dV when `slopes`).
  std::optional<TrackedRoot> at(std::size_t k, int mode, double v, bool slopes) const;
  /// Knot interval containing v.
  std::size_t interval(double v) const;
  /// Where mode `mode` changes between oscillatory and real inside knot interval k; cached.
  std::optional<double> transition(std::size_t k, int mode, double* center = nullptr) const;

  /// All roots at airspeed v (the eigen path; vectors in form coordinates).
  RootSet roots(double v) const;
  /// The rational form at v.
  RationalForm form(double v) const { return family_.form(v); }
  /// The rational form at v with its exact airspeed derivative dT/dV (docs/CONTINUATION.md).
  RationalForm form_with_derivative(double v) const { return family_.form_with_derivative(v); }
  /// The real positive roots of the state matrix at the first airspeed, with vectors (from one
  /// eigen solve there: the untracked unstable roots at the sweep start are among them; the
  /// vectors are computed only when there is one).
  const RootSet& start_roots() const { return start_roots_; }

  /// Relative tolerance of refined events (crossings, minima, splits).
  static constexpr double kEventTolerance = 1e-10;

  /// Steps, eigen solves and evaluations so far (the start and the airspeed continuation).
  ContinuationCounts counts() const;
  const ContinuationCounts& start_counts() const { return start_counts_; }

 private:
  TrackState start_at_first_airspeed();

  const AeroelasticModel& model_;
  std::vector<double> velocities_;
  std::optional<NeutralSubspace> neutral_;
  AirspeedFamily family_;
  double scale_;
  std::vector<std::string> labels_;
  std::vector<double> natural_;
  std::unique_ptr<Continuation> continuation_;
  ContinuationCounts start_counts_;
  std::vector<TrackState> knots_;
  std::vector<TrackState> states_;
  RootSet start_roots_;
  mutable std::map<std::pair<std::size_t, int>, std::optional<std::pair<double, double>>> transitions_;
};

/// Continuation of the density at the first airspeed starts from 10^-6 of the case density.
constexpr double kStartDensityFactor = 1e-6;

}  // namespace ccflutter::stability
