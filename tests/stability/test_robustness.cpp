// Overflowing inputs fail the case with a message instead of hanging (issue 18): the optimal
// assignment used to loop forever on the NaN costs of overflowed roots.
#include <catch2/catch.hpp>

#include "ccflutter/stability/analysis.hpp"
#include "ccflutter/study/config.hpp"

using namespace ccflutter;

namespace test_robustness {

namespace {

stability::CaseDefinition baseline(const std::vector<std::string>& sets) {
  study::Value tree = study::load_yaml_file(std::string(CCFLUTTER_SOURCE_DIR) + "/configs/baseline.yaml");
  for (const auto& s : sets) {
    const auto eq = s.find('=');
    study::set_path(tree, s.substr(0, eq), study::parse_yaml(s.substr(eq + 1), "--set"));
  }
  study::InputCache cache;
  return study::parse_case_config(tree, cache).definition;
}

}  // namespace

TEST_CASE("an air density of 1e300 fails the case with a message", "[stability][robustness]") {
  const auto r = stability::analyse_case(baseline({"flight.density=1e+300"}));
  CHECK(r.status == stability::CaseStatus::Failed);
  INFO(r.message);
  CHECK_THAT(r.message, Catch::Contains("overflow") || Catch::Contains("non-finite"));
}

TEST_CASE("an airfoil lift slope of 1e300 fails the case with a message", "[stability][robustness]") {
  for (const char* model : {"aircraft", "cantilever"}) {
    const auto r = stability::analyse_case(
        baseline({std::string("model=") + model, "wing.airfoil={lift_slope: 1e+300, aero_center: 0.25}"}));
    INFO(model << ": " << r.message);
    CHECK(r.status == stability::CaseStatus::Failed);
    CHECK_THAT(r.message, Catch::Contains("overflow") || Catch::Contains("non-finite"));
  }
}

}  // namespace test_robustness
