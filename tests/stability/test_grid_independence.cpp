// Acceptance test of issue 13: for every reduced regression study, the crossings (kind, mode,
// airspeed to 1e-6 relative) and the least damping per mode (damping, airspeed and required
// structural damping to 1e-6) computed on 6 output airspeeds equal those on 1000 output airspeeds
// over the same range. The same check on every study in studies/ is the hidden test
// "[.acceptance_studies]" (scripts/check_grid_independence.sh runs it; about a minute).
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include "ccflutter/stability/analysis.hpp"
#include "ccflutter/study/loader.hpp"

using namespace ccflutter;

namespace test_grid_independence {

namespace {

std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> v;
  for (int k = 0; k < n; ++k) v.push_back(a + (b - a) * k / (n - 1));
  v.back() = b;
  return v;
}

bool close(double a, double b) { return std::abs(a - b) <= 1e-6 * std::max(1.0, std::abs(b)); }

void compare(const stability::CaseResult& a, const stability::CaseResult& b) {
  REQUIRE(a.status == stability::CaseStatus::Ok);
  REQUIRE(b.status == stability::CaseStatus::Ok);
  REQUIRE(a.crossings.size() == b.crossings.size());
  for (std::size_t k = 0; k < a.crossings.size(); ++k) {
    const auto& x = a.crossings[k];
    const auto& y = b.crossings[k];
    INFO(x.mode << " " << stability::to_string(x.kind) << " at " << x.velocity << " vs " << y.mode
                << " " << stability::to_string(y.kind) << " at " << y.velocity);
    CHECK(x.mode == y.mode);
    CHECK(x.kind == y.kind);
    CHECK(x.at_sweep_start == y.at_sweep_start);
    CHECK(close(x.velocity, y.velocity));
  }
  REQUIRE(a.min_damping.size() == b.min_damping.size());
  for (std::size_t k = 0; k < a.min_damping.size(); ++k) {
    const auto& x = a.min_damping[k];
    const auto& y = b.min_damping[k];
    INFO(x.mode << ": " << x.damping << " at " << x.velocity << " vs " << y.damping << " at " << y.velocity);
    CHECK(std::abs(x.damping - y.damping) <= 1e-6);
    CHECK(close(x.velocity, y.velocity));
    CHECK(std::abs(x.required_structural_damping - y.required_structural_damping) <= 1e-6);
  }
}

/// Every case of every study in `folder` on 6 and on 1000 airspeeds over its range; the cases run.
int check_folder(const std::string& folder) {
  const std::filesystem::path dir = std::filesystem::path(CCFLUTTER_SOURCE_DIR) / folder;
  std::vector<std::filesystem::path> studies;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".yaml") studies.push_back(e.path());
  std::sort(studies.begin(), studies.end());
  int cases = 0;
  for (const auto& path : studies) {
    study::InputCache cache;
    const auto loaded = study::load_and_validate(path.string(), {}, cache);
    for (std::size_t i = 0; i < loaded.configs.size(); ++i) {
      INFO(path.filename().string() << " case " << loaded.study.cases[i].id);
      auto coarse = loaded.configs[i].definition;
      const auto v = coarse.flight.velocities;
      auto fine = coarse;
      coarse.flight.velocities = linspace(v.front(), v.back(), 6);
      fine.flight.velocities = linspace(v.front(), v.back(), 1000);
      compare(stability::analyse_case(coarse), stability::analyse_case(fine));
      ++cases;
    }
  }
  return cases;
}

}  // namespace

TEST_CASE("crossings and minima of every reduced regression study are the same on 6 and 1000 airspeeds",
          "[stability][acceptance]") {
  CHECK(check_folder("tests/regression/studies") >= 15);
}

TEST_CASE("crossings and minima of every study in studies/ are the same on 6 and 1000 airspeeds",
          "[.acceptance_studies]") {
  const int cases = check_folder("studies");
  WARN("cases checked: " << cases);
  CHECK(cases >= 60);
}

}  // namespace test_grid_independence
