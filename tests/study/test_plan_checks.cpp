// Checks at plan time (study/plan_checks.hpp, docs/CONFIG.md): the cases predicted to fail are
// exactly the cases that fail when computed, with the reason and the first valid airspeed.
#include <catch2/catch.hpp>

#include "ccflutter/stability/analysis.hpp"
#include "ccflutter/study/plan_checks.hpp"
#include "study_test_support.hpp"

using namespace ccflutter;
using namespace ccflutter::study;

namespace {

std::string plan_file(const std::string& name) {
  return std::string(CCFLUTTER_SOURCE_DIR) + "/tests/data/plan/" + name;
}

/// Every case: predicted problem (or "") and whether computing it fails.
void check_prediction(const LoadedStudy& s) {
  const auto problems = plan_problems(s);
  for (std::size_t i = 0; i < s.configs.size(); ++i) {
    const auto& id = s.study.cases[i].id;
    const bool predicted = std::any_of(problems.begin(), problems.end(),
                                       [&](const CaseProblem& p) { return p.id == id; });
    const auto result = stability::analyse_case(s.configs[i].definition);
    INFO(id << ": " << result.message);
    CHECK(predicted == (result.status == stability::CaseStatus::Failed));
  }
}

std::string message_of(const std::vector<CaseProblem>& problems, const std::string& id) {
  for (const auto& p : problems)
    if (p.id == id) return p.diagnostic.str();
  return "";
}

}  // namespace

TEST_CASE("low normal Mach at the first airspeeds: the failing cases and their first valid airspeed",
          "[study][plan]") {
  InputCache cache;
  const auto s = load_and_validate(plan_file("sweep_from_60.yaml"), {}, cache);
  const auto problems = plan_problems(s);
  REQUIRE(problems.size() == 4);
  CHECK(message_of(problems, "sweep=-15").empty());
  CHECK(message_of(problems, "sweep=0").empty());
  CHECK(message_of(problems, "sweep=15").empty());
  for (const char* id : {"sweep=-45", "sweep=45"}) {
    const std::string m = message_of(problems, id);
    INFO(m);
    CHECK(m.find("flight.velocity.start: case " + std::string(id) + " will fail") != std::string::npos);
    CHECK(m.find("normal Mach 0.0380 is below 0.05") != std::string::npos);
    CHECK(m.find("2 of 15 airspeeds fail (60 to 70 ft/s)") != std::string::npos);
    CHECK(m.find("first valid airspeed of the sweep: 80 ft/s") != std::string::npos);
    // 0.05 a / cos 45 deg, a = 1116.45 ft/s (ISA sea level)
    CHECK(m.find("V >= 78.9449 ft/s") != std::string::npos);
  }
  CHECK(message_of(problems, "sweep=30").find("first valid airspeed of the sweep: 70 ft/s") !=
        std::string::npos);
  check_prediction(s);
}

TEST_CASE("C_mu and Mach off the airfoil table's grid along the sweep", "[study][plan]") {
  InputCache cache;
  const auto s = load_and_validate(plan_file("table_range.yaml"), {}, cache);
  const auto problems = plan_problems(s);
  REQUIRE(problems.size() == 2);
  const std::string low = message_of(problems, "low_start");
  INFO(low);
  CHECK(low.find("flight.velocity[0]: case low_start will fail: at V = 20 ft/s") != std::string::npos);
  CHECK(low.find("Mach 0.0179") != std::string::npos);
  CHECK(low.find("2 of 4 airspeeds fail (20 to 40 ft/s)") != std::string::npos);
  CHECK(low.find("first valid airspeed of the sweep: 60 ft/s") != std::string::npos);
  // C_mu = 0.004 / M_n^2 = 2 (the table's largest C_mu) at M_n = 0.044721, V = 49.929 ft/s
  CHECK(low.find("V >= 49.929") != std::string::npos);
  const std::string huge = message_of(problems, "huge_cmu");
  INFO(huge);
  CHECK(huge.find("C_mu 2.5 is outside the grid [0, 2]") != std::string::npos);
  CHECK(huge.find("no airspeed of the sweep is valid") != std::string::npos);
  CHECK(message_of(problems, "fine").empty());
  check_prediction(s);
}

TEST_CASE("a table that ends below the last airspeed: valid up to a limit", "[study][plan]") {
  const auto dir = ccflutter::testing::temp_dir("plan_table");
  ccflutter::testing::write_file(dir / "short.yaml",
                                 "airfoil_table: short\nalpha: 4\nextrapolation: error\n"
                                 "mach: [0.03, 0.5]\ncmu: [0, 2]\n"
                                 "lift_slope: [[5.7, 5.7], [5.7, 5.7]]\n"
                                 "moment_slope: [[0, 0], [0, 0]]\n");
  const std::string study = ccflutter::testing::write_file(
      dir / "study.yaml",
      "study: short_table\nbase: " CCFLUTTER_SOURCE_DIR "/configs/baseline.yaml\n"
      "set: {model: cantilever, wing.elements: 4, analysis.elastic_modes: 2,\n"
      "      wing.airfoil: {file: short.yaml}, flight.velocity: {start: 100, stop: 700, num: 7}}\n");
  InputCache cache;
  const auto s = load_and_validate(study, {}, cache);
  const auto problems = plan_problems(s);
  REQUIRE(problems.size() == 1);
  const std::string m = problems[0].diagnostic.str();
  INFO(m);
  CHECK(m.find("flight.velocity.stop:") != std::string::npos);
  CHECK(m.find("at V = 600 ft/s") != std::string::npos);
  CHECK(m.find("2 of 7 airspeeds fail (600 to 700 ft/s)") != std::string::npos);
  // Mach 0.5 at a = 1116.45 ft/s: V = 558.225 ft/s
  CHECK(m.find("valid from 100 to 500 ft/s (the limit is V <= 558.225 ft/s)") != std::string::npos);
  check_prediction(s);
  std::filesystem::remove_all(dir);
}
