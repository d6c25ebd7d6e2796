#pragma once
// Strip (element Gauss point) loads in dimensional form: MODEL.md §2, paper Eqs. 6-7, 11-15.
//
// Local kinematics at the Gauss point r = [w, w', phi] (EA displacement up, its slope along the
// EA, elastic twist nose up). Loads per unit length [L, M_ea] (lift up, moment about the EA nose
// up):
//
//   x_dot = A x + Br r + Bv r_dot
//   [L, M_ea] = C x + Dr r + Dv r_dot + Da r_ddot        (dots: time derivatives)
//
// with alpha = phi - w' tan(sweep) - w_dot/V_n - (b/V_n)(1/2 + a) phi_dot,  q = c phi_dot / V_n
// (w' = dw/ds is the slope along the EA; MODEL §2 corrects the sign of a in the paper's Eq. 7),
// L = q_n c C_L, M_ea = q_n c^2 C_Mea, C_Mea = C_L^C (x_ea - x_ac) + C_L^I (x_ea - 1/4) + C_M^nc,
// and for Wagner and quasi-steady the Theodorsen apparent-mass terms (Da holds their
// accelerations, which the stability layer moves into the mass matrix).

#include <Eigen/Dense>

#include "ccflutter/aero/section_model.hpp"

namespace ccflutter::aero {

/// Section geometry normal to the elastic axis.
struct StripGeometry {
  double chord;         ///< c [ft or m]
  double elastic_axis;  ///< a: EA aft of mid-chord [semichords]
  double sweep;         ///< sweep angle [rad], positive aft
};

template <class S>
struct StripAeroT {
  using Matrix = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
  Matrix A;                   ///< n x n [1/s]
  Matrix Br;                  ///< n x 3, state input from r
  Matrix Bv;                  ///< n x 3, state input from r_dot
  Matrix C;                   ///< 2 x n, loads from the states
  Eigen::Matrix<S, 2, 3> Dr;  ///< loads from r
  Eigen::Matrix<S, 2, 3> Dv;  ///< loads from r_dot
  Eigen::Matrix<S, 2, 3> Da;  ///< loads from r_ddot (apparent mass; zero for Leishman)
};
using StripAero = StripAeroT<double>;

/// Strip loads per unit length [lbf/ft, lbf ft/ft or N/m, N m/m]; flow.chord must equal
/// geometry.chord. Throws ccflutter::Error as section_state_space() and for |sweep| >= 90 deg.
StripAero strip_aero(AeroModel model, const SectionAirfoil& airfoil, const SectionFlow& flow,
                     const StripGeometry& geometry, const IndicialCoefficients& coefficients = {});
/// The same with the derivatives of a Dual flow and airfoil carried along.
StripAeroT<Dual> strip_aero(AeroModel model, const SectionAirfoilT<Dual>& airfoil,
                            const SectionFlowT<Dual>& flow, const StripGeometry& geometry,
                            const IndicialCoefficients& coefficients = {});

/// Kinematic input matrices of Eq. 11: u = [alpha, q] = K0 r + K1 r_dot (2 x 3 each).
template <class S>
struct StripKinematicsT {
  Eigen::Matrix<S, 2, 3> K0, K1;
};
using StripKinematics = StripKinematicsT<double>;
StripKinematics strip_kinematics(const SectionFlow& flow, const StripGeometry& geometry);

}  // namespace ccflutter::aero
