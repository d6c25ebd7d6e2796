#include "ccflutter/aero/section_response.hpp"

#include <cmath>

#include <fmt/format.h>

#include "ccflutter/core/error.hpp"
#include "ccflutter/core/units.hpp"

namespace ccflutter::aero {

namespace {

using Complex = std::complex<double>;

// Reference flow of the module check. Only k (or s) and M matter: the chord and speed are
// arbitrary, with the speed of sound a_inf = V/M implied by T_I = c M / V.
constexpr double kReferenceChord = 1.0;
constexpr double kReferenceVelocity = 100.0;

SectionFlow reference_flow(double mach) {
  return SectionFlow{kReferenceVelocity, mach, kReferenceChord, 1.0};
}

/// [C_L, C_M,1/4] from y = [c_hat, C_L^I, C_M^nc]: C_L = lift_slope c_hat + C_L^I,
/// C_M,1/4 = moment_slope c_hat + C_M^nc (moment_slope = lift_slope (1/4 - x_ac)).
Eigen::Matrix<double, 2, 3> coefficient_map(const SectionAirfoil& airfoil) {
  Eigen::Matrix<double, 2, 3> P;
  // clang-format off
  P << airfoil.lift_slope,   1.0, 0.0,
       airfoil.moment_slope, 0.0, 1.0;
  // clang-format on
  return P;
}

bool has_apparent_mass(AeroModel model) { return model != AeroModel::Leishman; }

// Apparent mass of Wagner / quasi-steady in coefficient form (MODEL §3, Theodorsen).
// Take the reference point at the quarter chord (a = -1/2, b = c/2); the inputs then fix the
// accelerations of the plate: alpha = phi - w_dot/V (the phi_dot term of alpha vanishes) and
// q = c phi_dot / V give phi_dot = q V/c, w_dot = V (phi - alpha), w_ddot = V (q V/c - alpha_dot),
// phi_ddot = q_dot V/c. Into L_nc = pi rho b^2 (-w_ddot + V phi_dot - b a phi_ddot) and
// M_nc = pi rho b^2 [-b a w_ddot - V b (1/2 - a) phi_dot - b^2 (1/8 + a^2) phi_ddot]:
//   L_nc     =  pi rho b^2 V (alpha_dot + q_dot/4),
//   M_1/4,nc = -pi rho b^3 V (alpha_dot/2 + q V/(2c) + 3 q_dot/16).
// With C_L = L/(rho V^2 b), C_M = M/(2 rho V^2 b^2) and d/dt = i k V/b:
//   C_L,nc = i pi k (alpha + q/4),   C_M,nc = -i pi k alpha/4 - (pi/8 + 3 i pi k/32) q.
// The result does not depend on the reference point: the forces are those of the motion.
Eigen::Matrix2cd apparent_mass(double k) {
  const double pi = units::kPi;
  const Complex ik(0.0, k);
  Eigen::Matrix2cd H;
  // clang-format off
  H << ik * pi,        ik * pi / 4.0,
       -ik * pi / 4.0, -pi / 8.0 - 3.0 * pi / 32.0 * ik;
  // clang-format on
  return H;
}

/// H(ik) = P [C (i k omega_V I - A)^-1 B + D], a 2 x 2 matrix (rows C_L, C_M; columns alpha, q).
Eigen::Matrix2cd transfer(const SectionStateSpace& ss, const Eigen::Matrix<double, 2, 3>& P,
                          double omega) {
  const Eigen::Index n = ss.A.rows();
  Eigen::MatrixXcd Y = ss.D.cast<Complex>();
  if (n > 0) {
    const Eigen::MatrixXcd lhs =
        Complex(0.0, omega) * Eigen::MatrixXcd::Identity(n, n) - ss.A.cast<Complex>();
    Y += ss.C.cast<Complex>() * lhs.partialPivLu().solve(ss.B.cast<Complex>());
  }
  return P.cast<Complex>() * Y;
}

void check_diagonal(const Eigen::MatrixXd& A) {
  if (!A.isDiagonal(0.0)) {  // (a model without states, 0 x 0, is diagonal)
    throw Error("section step response: the state matrix is not diagonal");
  }
}

}  // namespace

std::vector<SectionResponse> section_frequency_response(AeroModel model,
                                                        const SectionAirfoil& airfoil, double mach,
                                                        const std::vector<double>& k,
                                                        const IndicialCoefficients& c) {
  const SectionFlow flow = reference_flow(mach);
  const SectionStateSpace ss = section_state_space(model, airfoil, flow, c);
  const Eigen::Matrix<double, 2, 3> P = coefficient_map(airfoil);
  const double omega_V = 2.0 * flow.velocity / flow.chord;  // omega = k omega_V [1/s]
  std::vector<SectionResponse> out;
  out.reserve(k.size());
  for (const double kk : k) {
    if (!(kk >= 0.0) || !std::isfinite(kk)) {
      throw Error(fmt::format("section frequency response: k must be >= 0, got {}", kk));
    }
    Eigen::Matrix2cd H = transfer(ss, P, kk * omega_V);
    if (has_apparent_mass(model)) H += apparent_mass(kk);
    out.push_back({kk, H(0, 0), H(0, 1), H(1, 0), H(1, 1)});
  }
  return out;
}

std::vector<SectionStep> section_step_response(AeroModel model, const SectionAirfoil& airfoil,
                                               double mach, const std::vector<double>& s,
                                               const IndicialCoefficients& c) {
  const SectionFlow flow = reference_flow(mach);
  const SectionStateSpace ss = section_state_space(model, airfoil, flow, c);
  check_diagonal(ss.A);
  const Eigen::Matrix<double, 2, 3> P = coefficient_map(airfoil);
  const double omega_V = 2.0 * flow.velocity / flow.chord;
  const Eigen::Index n = ss.A.rows();
  std::vector<SectionStep> out;
  out.reserve(s.size());
  for (const double ss_value : s) {
    if (!(ss_value >= 0.0) || std::isnan(ss_value)) {
      throw Error(fmt::format("section step response: s must be >= 0, got {}", ss_value));
    }
    const double t = ss_value / omega_V;  // s = 2 V t / c
    // Unit steps of alpha and q from rest: x_j(t) = B_j u (e^{lambda_j t} - 1) / lambda_j.
    Eigen::MatrixXd X(n, 2);
    for (Eigen::Index j = 0; j < n; ++j) {
      const double lambda = ss.A(j, j);
      const double growth = std::isinf(t) ? -1.0 / lambda : std::expm1(lambda * t) / lambda;
      X.row(j) = ss.B.row(j) * growth;
    }
    Eigen::Matrix2d Y = P * (ss.C * X + ss.D);
    // Apparent mass (see apparent_mass above): only -(pi/8) q is not a derivative of the input;
    // the alpha_dot and q_dot terms are Dirac impulses at s = 0 and are omitted.
    if (has_apparent_mass(model)) Y(1, 1) += -units::kPi / 8.0;
    out.push_back({ss_value, Y(0, 0), Y(0, 1), Y(1, 0), Y(1, 1)});
  }
  return out;
}

}  // namespace ccflutter::aero
