// The event finder (stability/crossings.hpp) on analytic curves with known zeros and minima, and
// on whole cases, where crossings and minima must not depend on the output grid (issue 13).
#include <catch2/catch.hpp>

#include <cmath>

#include "ccflutter/stability/analysis.hpp"
#include "ccflutter/stability/crossings.hpp"
#include "ccflutter/study/config.hpp"

using namespace ccflutter;
using namespace ccflutter::stability;

namespace test_crossings {

namespace {

struct Curve {
  std::function<double(double)> f, df;
  Sample operator()(double x) const { return Sample{x, f(x), df(x), true}; }
};

std::vector<Sample> samples(const Curve& c, std::vector<double> xs) {
  std::vector<Sample> out;
  for (double x : xs) out.push_back(c(x));
  return out;
}

EventScan scan(const Curve& c, std::vector<double> knots, bool least = true) {
  return scan_events(samples(c, knots), [c](double x) { return c(x); }, 1e-12, least);
}

}  // namespace

TEST_CASE("two crossings inside one knot interval are both found", "[stability][crossings]") {
  const Curve c{[](double x) { return (x - 0.4) * (x - 0.6); }, [](double x) { return 2 * x - 1.0; }};
  const EventScan s = scan(c, {0.0, 1.0});
  REQUIRE(s.zeros.size() == 2);
  CHECK(s.zeros[0].x == Approx(0.4).margin(1e-11));
  CHECK(s.zeros[0].falling);
  CHECK(s.zeros[1].x == Approx(0.6).margin(1e-11));
  CHECK_FALSE(s.zeros[1].falling);
  CHECK(s.least.x == Approx(0.5).margin(1e-9));
  CHECK(s.least.f == Approx(-0.01).margin(1e-15));
  CHECK(s.consistent);
}

TEST_CASE("a minimum and a maximum between two knots with equal slope signs are found",
          "[stability][crossings]") {
  // f = 4 (x - 1/2)^3 - 0.6 (x - 1/2) + 0.05: f' > 0 at both knots, three zeros in between.
  const Curve c{[](double x) { return 4 * std::pow(x - 0.5, 3) - 0.6 * (x - 0.5) + 0.05; },
                [](double x) { return 12 * std::pow(x - 0.5, 2) - 0.6; }};
  const EventScan s = scan(c, {0.0, 1.0});
  REQUIRE(s.zeros.size() == 3);
  CHECK_FALSE(s.zeros[0].falling);
  CHECK(s.zeros[1].falling);
  CHECK_FALSE(s.zeros[2].falling);
  for (const auto& z : s.zeros) CHECK(std::abs(c.f(z.x)) < 1e-10);
  CHECK(s.consistent);
}

TEST_CASE("a dip narrower than the knot spacing is found from the slopes", "[stability][crossings]") {
  // A Gaussian dip of width 0.03 at 0.37, knots 0.5 apart.
  const auto g = [](double x) { return std::exp(-std::pow((x - 0.37) / 0.03, 2)); };
  const Curve c{[g](double x) { return 0.5 - g(x); },
                [g](double x) { return 2 * (x - 0.37) / (0.03 * 0.03) * g(x); }};
  const EventScan s = scan(c, {0.0, 0.5, 1.0});
  REQUIRE(s.zeros.size() == 2);
  CHECK(s.zeros[0].x == Approx(0.37 - 0.03 * std::sqrt(std::log(2.0))).margin(1e-10));
  CHECK(s.zeros[1].x == Approx(0.37 + 0.03 * std::sqrt(std::log(2.0))).margin(1e-10));
  CHECK(s.least.f == Approx(-0.5).margin(1e-12));
}

TEST_CASE("a tangency is a minimum touching zero, not a crossing", "[stability][crossings]") {
  const Curve c{[](double x) { return (x - 0.5) * (x - 0.5); }, [](double x) { return 2 * (x - 0.5); }};
  const EventScan s = scan(c, {0.0, 0.3, 1.0});
  CHECK(s.zeros.empty());
  CHECK(s.least.x == Approx(0.5).margin(1e-9));
  CHECK(s.least.f >= 0.0);
  CHECK(s.least.f < 1e-18);
  CHECK(s.consistent);
}

TEST_CASE("a crossing exactly at a knot, at the first and at the last knot is found once",
          "[stability][crossings]") {
  const Curve rising{[](double x) { return x - 0.5; }, [](double) { return 1.0; }};
  const EventScan at_knot = scan(rising, {0.0, 0.5, 1.0});
  REQUIRE(at_knot.zeros.size() == 1);
  CHECK(at_knot.zeros[0].x == 0.5);
  CHECK_FALSE(at_knot.zeros[0].falling);

  const Curve falling{[](double x) { return -x; }, [](double) { return -1.0; }};
  const EventScan first = scan(falling, {0.0, 0.4, 1.0});  // f(0) = 0 is not below
  REQUIRE(first.zeros.size() == 1);
  CHECK(first.zeros[0].x == 0.0);
  CHECK(first.zeros[0].falling);

  const Curve last_one{[](double x) { return x - 1.0; }, [](double) { return 1.0; }};
  const EventScan last = scan(last_one, {0.0, 0.4, 1.0});
  REQUIRE(last.zeros.size() == 1);
  CHECK(last.zeros[0].x == 1.0);
  CHECK_FALSE(last.zeros[0].falling);
}

TEST_CASE("the least value is refined to 1e-10, smooth or at a kink", "[stability][crossings]") {
  const Curve smooth{[](double x) { return std::cosh(x - 0.3137) - 0.5; },
                     [](double x) { return std::sinh(x - 0.3137); }};
  const EventScan a = scan(smooth, {0.0, 0.25, 0.6, 1.0});
  CHECK(a.least.x == Approx(0.3137).margin(1e-10));
  CHECK(a.least.f == Approx(0.5).margin(1e-14));
  CHECK(a.zeros.empty());

  const Curve kink{[](double x) { return std::abs(x - 0.4123) + 0.1; },
                   [](double x) { return x < 0.4123 ? -1.0 : 1.0; }};
  const EventScan b = scan(kink, {0.0, 0.3, 0.7, 1.0});
  CHECK(b.least.x == Approx(0.4123).margin(1e-10));
  CHECK(b.least.f == Approx(0.1).margin(1e-10));

  // Not wanted: no refinement of a minimum that cannot change a sign.
  const EventScan c = scan(smooth, {0.0, 0.25, 0.6, 1.0}, false);
  CHECK(c.extrema.empty());
}

TEST_CASE("the scan flags an evaluator that contradicts its crossings", "[stability][crossings]") {
  // f = x^3 - 0.79 x + 0.21 = (x - 0.3)(x - 0.7)(x + 1): below zero between 0.3 and 0.7.
  const Curve c{[](double x) { return x * x * x - 0.79 * x + 0.21; },
                [](double x) { return 3 * x * x - 0.79; }};
  const ScalarFunction liar = [c](double x) {
    Sample s = c(x);
    if (std::abs(x - 0.5) < 0.005) s.f = 1.0;  // says "stable" between the crossings
    return s;
  };
  const EventScan honest = scan(c, {0.0, 0.2, 0.9, 1.0});
  REQUIRE(honest.zeros.size() == 2);
  CHECK(honest.consistent);
  const EventScan s = scan_events(samples(c, {0.0, 0.2, 0.9, 1.0}), liar, 1e-12, false);
  REQUIRE(s.zeros.size() == 2);
  CHECK_FALSE(s.consistent);
  CHECK_THAT(s.inconsistency, Catch::Contains("between the crossings"));
}

// ------------------------------------------------------------------ whole cases

namespace {

const char* kHighBlowing = "wing.blowing={schedule: constant_pressure_ratio, cmu_mach2: 0.004}";

CaseDefinition load(const std::string& rel, const std::vector<std::string>& sets) {
  study::Value tree = study::load_yaml_file(std::string(CCFLUTTER_SOURCE_DIR) + "/" + rel);
  for (const auto& s : sets) {
    const auto eq = s.find('=');
    study::set_path(tree, s.substr(0, eq), study::parse_yaml(s.substr(eq + 1), "--set"));
  }
  study::InputCache cache;
  return study::parse_case_config(tree, cache).definition;
}

std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> v;
  for (int k = 0; k < n; ++k) v.push_back(a + (b - a) * k / (n - 1));
  v.back() = b;
  return v;
}

const Crossing* find(const CaseResult& r, const std::string& mode, CrossingKind kind) {
  for (const auto& c : r.crossings)
    if (c.mode == mode && c.kind == kind) return &c;
  return nullptr;
}

const MinDamping& least(const CaseResult& r, const std::string& mode) {
  for (const auto& m : r.min_damping)
    if (m.mode == mode) return m;
  FAIL("no mode " << mode);
  return r.min_damping.front();
}

}  // namespace

TEST_CASE("issue 13 example: the 2B hump is found on 5, 8, 95 and 400 airspeeds alike",
          "[stability][crossings]") {
  CaseDefinition c = load("configs/baseline.yaml", {kHighBlowing, "wing.structural_damping=0.0058"});
  std::optional<CaseResult> reference;
  for (int n : {5, 8, 95, 400}) {
    c.flight.velocities = linspace(60.0, 1000.0, n);
    const CaseResult r = analyse_case(c);
    INFO(n << " airspeeds: " << r.message);
    REQUIRE(r.status == CaseStatus::Ok);
    const Crossing* onset = find(r, "2B", CrossingKind::FlutterOnset);
    const Crossing* recovery = find(r, "2B", CrossingKind::FlutterRecovery);
    REQUIRE(onset);
    REQUIRE(recovery);
    CHECK(onset->velocity == Approx(341.9358).epsilon(1e-6));
    CHECK(recovery->velocity == Approx(365.4098).epsilon(1e-6));
    CHECK(least(r, "2B").damping < -0.0058);  // consistent with the crossings
    CHECK(least(r, "1T").velocity == Approx(73.396).epsilon(1e-4));  // an interior minimum
    if (!reference) {
      reference = r;
      continue;
    }
    REQUIRE(r.crossings.size() == reference->crossings.size());
    for (std::size_t k = 0; k < r.crossings.size(); ++k) {
      CHECK(r.crossings[k].mode == reference->crossings[k].mode);
      CHECK(r.crossings[k].kind == reference->crossings[k].kind);
      CHECK(r.crossings[k].velocity == reference->crossings[k].velocity);  // bit for bit
    }
    for (std::size_t k = 0; k < r.min_damping.size(); ++k) {
      CHECK(r.min_damping[k].damping == reference->min_damping[k].damping);
      CHECK(r.min_damping[k].velocity == reference->min_damping[k].velocity);
    }
  }
}

TEST_CASE("a typical section's pitch pair splits: the mode reports its unstable real root on any grid",
          "[stability][crossings]") {
  // Quasi-steady Hodges-Pierce section: the lower pair meets the real axis near 230 m/s and
  // its larger real root crosses zero at the divergence speed 2.828 b omega_theta.
  CaseDefinition c = load("tests/data/configs/hodges_pierce.yaml", {"aero.model=quasi_steady"});
  for (int n : {6, 57, 400}) {
    c.flight.velocities = linspace(20.0, 300.0, n);
    const CaseResult r = analyse_case(c);
    REQUIRE(r.status == CaseStatus::Ok);
    const Crossing* divergence = find(r, "1B", CrossingKind::DivergenceOnset);
    REQUIRE(divergence);
    CHECK(divergence->velocity == Approx(282.8427).epsilon(1e-6));
    const MinDamping& m = least(r, "1B");
    CHECK(m.damping == -1.0);
    CHECK(m.velocity == divergence->velocity);
    // After the divergence every output point of 1B is the positive (less stable) real root.
    for (std::size_t k = 0; k < r.velocity.size(); ++k)
      if (r.velocity[k] > divergence->velocity) {
        CHECK(r.eigenvalue(k, 0).imag() == 0.0);
        CHECK(r.eigenvalue(k, 0).real() > 0.0);
      }
  }
}

TEST_CASE("an interior damping minimum of the +45 deg aircraft is refined, not the first airspeed",
          "[stability][crossings]") {
  CaseDefinition c = load("configs/baseline.yaml",
                          {kHighBlowing, "wing.sweep=45", "tail=null", "wing.root_offset=0"});
  c.flight.velocities = linspace(80.0, 1000.0, 6);
  const CaseResult coarse = analyse_case(c);
  c.flight.velocities = linspace(80.0, 1000.0, 300);
  const CaseResult fine = analyse_case(c);
  REQUIRE(coarse.status == CaseStatus::Ok);
  REQUIRE(fine.status == CaseStatus::Ok);
  const MinDamping& a = least(coarse, "1T");
  CHECK(a.velocity > 90.0);  // interior, near 104 ft/s
  CHECK(a.velocity < 120.0);
  CHECK(a.damping == Approx(0.0016164).epsilon(1e-3));
  CHECK(a.velocity == least(fine, "1T").velocity);
  CHECK(a.damping == least(fine, "1T").damping);
}

}  // namespace test_crossings
