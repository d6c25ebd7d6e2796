#pragma once
// Sensitivities of a case's events to its parameters (SENSITIVITIES.md): the derivative of every
// crossing speed, each mode's least damping (value and location) and its required structural
// damping with respect to each parameter of `analysis.sensitivities`, from the eigenvalue
// derivatives of the tracked roots, never by rerunning the analysis.
//
// For a simple root p of the n x n rational form T(p) z = 0 with left vector y (y^H T(p) = 0),
//   dp/dtheta = -(y^H T_theta z) / (y^H T_p z),
// where T_theta is the central difference of the assembled modal system at fixed p and airspeed
// over the stencil of SensitivityParameter (the modes of the structure moved along with theta,
// Nelson's method, so that the derivative includes the change of the modal basis), or, where theta
// is the level of the blowing schedule (SensitivityParameter::blowing_level), the exact forward-mode
// derivative of the system in that level. With the
// damping ratio zeta(V, theta) of the root and g = zeta + zeta_s the crossing condition:
//   crossing speed      dV_c/dtheta = -(zeta_theta + dzeta_s/dtheta) / zeta_V  (implicit function)
//   least damping       dzeta*/dtheta = zeta_theta at the refined minimum        (envelope theorem)
//   its location        dV*/dtheta = -zeta_Vtheta / zeta_VV
//   divergence speed    dV_d/dtheta = -(w^T X_theta x) / (w^T X_V x), X the zero-root matrix
// zeta_V from the exact T_V (forward mode, roots.hpp); the second derivatives zeta_VV and
// zeta_Vtheta from the second derivatives of the root (a bordered solve for the eigenvector
// derivatives on the n x n form, T_Vp exact, T_VV a difference of the exact T_V at fixed p inside
// one smooth piece of the aerodynamic data, T_Vtheta the parameter's stencil of the exact T_V, or
// for the blowing level the airspeed difference of the exact T_theta).
// Repeated or coalescing roots, tangencies and table grid lines are reported by the row's status,
// never as a number.

#include <complex>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "ccflutter/stability/aeroelastic_system.hpp"
#include "ccflutter/stability/case_result.hpp"
#include "ccflutter/stability/model_builder.hpp"
#include "ccflutter/stability/roots.hpp"

namespace ccflutter::stability {

/// T(p) of a rational form (roots.hpp).
Eigen::MatrixXcd form_at(const RationalForm& form, std::complex<double> p);

/// A root of T(p) z = 0 with its right and left vectors.
struct RootPoint {
  bool converged = false;
  bool repeated = false;     ///< not converged because it is a defective double root
  std::complex<double> p;
  Eigen::VectorXcd z, y;     ///< newton_root's: |z| = 1, y^H T(p) = 0, y^H T_p z = 1
  /// 1 / (|y| ||T_p||_F): about 1 for a well separated simple root, 0 at a repeated root.
  double separation = 0.0;
};

/// newton_root (roots.hpp) from (guess, z0) with the separation of the root.
RootPoint solve_root(const RationalForm& form, std::complex<double> guess, const Eigen::VectorXcd& z0,
                     double scale);

/// dp/dtheta = -y^H D z for D = dT/dtheta at the root (y^H T_p z = 1; root_derivative of
/// roots.hpp with a central or any other stencil for D).
std::complex<double> eigenvalue_derivative(const RootPoint& r, const Eigen::MatrixXcd& D);

/// d zeta for a change dp of a root p (zeta = -Re p / |p|).
double damping_derivative(std::complex<double> p, std::complex<double> dp);

/// Roots closer than this (separation of RootPoint) are reported as repeated: the eigenvalue
/// derivative is unbounded there (a pair about to split into real roots, a coalescence).
constexpr double kRepeatedRootSeparation = 1e-6;

/// Where the aerodynamic data are one smooth piece: airfoil tables interpolate between grid
/// points (bilinear or monotone cubic), so the loads are polynomial in (Mach, C_mu) inside a grid
/// cell and only continuous across its edges, and the compressible model hands over to the
/// incompressible one below normal Mach 0.05. Two airspeeds lie in one piece when every lookup
/// of the case falls in the same cells. Mach and C_mu are monotone in airspeed for every blowing
/// schedule, so one piece is an interval.
bool same_aero_piece(const CaseDefinition& c, double v1, double v2);
/// The piece of airspeed v: the grid cell of every lookup and the model in use (comparable
/// between cases with the same airfoil and mesh).
std::vector<long> aero_piece(const CaseDefinition& c, double v);
/// The largest d <= wanted (halving from wanted, down to 1e-9 v) with v - d and v + d in the piece
/// of v; 0 when v lies on an edge.
double smooth_half_width(const CaseDefinition& c, double v, double wanted);

/// The structural case at every point of a parameter's stencil, with the modes moved along with
/// the parameter to first order (Nelson's method: K, M and their stencil derivative, one bordered
/// sparse solve per elastic mode; the rigid modes rebuilt exactly), so that the signs and order of
/// the modes stay those of `base` and the finite difference of the reduced system is the
/// derivative of the whole analysis, which recomputes the modes. Null entries where the stencil
/// point's structure equals the base's (structural_key).
std::vector<std::shared_ptr<const StructuralCase>> stencil_structures(
    const CaseDefinition& definition, const std::shared_ptr<const StructuralCase>& base,
    const SensitivityParameter& parameter);

/// The tracked root of mode `mode` (index into the case's mode labels) at airspeed v, as the
/// analysis tracks it; nullopt when it cannot be evaluated.
struct RootGuess {
  std::complex<double> p;
  Eigen::VectorXcd z;  ///< in the coordinates of the case's rational form
};
using RootQuery = std::function<std::optional<RootGuess>(int mode, double v)>;

/// What compute_sensitivities needs from an analysed case.
struct SensitivityInputs {
  const AeroelasticModel& model;
  std::shared_ptr<const StructuralCase> structure;  ///< the model's structure
  const std::vector<std::string>& labels;           ///< tracked mode labels
  RootQuery root;
  const std::vector<Crossing>& crossings;
  const std::vector<MinDamping>& min_damping;
  const std::vector<double>& velocity;    ///< output airspeeds
  const Eigen::MatrixXcd& eigenvalue;     ///< tracked roots at them [nV, nM]
  double scale = 1.0;                     ///< [rad/s] floor of root magnitudes (RootLocus::scale)
};

/// One row per event quantity and parameter of definition.sensitivities (event-major).
std::vector<Sensitivity> compute_sensitivities(const SensitivityInputs& in);

}  // namespace ccflutter::stability
