// Strip loads (MODEL.md §2): kinematics at the elastic axis, transfer of the loads to the EA,
// apparent mass, and the quasi-steady horizontal tail.

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "ccflutter/aero/strip.hpp"
#include "ccflutter/aero/tail.hpp"
#include "ccflutter/core/error.hpp"
#include "ccflutter/core/units.hpp"

using namespace ccflutter;
using namespace ccflutter::aero;

namespace {

using ccflutter::units::kPi;

SectionFlow flow_at(double V, double c) { return SectionFlow{V, V / 1116.45, c, 0.0023769}; }

double q_n(const SectionFlow& f) { return 0.5 * f.density * f.velocity * f.velocity; }

}  // namespace

TEST_CASE("With the EA at the quarter chord the phi_dot term of alpha vanishes", "[aero]") {
  const SectionFlow flow = flow_at(300.0, 3.0);
  const auto k = strip_kinematics(flow, {3.0, -0.5, 0.0});
  CHECK(k.K1(0, 2) == 0.0);
  CHECK(k.K1(0, 0) == Approx(-1.0 / 300.0).epsilon(1e-15));
  CHECK(k.K1(1, 2) == Approx(3.0 / 300.0).epsilon(1e-15));
  // Elsewhere it is -(b/V)(1/2 + a) (MODEL §2; the paper's Eq. 7 prints 1/2 - a).
  const auto k_mid = strip_kinematics(flow, {3.0, 0.0, 0.0});
  CHECK(k_mid.K1(0, 2) == Approx(-(1.5 / 300.0) * 0.5).epsilon(1e-15));
  const auto k_aft = strip_kinematics(flow, {3.0, 0.4, 0.0});
  CHECK(k_aft.K1(0, 2) == Approx(-(1.5 / 300.0) * 0.9).epsilon(1e-15));
}

TEST_CASE("Sweep enters alpha as -w' tan(sweep), rigid pitch gives theta0 / cos(sweep)", "[aero]") {
  const SectionFlow flow = flow_at(250.0, 3.0);
  const double sweep = 30.0 * kPi / 180.0;
  const auto k = strip_kinematics(flow, {3.0, 0.0, sweep});
  const Eigen::Vector3d unit_phi(0.0, 0.0, 1.0);
  CHECK((k.K0 * unit_phi)(0) == 1.0);
  CHECK((k.K0 * unit_phi)(1) == 0.0);
  CHECK((k.K0 * Eigen::Vector3d(0.0, 1.0, 0.0))(0) == Approx(-std::tan(sweep)).epsilon(1e-15));
  // Root section of a rigid pitch theta0 (MODEL §1): w' = -theta0 sin, phi = theta0 cos.
  const Eigen::Vector3d rigid_pitch(0.0, -std::sin(sweep), std::cos(sweep));
  CHECK((k.K0 * rigid_pitch)(0) == Approx(1.0 / std::cos(sweep)).epsilon(1e-14));
}

TEST_CASE(
    "Quasi-steady circulatory strip lift equals q c lift_slope times the 3/4-chord "
    "normalwash for a random EA",
    "[aero]") {
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> uniform(-0.8, 0.8);
  for (int trial = 0; trial < 5; ++trial) {
    const double a = uniform(rng), c = 2.0 + trial, V = 150.0 + 40.0 * trial;
    const double b = c / 2.0;
    const SectionFlow flow = flow_at(V, c);
    SectionAirfoil airfoil;
    airfoil.lift_slope = 4.0 + trial;
    airfoil.moment_slope = 0.3;
    const StripAero s = strip_aero(AeroModel::QuasiSteady, airfoil, flow, {c, a, 0.0});
    REQUIRE(s.A.rows() == 0);
    REQUIRE(s.C.cols() == 0);
    const double scale = q_n(flow) * c * airfoil.lift_slope;
    const double apparent = kPi * flow.density * b * b * V;  // Theodorsen's V phi_dot lift term
    INFO("a = " << a);
    // L^C = q_n c lift_slope (phi - w_dot/V + (b/V)(1/2 - a) phi_dot).
    CHECK(s.Dr(0, 0) == 0.0);
    CHECK(s.Dr(0, 1) == 0.0);
    CHECK(s.Dr(0, 2) == Approx(scale).epsilon(1e-12));
    CHECK(s.Dv(0, 0) == Approx(-scale / V).epsilon(1e-12));
    CHECK(s.Dv(0, 1) == 0.0);
    CHECK(s.Dv(0, 2) - apparent == Approx(scale * (b / V) * (0.5 - a)).epsilon(1e-12));
  }
}

TEST_CASE("Circulatory EA moment per unit c_hat is lift_slope (x_ea - x_ac)", "[aero]") {
  const double c = 3.0, a = 0.3;
  const double x_ea = 0.5 + a / 2.0;
  const SectionFlow flow = flow_at(400.0, c);
  SectionAirfoil airfoil;
  airfoil.lift_slope = -2.4;   // blown: negative slope
  airfoil.moment_slope = 1.1;  // so x_ac = 1/4 - moment_slope / lift_slope = 0.708
  const double x_ac = 0.25 - airfoil.moment_slope / airfoil.lift_slope;
  const double per_c_hat = airfoil.lift_slope * (x_ea - x_ac);
  const double qc2 = q_n(flow) * c * c;
  // Quasi-steady: c_hat = phi for a unit phi, no impulsive lift.
  const StripAero qs = strip_aero(AeroModel::QuasiSteady, airfoil, flow, {c, a, 0.0});
  CHECK(qs.Dr(1, 2) / qc2 == Approx(per_c_hat).epsilon(1e-12));
  // Leishman: the circulatory states x1, x2 feed only c_hat.
  const StripAero lm = strip_aero(AeroModel::Leishman, airfoil, flow, {c, a, 0.0});
  const SectionStateSpace ss = section_state_space(AeroModel::Leishman, airfoil, flow);
  for (int j = 0; j < 2; ++j) {
    CHECK(lm.C(1, j) / (qc2 * ss.C(0, j)) == Approx(per_c_hat).epsilon(1e-12));
    CHECK(lm.C(0, j) / (q_n(flow) * c * ss.C(0, j)) == Approx(airfoil.lift_slope).epsilon(1e-12));
  }
  // The impulsive lift acts at the quarter chord: arm x_ea - 1/4 (corrected Eq. 6).
  CHECK(lm.C(1, 2) / (c * lm.C(0, 2)) == Approx(x_ea - 0.25).epsilon(1e-12));
}

TEST_CASE("Leishman strip reaches the steady lift and EA moment of a unit twist", "[aero]") {
  const double c = 3.0, a = -0.2, x_ea = 0.5 + a / 2.0;
  const SectionFlow flow = flow_at(500.0, c);
  SectionAirfoil airfoil;
  airfoil.lift_slope = 5.7;
  airfoil.moment_slope = 0.4;
  const StripAero s = strip_aero(AeroModel::Leishman, airfoil, flow, {c, a, 0.1});
  CHECK(s.Da.isZero(0.0));  // impulsive terms replace the apparent mass
  const Eigen::Vector3d r(0.0, 0.0, 1.0);
  const Eigen::VectorXd x = -s.A.partialPivLu().solve(s.Br * r);  // steady state
  const Eigen::Vector2d loads = s.C * x + s.Dr * r;
  const double x_ac = 0.25 - airfoil.moment_slope / airfoil.lift_slope;
  CHECK(loads(0) == Approx(q_n(flow) * c * airfoil.lift_slope).epsilon(1e-10));
  CHECK(loads(1) == Approx(q_n(flow) * c * c * airfoil.lift_slope * (x_ea - x_ac)).epsilon(1e-10));
}

TEST_CASE("Wagner strip adds Theodorsen's apparent mass, Leishman has none", "[aero]") {
  const double c = 2.0, a = -0.3, b = 1.0, V = 120.0;
  const SectionFlow flow = flow_at(V, c);
  const SectionAirfoil airfoil;
  const StripAero w = strip_aero(AeroModel::Wagner, airfoil, flow, {c, a, 0.0});
  const StripAero q = strip_aero(AeroModel::QuasiSteady, airfoil, flow, {c, a, 0.0});
  const double m = kPi * flow.density * b * b;
  Eigen::Matrix<double, 2, 3> Da;
  Da << -m, 0.0, -m * b * a, -m * b * a, 0.0, -m * b * b * (0.125 + a * a);
  CHECK((w.Da - Da).norm() < 1e-14 * Da.norm());
  CHECK((q.Da - Da).norm() < 1e-14 * Da.norm());
  CHECK(w.A.rows() == 2);
  // The velocity terms: L += m V phi_dot, M_ea += -m V b (1/2 - a) phi_dot on top of the
  // circulatory part, which for Wagner has the direct 1/2 (alpha + q/2) at s = 0.
  const double half = 0.5 * q_n(flow) * c * airfoil.lift_slope;
  const double normalwash_phi_dot = (b / V) * (0.5 - a);
  CHECK(w.Dv(0, 2) == Approx(m * V + half * normalwash_phi_dot).epsilon(1e-12));
  const double arm = 0.25 + a / 2.0;  // x_ea - 1/4
  CHECK(w.Dv(1, 2) ==
        Approx(-m * V * b * (0.5 - a) + c * arm * half * normalwash_phi_dot).epsilon(1e-12));
}

TEST_CASE("Strip rejects a chord that differs between flow and geometry", "[aero]") {
  const SectionFlow flow = flow_at(200.0, 3.0);
  CHECK_THROWS_WITH(strip_aero(AeroModel::Wagner, SectionAirfoil{}, flow, {2.0, 0.0, 0.0}),
                    Catch::Contains("chord"));
}

TEST_CASE("Horizontal tail: half area, freestream q, lift at the tail arm", "[aero]") {
  const TailProperties tail{18.0, 33.0, 2.0 * kPi};
  const double V = 300.0, rho = 0.0023769;
  const TailLoads t = tail_loads(tail, V, rho);
  const double lift_per_alpha = 0.5 * rho * V * V * 9.0 * 2.0 * kPi;
  // alpha_t = theta0 - (w0_dot - y_t theta0_dot)/V; [w0, theta0] loads [L_t, -y_t L_t].
  CHECK(t.stiffness(0, 0) == 0.0);
  CHECK(t.stiffness(0, 1) == Approx(lift_per_alpha).epsilon(1e-14));
  CHECK(t.stiffness(1, 0) == 0.0);
  CHECK(t.stiffness(1, 1) == Approx(-33.0 * lift_per_alpha).epsilon(1e-14));
  CHECK(t.damping(0, 0) == Approx(-lift_per_alpha / V).epsilon(1e-14));
  CHECK(t.damping(0, 1) == Approx(33.0 * lift_per_alpha / V).epsilon(1e-14));
  CHECK(t.damping(1, 0) == Approx(33.0 * lift_per_alpha / V).epsilon(1e-14));
  CHECK(t.damping(1, 1) == Approx(-33.0 * 33.0 * lift_per_alpha / V).epsilon(1e-14));
  // Pitch damping is negative definite: the tail damps the short period.
  CHECK(t.damping(1, 1) < 0.0);
  CHECK_THROWS_AS(tail_loads(tail, 0.0, rho), Error);
}
