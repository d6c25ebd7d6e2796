#pragma once
// The outcome of one case: the tracked root locus against airspeed, crossings and damping
// figures of merit (DESIGN.md §3, §5). Plain data; the io layer writes it to HDF5.

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "ccflutter/core/units.hpp"

namespace ccflutter::stability {

enum class CrossingKind { FlutterOnset, FlutterRecovery, DivergenceOnset, DivergenceRecovery };
const char* to_string(CrossingKind k);
/// Inverse of to_string; throws Error for an unknown name.
CrossingKind crossing_kind_from_string(const std::string& s);

/// A mode crossing the stability boundary: an oscillatory root through zeta = -zeta_s (flutter)
/// or a real root through zero (divergence-type).
struct Crossing {
  std::string mode;           ///< tracked mode label
  CrossingKind kind;
  double velocity;            ///< refined to 1e-6 relative [ft/s or m/s]
  double frequency;           ///< Im p at the crossing [rad/s] (0 for divergence)
  double mach;                ///< freestream Mach number at the crossing
  double damping_threshold;   ///< -zeta_s
  bool at_sweep_start = false;  ///< unstable at the first airspeed: onset reported there
};

/// A mode's least damping over the sweep and the structural damping that would cure it.
struct MinDamping {
  std::string mode;
  double damping;    ///< least damping ratio over the sweep (refined between grid points)
  double velocity;   ///< where it occurs
  /// max(0, -min zeta) over the airspeeds where the mode is an oscillatory root
  double required_structural_damping;
};

/// The mode at a crossing (mode_shape.hpp): its root at the refined crossing airspeed and the
/// wing's motion q(s, t) = Re(x(s) e^{p t}) along the span, normalised so that the largest of
/// |bending| and |twist| over the nodes is 1 at phase 0.
struct CrossingMode {
  int crossing = 0;             ///< row of CaseResult::crossings
  std::string mode;             ///< the crossing's mode label
  CrossingKind kind = CrossingKind::FlutterOnset;
  double velocity = 0.0;        ///< the crossing airspeed [ft/s or m/s]
  std::complex<double> eigenvalue;  ///< p of the root there [rad/s] (about 0 for divergence)
  double residual = 0.0;        ///< ||T(p) z~|| / (||T(p)|| ||z~||) of the root (roots.hpp)
  double semichord = 0.0;       ///< b the bending is measured in [ft or m]
  bool rigid_body_known = true;  ///< false: a free aircraft's divergence (p = 0), elastic part only
  std::vector<std::string> coordinate;  ///< [nM] retained modes: PL, PT (aircraft), 1B, 1T, ...
  Eigen::VectorXcd modal;       ///< [nM] modal coordinates z (scaled as the shape)
  std::vector<double> station;  ///< [nS] nodes along the EA from the root [ft or m]; {0} a section
  Eigen::VectorXcd bending;     ///< [nS] w / b (semichords)
  Eigen::VectorXcd twist;       ///< [nS] phi [rad]
  std::complex<double> plunge = 0.0;  ///< fuselage w0 / b (aircraft; 0 otherwise)
  std::complex<double> pitch = 0.0;   ///< fuselage theta0 [rad] (aircraft; 0 otherwise)

  /// |z_i|^2 / sum |z_k|^2: share of the structural kinetic energy in retained mode i.
  double participation(int i) const;
};

/// The derivative of one event quantity with respect to one parameter of
/// `analysis.sensitivities` (SENSITIVITIES.md; stability/sensitivity.hpp).
struct Sensitivity {
  std::string parameter;        ///< config key path
  std::string parameter_units;  ///< as written in configs ("" when not known)
  double parameter_value;       ///< theta [config units]
  double step;                  ///< finite-difference step of the assembled system in theta
  std::string quantity;         ///< crossing kind, least_damping, least_damping_velocity, required_structural_damping
  std::string mode;             ///< tracked mode label
  double event_velocity;        ///< airspeed of the event [ft/s or m/s]
  double quantity_value;        ///< y [ft/s or m/s for speeds, 1 for damping ratios]
  double derivative;            ///< dy/dtheta [y units per config unit]; NaN when not defined
  double normalised;            ///< theta/y dy/dtheta [1]; NaN where theta or y is 0
  std::string status;           ///< ok, or why the derivative is fixed or undefined (SENSITIVITIES.md)
};

/// Units of a sensitivity's quantity: "1" for damping ratios, the velocity units for speeds.
std::string sensitivity_quantity_units(const std::string& quantity, const std::string& velocity_units);

/// How the root locus of a case was computed (`run -v`, the benchmarks; not results).
struct SolverCounts {
  int knots = 0;              ///< continuation knots over the airspeed range
  int start_steps = 0;        ///< density-continuation knots at the first airspeed
  int rejected_steps = 0;     ///< continuation steps retried smaller
  int eigen_steps = 0;        ///< steps taken by the eigen path (Newton could not continue)
  int eigen_solves = 0;       ///< eigen solves of the state matrix in all
  int newton_solves = 0;      ///< Newton solves of one root on the rational form
  int event_evaluations = 0;  ///< roots evaluated between knots to refine the events
  int transitions = 0;        ///< pairs that split into two real roots or joined
};

enum class CaseStatus { Ok, Failed };
const char* to_string(CaseStatus s);

struct CaseResult {
  CaseStatus status = CaseStatus::Ok;
  std::string message;                  ///< why a case failed; empty when ok
  UnitSystem units = UnitSystem::US;
  std::vector<double> velocity;         ///< [nV] true airspeed [ft/s or m/s]
  std::vector<double> mach;             ///< [nV] freestream Mach number
  std::vector<std::string> mode_label;  ///< [nM] tracked modes (SP, 1B, 2B, 1T, ...)
  std::vector<double> natural_frequency;  ///< [nM] in-vacuo [rad/s] (0 for SP)
  Eigen::MatrixXcd eigenvalue;          ///< [nV, nM] tracked roots p = sigma + i w [rad/s]
  Eigen::MatrixXd damping;              ///< [nV, nM] zeta = -sigma / |p|
  Eigen::MatrixXd frequency;            ///< [nV, nM] w = Im p [rad/s]
  Eigen::MatrixXd tracking_confidence;  ///< [nV, nM] 1 = unambiguous match
  Eigen::MatrixXi tracking_flagged;     ///< [nV, nM] 1 where the minimum step was reached
  std::vector<Crossing> crossings;
  std::vector<MinDamping> min_damping;  ///< one per tracked mode
  std::vector<CrossingMode> crossing_modes;  ///< the mode at each crossing (one per crossing)
  std::vector<std::string> notes;       ///< what the run did that a reader must know
  std::vector<Sensitivity> sensitivities;  ///< analysis.sensitivities (empty when none asked)
  SolverCounts solver;                  ///< how the roots were computed
};

}  // namespace ccflutter::stability
