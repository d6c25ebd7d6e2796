#include "ccflutter/aero/section_model.hpp"

#include <cmath>

#include <fmt/format.h>

#include "ccflutter/core/error.hpp"
#include "ccflutter/core/units.hpp"

namespace ccflutter::aero {

const char* to_string(AeroModel m) {
  switch (m) {
    case AeroModel::Leishman:
      return "leishman";
    case AeroModel::Wagner:
      return "wagner";
    case AeroModel::QuasiSteady:
      return "quasi_steady";
  }
  return "unknown";
}

namespace {

// R.T. Jones' approximation of Wagner's function, phi(s) = 1 - 0.165 e^{-0.0455 s} - 0.335 e^{-0.3
// s}.
constexpr double kJonesA1 = 0.165, kJonesB1 = 0.0455;
constexpr double kJonesA2 = 0.335, kJonesB2 = 0.3;

template <class S>
void check_flow(const SectionFlowT<S>& flow) {
  const double v = value(flow.velocity);
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw Error(fmt::format("section aerodynamics: normal velocity must be > 0, got {}", v));
  }
  if (!(flow.chord > 0.0) || !std::isfinite(flow.chord)) {
    throw Error(fmt::format("section aerodynamics: chord must be > 0, got {}", flow.chord));
  }
}

void check_leishman_mach(double mach) {
  if (!(mach >= kLeishmanMinMach)) {
    throw Error(fmt::format(
        "normal Mach {:.4g} is below {}, the lower limit of the compressible (Leishman) model; "
        "start the airspeed sweep at M_n >= {} or use aero.low_mach: incompressible",
        mach, kLeishmanMinMach, kLeishmanMinMach));
  }
  if (mach >= kMaxMach) {
    throw Error(fmt::format(
        "normal Mach {:.4g} is at or above {}, the upper limit of the subsonic strip model", mach,
        kMaxMach));
  }
}

/// Leishman 8-state model, MODEL §3 (paper Eqs. 3-5).
template <class S>
SectionStateSpaceT<S> leishman(const SectionAirfoilT<S>& airfoil, const SectionFlowT<S>& flow,
                               const IndicialCoefficients& k) {
  using std::sqrt;
  using Matrix = typename SectionStateSpaceT<S>::Matrix;
  check_leishman_mach(value(flow.mach));
  const S M = flow.mach;
  const S beta2 = 1.0 - M * M;
  const S beta = sqrt(beta2);
  const S omega_V = 2.0 * flow.velocity / flow.chord;  // [1/s]
  const S T_I = flow.chord * M / flow.velocity;        // c / a_inf, a_inf = V/M [s]
  const double pi = units::kPi;

  // Non-circulatory time constants, flat-plate form (independent of the CC slope), MODEL §3.
  const double sum_Ab = k.A1 * k.b1 + k.A2 * k.b2;
  const S K_alpha = k.kappa / ((1.0 - M) + pi * beta * M * M * sum_Ab);
  const S K_q = k.kappa / ((1.0 - M) + 2.0 * pi * beta * M * M * sum_Ab);
  const S K_alphaM = k.kappa * (k.A3 * k.b4 + k.A4 * k.b3) / (k.b3 * k.b4 * (1.0 - M));
  const S K_qM = k.kappa * 7.0 / (15.0 * (1.0 - M) + 3.0 * pi * beta * M * M * k.A5 * k.b5);

  SectionStateSpaceT<S> ss;
  Eigen::Matrix<S, Eigen::Dynamic, 1> a(8);
  // clang-format off
  a << -omega_V * k.b1 * beta2,            -omega_V * k.b2 * beta2,
       -1.0 / (K_alpha * T_I),             -1.0 / (K_q * T_I),
       -1.0 / (k.b3 * K_alphaM * T_I),     -1.0 / (k.b4 * K_alphaM * T_I),
       -omega_V * k.b5 * beta2,            -1.0 / (K_qM * T_I);
  // clang-format on
  ss.A = a.asDiagonal();

  ss.B = Matrix::Zero(8, 2);  // columns (alpha, q)
  ss.B.row(0) << 1.0, 0.5;
  ss.B.row(1) << 1.0, 0.5;
  ss.B(2, 0) = 1.0;
  ss.B(3, 1) = 1.0;
  ss.B(4, 0) = 1.0;
  ss.B(5, 0) = 1.0;
  ss.B(6, 1) = 1.0;
  ss.B(7, 1) = 1.0;

  ss.C = Matrix::Zero(3, 8);
  ss.D = Matrix::Zero(3, 2);
  // c_hat = C_L^C / lift_slope = omega_V beta^2 (A1 b1 x1 + A2 b2 x2).
  ss.C(0, 0) = omega_V * beta2 * k.A1 * k.b1;
  ss.C(0, 1) = omega_V * beta2 * k.A2 * k.b2;
  // C_L^I = (4/M)(alpha + a33 x3) + (1/M)(q + a44 x4).
  ss.C(1, 2) = 4.0 / M * a(2);
  ss.C(1, 3) = 1.0 / M * a(3);
  ss.D.row(1) << 4.0 / M, 1.0 / M;
  // C_M^nc = C_M^C + C_M^I about the quarter chord:
  // C_M^C = -(pitch_rate_lift_slope/16) A5 b5 beta^2 omega_V x7 (Eq. 3b, pure couple),
  // C_M^I = -(1/M)[A3(alpha + a55 x5) + A4(alpha + a66 x6)] - (7/(12M))(q + a88 x8).
  ss.C(2, 6) = -(airfoil.pitch_rate_lift_slope / 16.0) * k.A5 * k.b5 * beta2 * omega_V;
  ss.C(2, 4) = -k.A3 / M * a(4);
  ss.C(2, 5) = -k.A4 / M * a(5);
  ss.C(2, 7) = -7.0 / (12.0 * M) * a(7);
  ss.D.row(2) << -(k.A3 + k.A4) / M, -7.0 / (12.0 * M);
  return ss;
}

/// Jones' two-lag Wagner model on the three-quarter-chord normalwash alpha + q/2 (MODEL §3).
template <class S>
SectionStateSpaceT<S> wagner(const SectionFlowT<S>& flow) {
  using Matrix = typename SectionStateSpaceT<S>::Matrix;
  const S omega_V = 2.0 * flow.velocity / flow.chord;
  SectionStateSpaceT<S> ss;
  ss.A = Matrix::Zero(2, 2);
  ss.A(0, 0) = -kJonesB1 * omega_V;
  ss.A(1, 1) = -kJonesB2 * omega_V;
  ss.B = Matrix(2, 2);
  ss.B << 1.0, 0.5, 1.0, 0.5;
  ss.C = Matrix::Zero(3, 2);
  ss.C(0, 0) = omega_V * kJonesA1 * kJonesB1;
  ss.C(0, 1) = omega_V * kJonesA2 * kJonesB2;
  ss.D = Matrix::Zero(3, 2);
  ss.D.row(0) << 0.5, 0.25;  // direct 1/2 (alpha + q/2): A1 + A2 = 0.5
  return ss;
}

/// Quasi-steady: c_hat = alpha + q/2, no states (Theodorsen with C(k) = 1).
template <class S>
SectionStateSpaceT<S> quasi_steady() {
  using Matrix = typename SectionStateSpaceT<S>::Matrix;
  SectionStateSpaceT<S> ss;
  ss.A = Matrix::Zero(0, 0);
  ss.B = Matrix::Zero(0, 2);
  ss.C = Matrix::Zero(3, 0);
  ss.D = Matrix::Zero(3, 2);
  ss.D.row(0) << 1.0, 0.5;
  return ss;
}

template <class S>
SectionStateSpaceT<S> state_space(AeroModel model, const SectionAirfoilT<S>& airfoil,
                                  const SectionFlowT<S>& flow, const IndicialCoefficients& coefficients) {
  check_flow(flow);
  switch (model) {
    case AeroModel::Leishman:
      return leishman(airfoil, flow, coefficients);
    case AeroModel::Wagner:
      return wagner(flow);
    case AeroModel::QuasiSteady:
      return quasi_steady<S>();
  }
  throw Error("section aerodynamics: unknown model");
}

}  // namespace

SectionStateSpace section_state_space(AeroModel model, const SectionAirfoil& airfoil,
                                      const SectionFlow& flow,
                                      const IndicialCoefficients& coefficients) {
  return state_space(model, airfoil, flow, coefficients);
}

SectionStateSpaceT<Dual> section_state_space(AeroModel model, const SectionAirfoilT<Dual>& airfoil,
                                             const SectionFlowT<Dual>& flow,
                                             const IndicialCoefficients& coefficients) {
  return state_space(model, airfoil, flow, coefficients);
}

}  // namespace ccflutter::aero
