#include "ccflutter/aero/strip.hpp"

#include <cmath>

#include <fmt/format.h>

#include "ccflutter/core/error.hpp"
#include "ccflutter/core/units.hpp"

namespace ccflutter::aero {

namespace {

template <class S>
void check_geometry(const SectionFlowT<S>& flow, const StripGeometry& g) {
  if (!(g.chord > 0.0) || !std::isfinite(g.chord)) {
    throw Error(fmt::format("strip aerodynamics: chord must be > 0, got {}", g.chord));
  }
  if (!(std::abs(g.sweep) < 0.5 * units::kPi)) {
    throw Error(fmt::format("strip aerodynamics: sweep must lie in (-90, 90) deg, got {} deg",
                            g.sweep / units::kDegree));
  }
  if (!std::isfinite(g.elastic_axis)) {
    throw Error("strip aerodynamics: elastic_axis must be finite");
  }
  const double v = value(flow.velocity);
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw Error(fmt::format("strip aerodynamics: normal velocity must be > 0, got {}", v));
  }
  if (std::abs(flow.chord - g.chord) > 1e-12 * g.chord) {
    throw Error(fmt::format("strip aerodynamics: flow chord {} differs from geometry chord {}",
                            flow.chord, g.chord));
  }
}

/// Maps the section outputs y = [c_hat, C_L^I, C_M^nc] to [L, M_ea] per unit length (Eq. 12).
/// C_L = lift_slope c_hat + C_L^I and
/// C_Mea = C_L^C (x_ea - x_ac) + C_L^I (x_ea - 1/4) + C_M^nc (MODEL §2, corrected Eq. 6), with
/// C_L^C (x_ea - x_ac) = [lift_slope (x_ea - 1/4) + moment_slope] c_hat, so x_ac is never formed.
template <class S>
Eigen::Matrix<S, 2, 3> load_map(const SectionAirfoilT<S>& airfoil, const SectionFlowT<S>& flow,
                                const StripGeometry& g) {
  const double c = g.chord;
  const S q_n = 0.5 * flow.density * flow.velocity * flow.velocity;
  const double arm = 0.25 + 0.5 * g.elastic_axis;  // x_ea - 1/4 [chords], x_ea = 0.5 + a/2
  Eigen::Matrix<S, 2, 3> P;
  // clang-format off
  P << airfoil.lift_slope,                                    1.0,     0.0,
       c * (airfoil.lift_slope * arm + airfoil.moment_slope), c * arm, c;
  // clang-format on
  return (q_n * c) * P;
}

/// Theodorsen's apparent mass per unit length (w up, phi nose up, V = V_n, MODEL §3):
/// L_nc = pi rho b^2 (-w_ddot + V phi_dot - b a phi_ddot),
/// M_ea,nc = pi rho b^2 [-b a w_ddot - V b (1/2 - a) phi_dot - b^2 (1/8 + a^2) phi_ddot];
/// the accelerations go into Da (the stability layer's aeroelastic mass matrix).
template <class S>
void add_apparent_mass(const SectionFlowT<S>& flow, const StripGeometry& g, StripAeroT<S>& s) {
  const double b = 0.5 * g.chord;
  const double a = g.elastic_axis;
  const S V = flow.velocity;
  const S m = units::kPi * flow.density * b * b;  // apparent mass per length
  s.Dv(0, 2) += m * V;
  s.Dv(1, 2) += -m * V * b * (0.5 - a);
  // clang-format off
  s.Da << -m,         0.0, -m * b * a,
          -m * b * a, 0.0, -m * b * b * (0.125 + a * a);
  // clang-format on
}

template <class S>
StripKinematicsT<S> kinematics(const SectionFlowT<S>& flow, const StripGeometry& geometry) {
  check_geometry(flow, geometry);
  const S V = flow.velocity;
  const double c = geometry.chord;
  const double b = 0.5 * c;
  const double a = geometry.elastic_axis;
  StripKinematicsT<S> k;
  // Eq. 11 with MODEL §2: alpha = phi - w' tan(sweep) - w_dot/V - (b/V)(1/2 + a) phi_dot,
  // q = c phi_dot / V; r = [w, w', phi].
  // clang-format off
  k.K0 << 0.0, -std::tan(geometry.sweep), 1.0,
          0.0, 0.0,                       0.0;
  k.K1 << -1.0 / V, 0.0, -(b / V) * (0.5 + a),
          0.0,      0.0, c / V;
  // clang-format on
  return k;
}

template <class S>
StripAeroT<S> strip(AeroModel model, const SectionAirfoilT<S>& airfoil, const SectionFlowT<S>& flow,
                    const StripGeometry& geometry, const IndicialCoefficients& coefficients) {
  const StripKinematicsT<S> kin = kinematics(flow, geometry);
  const SectionStateSpaceT<S> ss = section_state_space(model, airfoil, flow, coefficients);
  const Eigen::Matrix<S, 2, 3> P = load_map(airfoil, flow, geometry);

  // Eqs. 13-15: x' = A x + B (K0 r + K1 r'), loads = P (C x + D (K0 r + K1 r')).
  StripAeroT<S> s;
  s.A = ss.A;
  s.Br = ss.B * kin.K0;
  s.Bv = ss.B * kin.K1;
  s.C = P * ss.C;
  s.Dr = P * ss.D * kin.K0;
  s.Dv = P * ss.D * kin.K1;
  s.Da.setZero();
  // Leishman's impulsive terms replace the apparent mass; the incompressible models add it.
  if (model != AeroModel::Leishman) add_apparent_mass(flow, geometry, s);
  return s;
}

}  // namespace

StripKinematics strip_kinematics(const SectionFlow& flow, const StripGeometry& geometry) {
  return kinematics(flow, geometry);
}

StripAero strip_aero(AeroModel model, const SectionAirfoil& airfoil, const SectionFlow& flow,
                     const StripGeometry& geometry, const IndicialCoefficients& coefficients) {
  return strip(model, airfoil, flow, geometry, coefficients);
}

StripAeroT<Dual> strip_aero(AeroModel model, const SectionAirfoilT<Dual>& airfoil,
                            const SectionFlowT<Dual>& flow, const StripGeometry& geometry,
                            const IndicialCoefficients& coefficients) {
  return strip(model, airfoil, flow, geometry, coefficients);
}

}  // namespace ccflutter::aero
