#pragma once
// Section (2-D) unsteady aerodynamics in coefficient form: MODEL.md §3, paper Eqs. 3-5.
//
//   x' = A x + B u,   u = [alpha, q]   alpha at the quarter chord [rad], q = theta_dot c / V
//   y  = C x + D u,   y = [c_hat, C_L^I, C_M^nc]
//
// c_hat is the circulatory lift per unit lift slope (C_L^C = lift_slope * c_hat), so that the
// elastic-axis moment needs only lift_slope and moment_slope, never x_ac (MODEL §2). C_L^I is the
// impulsive lift, C_M^nc the sum of the moments about the quarter chord that are not carried by
// the circulatory lift (Leishman: C_M^C + C_M^I; Wagner and quasi-steady: 0, their apparent mass
// is dimensional, see strip.hpp). Time is in seconds; V, M are the normal components (MODEL §0).

#include <Eigen/Dense>

#include "ccflutter/core/dual.hpp"

namespace ccflutter::aero {

enum class AeroModel { Leishman, Wagner, QuasiSteady };
const char* to_string(AeroModel m);

/// Leishman (1988) indicial coefficients, defaults of MODEL §3.
struct IndicialCoefficients {
  double A1 = 0.3, b1 = 0.14, A2 = 0.7, b2 = 0.53;  ///< circulatory lift
  double A3 = 1.5, b3 = 0.25, A4 = -0.5, b4 = 0.1;  ///< impulsive alpha-moment
  double A5 = 1.0, b5 = 5.0;                        ///< circulatory pitch-rate moment
  double kappa = 1.0;                               ///< empirical factor on the K's
};

/// Lowest normal Mach number of the compressible model (MODEL §3).
constexpr double kLeishmanMinMach = 0.05;
/// Mach numbers at or above this are rejected (strip theory, subsonic only).
constexpr double kMaxMach = 0.95;

/// Steady section data at the operating point [per rad]. S = Dual carries d/dt of each number
/// (the airspeed derivative of the rational form, core/dual.hpp).
template <class S>
struct SectionAirfoilT {
  S lift_slope = 2.0 * 3.14159265358979323846;  ///< dCl/dalpha
  S moment_slope = 0.0;                         ///< dCm_c/4/dalpha = lift_slope (1/4 - x_ac)
  /// Slope in Leishman's circulatory pitch-rate couple C_M^C = -(slope/16) ... (Eq. 3b);
  /// the unblown slope by default (MODEL §3, aero.pitch_rate_moment).
  S pitch_rate_lift_slope = 2.0 * 3.14159265358979323846;
};
using SectionAirfoil = SectionAirfoilT<double>;

/// Flow normal to the elastic axis at a section.
template <class S>
struct SectionFlowT {
  S velocity;    ///< V_n [ft/s or m/s], > 0
  S mach;        ///< M_n
  double chord;  ///< chord normal to the EA [ft or m]
  S density;     ///< [slug/ft^3 or kg/m^3]
};
using SectionFlow = SectionFlowT<double>;

/// A linear state-space section model (see the file comment for the meaning of rows).
template <class S>
struct SectionStateSpaceT {
  using Matrix = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
  Matrix A;  ///< n x n [1/s]
  Matrix B;  ///< n x 2
  Matrix C;  ///< 3 x n, rows c_hat, C_L^I, C_M^nc
  Matrix D;  ///< 3 x 2
};
using SectionStateSpace = SectionStateSpaceT<double>;

/// The section model of `model` (Leishman 8 states, Wagner 2 states, quasi-steady 0 states).
/// Throws ccflutter::Error for Leishman below kLeishmanMinMach or at/above kMaxMach, and for
/// every model when the velocity or the chord is not > 0. Wagner and quasi-steady ignore M.
SectionStateSpace section_state_space(AeroModel model, const SectionAirfoil& airfoil,
                                      const SectionFlow& flow,
                                      const IndicialCoefficients& coefficients = {});
/// The same with derivatives carried along (the checks look at the values).
SectionStateSpaceT<Dual> section_state_space(AeroModel model, const SectionAirfoilT<Dual>& airfoil,
                                             const SectionFlowT<Dual>& flow,
                                             const IndicialCoefficients& coefficients = {});

}  // namespace ccflutter::aero
