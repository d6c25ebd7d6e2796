#pragma once
// The aeroelastic system of a case at one airspeed (paper Eqs. 14-18, MODEL.md §4):
//
//   M z'' + K z = Q,   Q = F x + Ka z + Ca z',   x' = A x + G1 z + G2 z'
//
// in the retained modes z (q = Phi z), assembled strip by strip, and its first-order state
// matrix of Eq. 18 with state [z, z', x].

#include <memory>
#include <vector>

#include <Eigen/Dense>

#include "ccflutter/aero/strip.hpp"
#include "ccflutter/stability/case_definition.hpp"
#include "ccflutter/stability/model_builder.hpp"

namespace ccflutter::stability {

/// The retained modes seen by one strip: w, w', phi at its Gauss point (3 x n).
struct ModalStrip {
  int element;
  double station;  ///< along the EA [ft or m]
  double weight;   ///< quadrature weight [ft or m]
  Eigen::MatrixXd shape;
};

/// What the aerodynamics did at one airspeed (recorded in the case).
struct AirspeedNotes {
  double mach = 0.0;             ///< normal Mach number of the strips
  bool incompressible = false;   ///< low_mach: incompressible was applied
  bool clamped = false;          ///< an airfoil lookup lay outside the table and was clamped
  double cmu_min = 0.0, cmu_max = 0.0;  ///< blowing coefficient range over the strips
  double lift_slope_min = 0.0, lift_slope_max = 0.0;  ///< [per rad]
  bool full_fallback = false;    ///< reduced solver asked for, strips do not share poles
};

/// Modal matrices of Eq. 16-17 at one airspeed (aero states stacked strip by strip). S = Dual:
/// each number with its derivative along the flight parameter (modal_system_derivative).
template <class S>
struct ModalSystemT {
  using Matrix = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
  Matrix M, C, K;    ///< n x n: M = I + apparent mass; C = -Ca (+ modal damping); K = K_s - Ka
  Matrix F;          ///< n x s: modal forces from the aero states
  Matrix A;          ///< s x s: aero state matrix
  Matrix G1, G2;     ///< s x n: state inputs from z and z'
  /// The aggregated layout of the reduced solver: the states in blocks of n, one per pole, with
  /// F = [I ... I] and A = diag(lambda_j I_n); these are the lambda_j (empty: states stacked strip
  /// by strip). A system built without its state blocks (modal_system(.., false)) has F and A
  /// empty: only G1, G2 and these poles, all the rational form needs.
  std::vector<S> block_poles;
  AirspeedNotes notes;
  int modes() const { return static_cast<int>(M.rows()); }
  int states() const { return static_cast<int>(A.rows()); }
};
using ModalSystem = ModalSystemT<double>;

/// How the flight condition moves along a continuation parameter t: dV/dt and the derivative of
/// the density factor (airspeed family: {1, 0}; density family s, factor s^2: {0, 2 s}).
struct FlightRate {
  double velocity = 1.0;
  double density_factor = 0.0;
  /// d(level)/dt of the blowing schedule's level (aero::blowing_cmu): {0, 0, 1} differentiates
  /// the system with respect to the level itself at fixed airspeed (sensitivities).
  double blowing_level = 0.0;
};

class AeroelasticModel {
 public:
  AeroelasticModel(CaseDefinition definition, std::shared_ptr<const StructuralCase> structure);

  /// Eq. 16-17 at true airspeed `velocity`; `density_factor` scales the air density (used to
  /// continue the roots from the in-vacuo modes). Throws Error where the aerodynamics is invalid.
  /// `state_blocks` false: an aggregated system leaves F and A empty (see ModalSystem::block_poles).
  ModalSystem modal_system(double velocity, double density_factor = 1.0, bool state_blocks = true) const;

  /// The same system with every number carrying its exact derivative d/dt along `rate` (forward
  /// mode through the airfoil lookups, blowing, section model, strips and tail): values() of it
  /// equal modal_system() to rounding, derivatives() are dM/dt, ..., and the poles' d lambda/dt.
  ModalSystemT<Dual> modal_system_derivative(double velocity, double density_factor, FlightRate rate,
                                             bool state_blocks = false) const;

  /// The first-order state matrix of Eq. 18, state [z, z', x].
  static Eigen::MatrixXd state_matrix(const ModalSystem& s);

  const CaseDefinition& definition() const { return definition_; }
  const StructuralCase& structure() const { return *structure_; }
  const std::vector<ModalStrip>& strips() const { return strips_; }
  int modes() const { return static_cast<int>(structure_->basis.modes.size()); }
  int rigid_modes() const { return structure_->basis.rigid_modes; }
  /// Natural frequencies of the retained modes [rad/s].
  Eigen::VectorXd natural_frequencies() const;

 private:
  template <class S>
  ModalSystemT<S> build(S velocity, S density_factor, double blowing_level_rate, bool state_blocks) const;
  template <class S>
  static bool shares_poles(const std::vector<aero::StripAeroT<S>>& strips);
  template <class S>
  static void add_direct_terms(const ModalStrip& st, const aero::StripAeroT<S>& a, ModalSystemT<S>& s);
  template <class S>
  void stack_states(const std::vector<aero::StripAeroT<S>>& strips, ModalSystemT<S>& s) const;
  template <class S>
  void aggregate_states(const std::vector<aero::StripAeroT<S>>& strips, ModalSystemT<S>& s) const;
  template <class S>
  void assemble_uniform(const aero::StripAeroT<S>& a, ModalSystemT<S>& s, bool state_blocks) const;
  /// The aerodynamics is the same on every strip (no spanwise variation of blowing).
  bool uniform_span() const;

  CaseDefinition definition_;
  std::shared_ptr<const StructuralCase> structure_;
  std::vector<ModalStrip> strips_;
  Eigen::MatrixXd rigid_rows_;  ///< 2 x n: w0 and theta0 of each mode (aircraft)
  /// Strip integrals of the modal kinematics (w, w', phi): column 3 i + b is Gamma_ab, a the i-th
  /// row the loads work on (w, phi), stored column-major (n^2 x 6), so that sum_ab P(a,b) Gamma_ab
  /// of many P is one matrix product.
  Eigen::MatrixXd gamma_;
};

}  // namespace ccflutter::stability
