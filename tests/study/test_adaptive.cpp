// Search and refine studies (study/adaptive.hpp): Brent's method on known functions, the
// search:/refine: blocks and their located errors.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <limits>

#include "../test_support.hpp"
#include "ccflutter/study/adaptive.hpp"
#include "ccflutter/study/study.hpp"
#include "study_test_support.hpp"

using namespace ccflutter;
using namespace ccflutter::study;
using ccflutter::testing::input_error;
using ccflutter::testing::repo_file;
using ccflutter::testing::temp_dir;
using ccflutter::testing::write_file;

namespace {

struct Solved {
  double root;
  double other;
  int evaluations;
};

Solved solve(const std::function<double(double)>& f, double a, double b, double rtol,
             double atol = 0) {
  BrentSolver s(a, f(a), b, f(b), rtol, atol);
  while (!s.converged()) {
    s.tell(f(s.next()));
    if (s.evaluations() > 200) FAIL("no convergence");
  }
  return {s.root(), s.other_end(), s.evaluations()};
}

}  // namespace

TEST_CASE("Brent: smooth roots to the tolerance in few evaluations", "[study][adaptive]") {
  // x^3 - 2 on [0, 3]: root 2^(1/3)
  const double root = std::cbrt(2.0);
  const auto r = solve([](double x) { return x * x * x - 2; }, 0, 3, 1e-10);
  CHECK(std::abs(r.root - root) <= 1e-10 * root);
  CHECK(std::abs(r.other - r.root) <= 1e-10 * root * 1.01);  // the bracket is closed to tolerance
  CHECK(r.evaluations <= 12);  // bisection would need 35
  // a decreasing function and an absolute tolerance
  const auto c = solve([](double x) { return std::cos(x); }, 0, 3, 1e-10, 1e-9);
  CHECK(std::abs(c.root - M_PI / 2) <= 1e-9);
  CHECK(c.evaluations <= 10);
}

TEST_CASE("Brent: a jump is located by bisection, infinite values included", "[study][adaptive]") {
  // no onset (counted +inf) above x = 0.3; -1 below: the root finder closes on the jump
  const auto f = [](double x) { return x < 0.3 ? -1.0 : std::numeric_limits<double>::infinity(); };
  const auto r = solve(f, 0, 1, 1e-6);
  CHECK(std::min(r.root, r.other) <= 0.3);
  CHECK(std::max(r.root, r.other) >= 0.3);
  CHECK(std::abs(r.root - r.other) <= 1e-6 * 0.3 * 1.01);
  CHECK(r.evaluations <= 25);
}

TEST_CASE("Brent: the bracket must change sign", "[study][adaptive]") {
  CHECK_THROWS_AS(BrentSolver(0, 1, 1, 2, 1e-6, 0), Error);
  CHECK_THROWS_AS(BrentSolver(0, std::nan(""), 1, -2, 1e-6, 0), Error);
  BrentSolver exact(0, 0, 1, 2, 1e-6, 0);  // a zero at an end: converged at once
  CHECK(exact.converged());
  CHECK(exact.root() == 0);
}

TEST_CASE("search: and refine: blocks are read and every problem located", "[study][adaptive]") {
  const auto dir = temp_dir("adaptive_spec");
  const std::string base = repo_file("tests/data/configs/hodges_pierce.yaml");
  const auto study = [&](const std::string& name, const std::string& body) {
    return write_file(dir / (name + ".yaml"),
                      "study: " + name + "\nbase: " + base + "\n" + body);
  };
  const Study good = load_study(study("good", R"(sweep:
  product: {section.mass_ratio: [10, 20]}
search:
  parameter: section.omega_theta
  range: [60, 140]
  scale: log
  outcome: flutter_onset
  mode: 1T
  target: 200
  tolerance: 1e-6
)"));
  REQUIRE(good.adaptive);
  REQUIRE(good.adaptive->search);
  const SearchSpec& s = *good.adaptive->search;
  CHECK(s.parameter == "section.omega_theta");
  CHECK(s.low == 60);
  CHECK(s.high == 140);
  CHECK(s.log_scale);
  CHECK(s.outcome == "flutter_onset_tas");  // the alias
  CHECK(s.missing_is_above);                // an onset: none in range counts as above
  CHECK(s.tolerance == 1e-6);
  CHECK(s.max_evaluations >= s.scan);
  CHECK(good.cases.size() == 2);

  const std::string bad = input_error([&] {
    load_study(study("bad", R"(sweep:
  product: {section.mass_ratio: [10, 20]}
search:
  parameter: section.mass_ratio
  range: [5, 1]
  outcome: flutter_speed
  mode: 1T
  tolerance: 2
  scann: 3
)"));
  });
  CHECK_THAT(bad, Catch::Contains("bad.yaml:11:3: search.scann: unknown key; did you mean 'scan'?"));
  CHECK_THAT(bad, Catch::Contains("search.parameter: 'section.mass_ratio' is swept"));
  CHECK_THAT(bad, Catch::Contains("search.range: must be [low, high] with low < high"));
  CHECK_THAT(bad, Catch::Contains("search.outcome: 'flutter_speed' is not a numeric column of the modes table"));
  CHECK_THAT(bad, Catch::Contains("search.target: missing"));
  CHECK_THAT(bad, Catch::Contains("search.tolerance: must be from 1e-10 to below 1"));

  CHECK_THAT(input_error([&] {
               load_study(study("unknown_key", "search: {parameter: section.omega_thet, range: [1, 2], "
                                               "outcome: first_instability, target: 3}\n"));
             }),
             Catch::Contains("search.parameter: 'section.omega_thet' is not a config key"));
  CHECK_THAT(input_error([&] {
               load_study(study("case_outcome", "search: {parameter: section.omega_theta, range: [1, 2], "
                                                "outcome: required_damping, target: 3}\n"));
             }),
             Catch::Contains("not a numeric column of the cases table (give mode: for a per-mode outcome)"));
  CHECK_THAT(input_error([&] {
               load_study(study("refine_unswept", "refine: {parameter: section.omega_theta}\n"));
             }),
             Catch::Contains("refine.parameter: 'section.omega_theta' is not swept"));
  CHECK_THAT(input_error([&] {
               load_study(study("refine_text", "sweep: {product: {aero.model: [wagner, quasi_steady]}}\n"
                                               "refine: {parameter: aero.model}\n"));
             }),
             Catch::Contains("refine needs numbers in the sweep of 'aero.model'"));
  CHECK_THAT(input_error([&] {
               load_study(study("both", "sweep: {product: {section.mass_ratio: [10, 20]}}\n"
                                        "refine: {parameter: section.mass_ratio}\n"
                                        "search: {parameter: section.omega_theta, range: [1, 2], "
                                        "outcome: first_instability, target: 3}\n"));
             }),
             Catch::Contains("either search: or refine:, not both"));
}
