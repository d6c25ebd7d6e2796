// Section aerodynamics: MODEL.md §3 reference values of the compressible (Leishman) model,
// its exact limits, the Mach range, and the incompressible models against Theodorsen.

#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <vector>

#include "ccflutter/aero/section_model.hpp"
#include "ccflutter/aero/section_response.hpp"
#include "ccflutter/aero/theodorsen.hpp"
#include "ccflutter/core/error.hpp"
#include "ccflutter/core/units.hpp"

using namespace ccflutter;
using namespace ccflutter::aero;
using Complex = std::complex<double>;

namespace {

using ccflutter::units::kPi;

/// MODEL §3 reference section: M = 0.3, lift_slope = 2 pi / beta, x_ac = 1/4, b5 = 5, kappa = 1.
SectionAirfoil reference_airfoil(double mach) {
  const double slope = 2.0 * kPi / std::sqrt(1.0 - mach * mach);
  SectionAirfoil a;
  a.lift_slope = slope;
  a.moment_slope = 0.0;
  a.pitch_rate_lift_slope = slope;
  return a;
}

double relative_error(Complex value, Complex reference) {
  return std::abs(value - reference) / std::abs(reference);
}

/// Classical Theodorsen loads (Hodges & Pierce 5.3; h down, theta nose up, L up, moment about
/// the EA), here with the EA at the quarter chord (a = -1/2), written independently of the
/// coefficient form in section_response.cpp. Units V = b = 1 so omega = k, c = 2.
/// Inputs: quarter-chord alpha = theta + h_dot/V and q = theta_dot c/V; returns
/// {C_L/alpha, C_L/q, C_M/alpha, C_M/q} with C_L = L/(rho V^2 b), C_M = M/(2 rho V^2 b^2).
std::vector<Complex> theodorsen_quarter_chord(double k, Complex C) {
  const double a = -0.5, b = 1.0, V = 1.0, c = 2.0;
  const Complex iw(0.0, k);
  auto loads = [&](Complex h, Complex theta) {
    const Complex h_dot = iw * h, h_ddot = iw * iw * h;
    const Complex th_dot = iw * theta, th_ddot = iw * iw * theta;
    const Complex Q = h_dot + V * theta + b * (0.5 - a) * th_dot;  // 3/4-chord normalwash * V
    const Complex L =
        kPi * b * b * (h_ddot + V * th_dot - b * a * th_ddot) + 2.0 * kPi * V * b * C * Q;
    const Complex M =
        kPi * b * b *
            (b * a * h_ddot - V * b * (0.5 - a) * th_dot - b * b * (0.125 + a * a) * th_ddot) +
        2.0 * kPi * V * b * b * (a + 0.5) * C * Q;
    return std::pair<Complex, Complex>{L / (V * V * b), M / (2.0 * V * V * b * b)};
  };
  // Unit alpha, q = 0: theta = 0, plunge with h_dot = V alpha.
  const auto [L_a, M_a] = loads(V / iw, 0.0);
  // Unit q, alpha = 0: theta_dot = q V / c and h_dot = -V theta.
  const Complex theta = V / (c * iw);
  const auto [L_q, M_q] = loads(-V * theta / iw, theta);
  return {L_a, L_q, M_a, M_q};
}

std::vector<Complex> entries(const SectionResponse& r) {
  return {r.CL_alpha, r.CL_q, r.CM_alpha, r.CM_q};
}

}  // namespace

TEST_CASE("Leishman s-unit eigenvalues match the MODEL reference at M = 0.3", "[aero]") {
  const double M = 0.3, V = 100.0, c = 2.5;
  const SectionStateSpace ss =
      section_state_space(AeroModel::Leishman, reference_airfoil(M), {V, M, c, 1.0});
  REQUIRE(ss.A.rows() == 8);
  REQUIRE(ss.B.cols() == 2);
  REQUIRE(ss.C.rows() == 3);
  const double omega_V = 2.0 * V / c;
  const std::vector<double> reference{-0.12740, -0.48230,  -1.35232, -1.53798,
                                      -4.66667, -11.66667, -4.55000, -3.46329};
  for (int j = 0; j < 8; ++j) {
    INFO("state " << j + 1);
    CHECK(ss.A(j, j) / omega_V == Approx(reference[j]).epsilon(0).margin(1e-5));
    for (int i = 0; i < 8; ++i) {
      if (i != j) CHECK(ss.A(i, j) == 0.0);
    }
  }
}

TEST_CASE("Leishman frequency response matches the MODEL table within 1e-4", "[aero]") {
  const double M = 0.3;
  struct Row {
    double k;
    Complex CL_a, CL_q, CM_a, CM_q;
  };
  const std::vector<Row> table{
      {0.05, {6.29201, -0.65258}, {3.14042, -0.46419}, {-0.00054, -0.04642}, {-0.41202, -0.02354}},
      {0.1, {5.71574, -0.89567}, {2.83565, -0.72231}, {-0.00217, -0.09281}, {-0.41308, -0.04705}},
      {0.5, {3.94622, 1.56033}, {1.48998, -0.40821}, {-0.05369, -0.45834}, {-0.44645, -0.23029}},
      {1.0, {5.61511, 4.32236}, {1.44130, 0.49745}, {-0.20736, -0.88258}, {-0.54233, -0.43193}}};
  std::vector<double> ks;
  for (const auto& row : table) ks.push_back(row.k);
  const auto H = section_frequency_response(AeroModel::Leishman, reference_airfoil(M), M, ks);
  REQUIRE(H.size() == table.size());
  for (std::size_t n = 0; n < table.size(); ++n) {
    INFO("k = " << table[n].k);
    CHECK(H[n].k == table[n].k);
    CHECK(relative_error(H[n].CL_alpha, table[n].CL_a) < 1e-4);
    CHECK(relative_error(H[n].CL_q, table[n].CL_q) < 1e-4);
    CHECK(relative_error(H[n].CM_alpha, table[n].CM_a) < 1e-4);
    CHECK(relative_error(H[n].CM_q, table[n].CM_q) < 1e-4);
  }
}

TEST_CASE("Leishman indicial responses match the MODEL reference at M = 0.3", "[aero]") {
  const double M = 0.3;
  const double inf = std::numeric_limits<double>::infinity();
  const auto steps = section_step_response(AeroModel::Leishman, reference_airfoil(M), M,
                                           {0.0, 0.5, 2.0, 10.0, inf});
  REQUIRE(steps.size() == 5);
  const std::vector<double> CL_alpha{13.33333, 7.89075, 4.18971, 5.99680, 6.58657};
  for (std::size_t n = 0; n < steps.size(); ++n) {
    INFO("s = " << steps[n].s);
    CHECK(steps[n].CL_alpha == Approx(CL_alpha[n]).epsilon(0).margin(1e-5));
  }
  const std::vector<double> CM_q{-1.94444, -0.71350, -0.41352};
  for (std::size_t n = 0; n < CM_q.size(); ++n) {
    INFO("s = " << steps[n].s);
    CHECK(steps[n].CM_q == Approx(CM_q[n]).epsilon(0).margin(1e-5));
  }
  CHECK(steps[4].CM_q == Approx(-0.41166).epsilon(0).margin(1e-5));
}

TEST_CASE("Leishman initial values are piston theory and steady limits are exact", "[aero]") {
  // A general point, so that each slope is seen in its own place: pitch_rate_lift_slope
  // (unblown) differs from the (blown) lift_slope, and x_ac is not at the quarter chord.
  for (const double M : {0.05, 0.3, 0.7}) {
    SectionAirfoil airfoil;
    airfoil.lift_slope = -3.1;
    airfoil.moment_slope = 0.7;  // (1/4 - x_ac) lift_slope
    airfoil.pitch_rate_lift_slope = 5.9;
    const double x_ac = 0.25 - airfoil.moment_slope / airfoil.lift_slope;
    const double inf = std::numeric_limits<double>::infinity();
    const auto steps = section_step_response(AeroModel::Leishman, airfoil, M, {0.0, inf});
    INFO("M = " << M);
    const auto& s0 = steps[0];
    CHECK(s0.CL_alpha == Approx(4.0 / M).epsilon(1e-12));
    CHECK(s0.CL_q == Approx(1.0 / M).epsilon(1e-12));
    CHECK(s0.CM_alpha == Approx(-1.0 / M).epsilon(1e-12));
    CHECK(s0.CM_q == Approx(-7.0 / (12.0 * M)).epsilon(1e-12));
    const auto& ss = steps[1];
    CHECK(ss.CL_alpha == Approx(airfoil.lift_slope).epsilon(1e-12));
    CHECK(ss.CL_q == Approx(airfoil.lift_slope / 2.0).epsilon(1e-12));
    CHECK(ss.CM_alpha == Approx((0.25 - x_ac) * airfoil.lift_slope).epsilon(1e-12));
    CHECK(ss.CM_q ==
          Approx((0.25 - x_ac) * airfoil.lift_slope / 2.0 - airfoil.pitch_rate_lift_slope / 16.0)
              .epsilon(1e-12));
    // The frequency response at k = 0 is the same steady state.
    const auto H0 = section_frequency_response(AeroModel::Leishman, airfoil, M, {0.0});
    CHECK(H0[0].CL_alpha.real() == Approx(airfoil.lift_slope).epsilon(1e-12));
    CHECK(H0[0].CM_q.real() == Approx(ss.CM_q).epsilon(1e-12));
  }
}

TEST_CASE("Leishman rejects Mach numbers outside 0.05 to 0.95 with a clear message", "[aero]") {
  const SectionAirfoil airfoil;
  try {
    section_state_space(AeroModel::Leishman, airfoil, {13.6, 0.04, 3.0, 0.0023769});
    FAIL("no exception below M = 0.05");
  } catch (const Error& e) {
    const std::string what = e.what();
    CHECK_THAT(what, Catch::Contains("normal Mach 0.04 is below 0.05, the lower limit of the "
                                     "compressible (Leishman) model"));
  }
  CHECK_THROWS_WITH(section_state_space(AeroModel::Leishman, airfoil, {1060.0, 0.95, 3.0, 0.002}),
                    Catch::Contains("0.95"));
  CHECK_NOTHROW(section_state_space(AeroModel::Leishman, airfoil, {17.0, 0.05, 3.0, 0.002}));
  // The incompressible models do not use the Mach number.
  CHECK_NOTHROW(section_state_space(AeroModel::Wagner, airfoil, {10.0, 0.01, 3.0, 0.002}));
  CHECK_THROWS_AS(section_state_space(AeroModel::Wagner, airfoil, {0.0, 0.1, 3.0, 0.002}), Error);
}

TEST_CASE("Wagner model matches the Jones approximation of the Wagner function", "[aero]") {
  // Indicial lift per unit lift slope: phi(s) = 1 - 0.165 e^{-0.0455 s} - 0.335 e^{-0.3 s}.
  SectionAirfoil airfoil;
  airfoil.lift_slope = 5.5;
  const std::vector<double> s{0.0, 1.0, 5.0, 20.0, 100.0};
  const auto steps = section_step_response(AeroModel::Wagner, airfoil, 0.2, s);
  for (std::size_t n = 0; n < s.size(); ++n) {
    const double phi = 1.0 - 0.165 * std::exp(-0.0455 * s[n]) - 0.335 * std::exp(-0.3 * s[n]);
    INFO("s = " << s[n]);
    CHECK(steps[n].CL_alpha == Approx(5.5 * phi).epsilon(1e-12));
    CHECK(steps[n].CL_q == Approx(5.5 * phi / 2.0).epsilon(1e-12));
    CHECK(steps[n].CM_alpha == Approx(0.0).margin(1e-14));
    // The only non-impulsive apparent-mass term: the pitch-rate couple -(pi/8) q.
    CHECK(steps[n].CM_q == Approx(-kPi / 8.0).epsilon(1e-12));
  }
}

TEST_CASE("Wagner transfer functions are within 2.5 % of Theodorsen for 0 < k <= 1", "[aero]") {
  const SectionAirfoil flat_plate;  // 2 pi, x_ac = 1/4
  std::vector<double> ks{0.001, 0.005, 0.01, 0.02, 0.05};
  for (int n = 1; n <= 20; ++n) ks.push_back(0.05 * n);
  const auto H = section_frequency_response(AeroModel::Wagner, flat_plate, 0.0, ks);
  double worst = 0.0;
  for (std::size_t n = 0; n < ks.size(); ++n) {
    const auto reference = theodorsen_quarter_chord(ks[n], theodorsen(ks[n]));
    const auto model = entries(H[n]);
    for (int e = 0; e < 4; ++e) {
      INFO("k = " << ks[n] << ", entry " << e);
      const double err = relative_error(model[e], reference[e]);
      CHECK(err < 0.025);
      worst = std::max(worst, err);
    }
  }
  CHECK(worst > 1e-3);  // Jones' fit is an approximation: the check is not vacuous
}

TEST_CASE("Quasi-steady transfer functions equal Theodorsen with C(k) = 1", "[aero]") {
  const SectionAirfoil flat_plate;
  const std::vector<double> ks{0.01, 0.1, 0.5, 1.0, 3.0};
  const auto H = section_frequency_response(AeroModel::QuasiSteady, flat_plate, 0.0, ks);
  for (std::size_t n = 0; n < ks.size(); ++n) {
    const auto reference = theodorsen_quarter_chord(ks[n], 1.0);
    const auto model = entries(H[n]);
    for (int e = 0; e < 4; ++e) {
      INFO("k = " << ks[n] << ", entry " << e);
      CHECK(std::abs(model[e] - reference[e]) < 1e-12 * std::abs(reference[e]) + 1e-14);
    }
  }
}

TEST_CASE("Compressible model at M = 0.05 is near Theodorsen for C_L/alpha at k = 0.05", "[aero]") {
  // Loose trend check only: Leishman's constants were fitted for M = 0.3-0.8 (MODEL §3).
  const double M = 0.05, k = 0.05;
  const SectionAirfoil airfoil = reference_airfoil(M);
  const auto H = section_frequency_response(AeroModel::Leishman, airfoil, M, {k});
  const Complex reference =
      airfoil.lift_slope * theodorsen(k) + Complex(0.0, kPi * k);  // circulatory + apparent mass
  const double err = relative_error(H[0].CL_alpha, reference);
  INFO("relative difference " << err);
  CHECK(err < 0.08);
}

TEST_CASE("quasi-steady step responses (a model without states) equal its steady values",
          "[aero]") {
  using namespace ccflutter::aero;
  SectionAirfoil airfoil;
  airfoil.lift_slope = 6.0;
  airfoil.moment_slope = 0.3;
  const auto steps = section_step_response(AeroModel::QuasiSteady, airfoil, 0.3, {0.0, 1.0, 50.0});
  const auto h0 = section_frequency_response(AeroModel::QuasiSteady, airfoil, 0.3, {0.0}).front();
  REQUIRE(steps.size() == 3);
  for (const auto& s : steps) {
    CHECK(s.CL_alpha == Approx(h0.CL_alpha.real()));
    CHECK(s.CL_q == Approx(h0.CL_q.real()));
    CHECK(s.CM_q == Approx(h0.CM_q.real()));
  }
  CHECK(steps[1].CL_alpha == Approx(6.0));
}
