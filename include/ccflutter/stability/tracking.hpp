#pragma once
// Mode tracking along a continuation parameter (airspeed, or air density at the first airspeed
// to start from the in-vacuo modes). At each step the tracked modes are matched to the new roots
// by an optimal assignment on a cost combining eigenvector correlation (MAC of the modal parts)
// and distance from the predicted eigenvalue; a match whose runner-up is nearly as good has a
// low confidence, and the step is then halved locally.
//
// A complex pair that splits into two real roots keeps its label and reports the root with the
// larger real part (the less stable one); its other real root is its "partner".

#include <complex>
#include <functional>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "ccflutter/stability/case_definition.hpp"
#include "ccflutter/stability/roots.hpp"

namespace ccflutter::stability {

/// What a tracked mode's root is at one parameter value.
enum class RootKind {
  Oscillatory,  ///< a complex pair; p in the upper half plane
  Real,         ///< one real root (its pair partner, if any, is not known)
  RealPair,     ///< two real roots from a split pair: p the larger, partner the smaller
};

struct TrackedRoot {
  std::complex<double> p;     ///< reported root [rad/s]
  Eigen::VectorXcd z;         ///< its vector (rational-form coordinates, unit norm)
  bool has_partner = false;   ///< a real pair from a split: the other real root below
  std::complex<double> partner;
  Eigen::VectorXcd partner_z;  ///< vector of the partner
  double residual = 0.0;      ///< rational_residual of the reported root (roots.hpp)
  std::complex<double> dp = 0.0;        ///< d p / d t (continuation parameter)
  std::complex<double> dpartner = 0.0;  ///< d partner / d t
  bool has_derivative = false;          ///< dp (and dpartner) are known

  /// One root (oscillatory or real), and a real pair (p the larger).
  static TrackedRoot single(std::complex<double> p, Eigen::VectorXcd z, double residual = 0.0);
  static TrackedRoot real_pair(std::complex<double> p, Eigen::VectorXcd z, std::complex<double> partner,
                               Eigen::VectorXcd partner_z, double residual = 0.0);
  RootKind kind() const;
  /// Pair coordinates of an oscillatory root or a real pair: centre m = Re of the mean of the
  /// two roots and discriminant d = ((p1 - p2) / 2)^2 (d < 0: complex), with their derivatives.
  /// Smooth through a split, where p itself has a square-root singularity.
  double center() const;
  double discriminant() const;
  double center_slope() const;
  double discriminant_slope() const;
};

/// The roots of a pair from its coordinates: upper (or larger real) root first.
std::pair<std::complex<double>, std::complex<double>> pair_roots(double center, double discriminant);

struct TrackState {
  double t = 0.0;                   ///< continuation parameter value
  std::vector<TrackedRoot> roots;   ///< one per tracked mode
  std::vector<double> confidence;   ///< per mode, 1 = unambiguous
  std::vector<int> flagged;         ///< per mode, 1 when the minimum step was reached ambiguous
  AirspeedNotes notes;
  bool parity = false;              ///< zero_crossing_sign (roots.hpp) at t (airspeed knots)
  bool eigen = false;               ///< reached by the eigen path
};

/// Roots of the system at a parameter value.
using RootEvaluator = std::function<RootSet(double t)>;

class ModeTracker {
 public:
  /// `frequency_scale` [rad/s]: a typical structural frequency, the floor of distance scaling.
  ModeTracker(TrackingOptions options, double frequency_scale);

  /// Match a root set to the modes of `prev` (predicted by linear extrapolation through
  /// `prev2` when given).
  TrackState match(const RootSet& roots, double t, const TrackState& prev,
                   const TrackState* prev2) const;

  /// From `prev` to parameter `t`, halving the step locally while a match is ambiguous.
  TrackState advance(const RootEvaluator& eval, const TrackState& prev, const TrackState* prev2,
                     double t) const;

  /// Initial state: elastic mode i expected at i * omega_i with modal part e_i (`expected`
  /// holds omega_i and the mode's coordinate index); `near_zero_modes` more modes (the short
  /// period) taken as the remaining roots closest to zero.
  TrackState start(const RootSet& roots, double t, const std::vector<std::pair<double, int>>& expected,
                   int near_zero_modes, int modal_dofs) const;

 private:
  double cost(const TrackedRoot& predicted, const Candidate& c) const;
  TrackState assign(const RootSet& roots, double t, const std::vector<TrackedRoot>& predicted) const;

  TrackingOptions options_;
  double scale_floor_;
};

/// MAC of two complex vectors: |a^H b|^2 / (|a|^2 |b|^2).
double mac(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b);

/// Damping ratio zeta = -Re p / |p| (Eq. 19); 0 for p = 0.
double damping_ratio(std::complex<double> p);

}  // namespace ccflutter::stability
