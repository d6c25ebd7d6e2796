// summary --json field names (DESIGN §3), compare's tolerances and reports, merging shards.
#include <catch2/catch.hpp>

#include <cmath>

#include "../test_support.hpp"
#include "ccflutter/io/compare.hpp"
#include "ccflutter/io/merge.hpp"
#include "ccflutter/io/result_file.hpp"
#include "ccflutter/io/summary.hpp"

namespace ccflutter::io::testing {  // tests/io/test_fixture.cpp
ResultFile synthetic_result_file();
void check_same_file(const ResultFile& a, const ResultFile& b);
}  // namespace ccflutter::io::testing

using namespace ccflutter;
using namespace ccflutter::io;
using ccflutter::testing::temp_dir;
using io::testing::synthetic_result_file;
using nlohmann::json;

namespace {
std::vector<std::string> keys_of(const json& j) {
  std::vector<std::string> k;
  for (auto it = j.begin(); it != j.end(); ++it) k.push_back(it.key());
  std::sort(k.begin(), k.end());
  return k;
}

using Keys = std::vector<std::string>;
}  // namespace

TEST_CASE("summary_json has the field names and types of DESIGN section 3", "[io]") {
  const json s = summary_json(synthetic_result_file());
  CHECK(s.at("schema") == "ccflutter-summary");
  CHECK(s.at("version") == 1);
  CHECK(s.at("complete") == true);
  REQUIRE(s.at("cases").size() == 2);
  const json& c = s["cases"][0];
  CHECK(keys_of(c) == Keys{"crossings", "id", "index", "key", "min_damping", "modes", "parameters",
                           "status", "units"});
  CHECK(c["id"] == "sweep_m45_base");
  CHECK(c["index"] == 0);
  CHECK(c["status"] == "ok");
  CHECK(c["parameters"]["wing.sweep"].is_number());
  CHECK(c["parameters"]["wing.sweep"] == -45.0);
  CHECK(c["parameters"]["label"] == "base");
  CHECK(c["units"] == json({{"velocity", "ft/s"}, {"frequency", "rad/s"}}));
  REQUIRE(c["modes"].size() == 3);
  CHECK(c["modes"][1] == json({{"label", "1B"}, {"natural_frequency", 12.3}}));
  REQUIRE(c["crossings"].size() == 3);
  CHECK(keys_of(c["crossings"][0]) == Keys{"at_sweep_start", "damping_threshold", "frequency",
                                           "kind", "mach", "mode", "velocity", "velocity_eas"});
  CHECK(c["crossings"][0]["velocity_eas"].is_null());  // the fixture's density is not known
  CHECK(c["crossings"][0]["at_sweep_start"] == true);
  CHECK(c["crossings"][0]["kind"] == "flutter_onset");
  CHECK(keys_of(c["crossings"][1]) ==
        Keys{"damping_threshold", "frequency", "kind", "mach", "mode", "velocity", "velocity_eas"});
  CHECK(c["crossings"][1]["kind"] == "flutter_recovery");
  CHECK(c["crossings"][2]["kind"] == "divergence_onset");
  REQUIRE(c["min_damping"].size() == 3);
  CHECK(keys_of(c["min_damping"][1]) ==
        Keys{"damping", "mode", "required_structural_damping", "velocity", "velocity_eas"});
  CHECK(c["min_damping"][1]["required_structural_damping"] == 0.05);
  const json& failed = s["cases"][1];
  CHECK(failed["status"] == "failed");
  CHECK(failed["message"] == "eigen solve did not converge at V = 300 m/s");
  CHECK(failed["units"]["velocity"] == "m/s");
  CHECK(failed["crossings"].empty());
  CHECK(failed["parameters"]["wing.sweep"] == 0.0);
}

TEST_CASE("the text summary shows each case, its crossings and least damping with units", "[io]") {
  const std::string text = summary_text(synthetic_result_file());
  CHECK_THAT(text, Catch::Contains("case 0 'sweep_m45_base': ok  wing.sweep=-45  label=base"));
  CHECK_THAT(text, Catch::Contains("velocity [ft/s]"));
  CHECK_THAT(text, Catch::Contains("flutter_onset"));
  CHECK_THAT(text, Catch::Contains("* unstable at the first airspeed"));
  CHECK_THAT(text, Catch::Contains("required zeta_s"));
  CHECK_THAT(text, Catch::Contains("case 1 'sweep_0_half': failed"));
  CHECK_THAT(text, Catch::Contains("failed: eigen solve did not converge"));
}

TEST_CASE("identical result files compare equal at rtol = atol = 0", "[io]") {
  const auto dir = temp_dir("io_cmp_same");
  const auto path = (dir / "a.h5").string();
  write_result_file(path, synthetic_result_file());
  const ResultFile a = read_result_file(path), b = read_result_file(path);
  const CompareOptions exact{0.0, 0.0};
  const auto c = compare_results(a, b, exact);
  CHECK(c.equal);
  CHECK(c.differences.empty());
  CHECK(c.notes.empty());
  CHECK_THAT(format_comparison(c, exact), Catch::EndsWith("equal within rtol=0, atol=0\n"));
}

TEST_CASE("a 1 % change in one crossing velocity is one difference", "[io]") {
  const ResultFile a = synthetic_result_file();
  ResultFile b = a;
  b.cases[0].result.crossings[1].velocity *= 1.01;
  const auto c = compare_results(a, b);
  REQUIRE(c.differences.size() == 1);
  const Difference& d = c.differences[0];
  CHECK(d.case_id == "sweep_m45_base");
  CHECK(d.mode == "1B");
  CHECK(d.quantity == "flutter_recovery[0].velocity");
  CHECK(d.a == a.cases[0].result.crossings[1].velocity);
  CHECK(d.b == b.cases[0].result.crossings[1].velocity);
  CHECK(d.abs_diff == Approx(0.01 * d.a));
  CHECK_FALSE(c.equal);
  CHECK_THAT(format_comparison(c, {}), Catch::EndsWith("1 difference\n"));
  // a change well inside rtol is no difference
  b = a;
  b.cases[0].result.crossings[1].velocity *= 1 + 1e-8;
  CHECK(compare_results(a, b).equal);
  CHECK_FALSE(compare_results(a, b, {0.0, 0.0}).equal);
}

TEST_CASE("a 1 % change in one damping value is reported at its mode and airspeed", "[io]") {
  const ResultFile a = synthetic_result_file();
  ResultFile b = a;
  b.cases[0].result.damping(2, 1) *= 1.01;
  const auto c = compare_results(a, b);
  REQUIRE(c.differences.size() == 1);
  CHECK(c.differences[0].quantity == "damping");
  CHECK(c.differences[0].mode == "1B");
  CHECK(c.differences[0].velocity == a.cases[0].result.velocity[2]);
  // and in min_damping
  b = a;
  b.cases[0].result.min_damping[1].damping *= 1.01;
  const auto m = compare_results(a, b);
  REQUIRE(m.differences.size() == 1);
  CHECK(m.differences[0].quantity == "min_damping.damping");
}

TEST_CASE("compare reports missing cases, status changes, crossing counts and modes", "[io]") {
  const ResultFile a = synthetic_result_file();
  ResultFile b = a;
  b.cases.pop_back();
  auto c = compare_results(a, b);
  REQUIRE(c.differences.size() == 1);
  CHECK(c.differences[0].detail == "missing in B");

  b = a;
  b.cases[0].result.status = stability::CaseStatus::Failed;
  c = compare_results(a, b);
  REQUIRE(c.differences.size() == 1);
  CHECK(c.differences[0].quantity == "status");
  CHECK(c.differences[0].detail == "ok -> failed");

  b = a;
  b.cases[0].result.crossings.pop_back();  // 1T divergence_onset gone
  c = compare_results(a, b, {1.0, 1.0});   // counts differ whatever the tolerance
  REQUIRE(c.differences.size() == 1);
  CHECK(c.differences[0].quantity == "divergence_onset count");

  b = a;
  b.cases[0].result.mode_label[2] = "2B";
  c = compare_results(a, b);
  bool missing = false, extra = false;
  for (const auto& d : c.differences) {
    missing = missing || (d.mode == "1T" && d.quantity == "mode" && d.detail == "missing in B");
    extra = extra || (d.mode == "2B" && d.quantity == "mode" && d.detail == "only in B");
  }
  CHECK(missing);
  CHECK(extra);
}

TEST_CASE("curves on different velocity grids are compared by linear interpolation, with a note",
          "[io]") {
  ResultFile a = synthetic_result_file();
  auto& ra = a.cases[0].result;
  // damping and frequency linear in V: interpolation onto A's grid is exact up to rounding
  auto linear = [](double v, int j) { return 0.001 * v * (j + 1) - 0.2; };
  ResultFile b = a;
  auto& rb = b.cases[0].result;
  rb.velocity = {50.0, 400.0, 700.0, 1100.0, 1500.0};
  rb.damping.resize(5, 3);
  rb.frequency.resize(5, 3);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 3; ++j) rb.damping(i, j) = rb.frequency(i, j) = linear(rb.velocity[i], j);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) ra.damping(i, j) = ra.frequency(i, j) = linear(ra.velocity[i], j);
  auto c = compare_results(a, b);
  CHECK(c.equal);
  REQUIRE(c.notes.size() == 1);
  CHECK_THAT(c.notes[0], Catch::Contains("interpolated linearly"));
  rb.damping(1, 2) += 0.01;  // B's point at 400 ft/s
  c = compare_results(a, b);
  CHECK_FALSE(c.equal);
  REQUIRE(c.differences.size() == 3);  // A's 60, 200.5 and 321.98 ft/s interpolate from it
  CHECK(c.differences[0].quantity == "damping");
  CHECK(c.differences[0].mode == "1T");
  CHECK(c.differences[2].velocity == ra.velocity[2]);
}

TEST_CASE("the difference table stops at 50 rows and says how many more", "[io]") {
  const ResultFile a = synthetic_result_file();
  ResultFile b = a;
  b.cases[0].result.frequency.array() += 1.0;  // 12 points
  b.cases[0].result.damping.array() += 1.0;    // 12 points
  Comparison c = compare_results(a, b);
  REQUIRE(c.differences.size() == 24);
  const std::string text = format_comparison(c, {}, 10);
  CHECK_THAT(text, Catch::Contains("... and 14 more"));
  CHECK_THAT(text, Catch::EndsWith("24 differences\n"));
}

TEST_CASE("merging two shard files gives the unsharded file", "[io]") {
  const auto dir = temp_dir("io_merge");
  const ResultFile whole = synthetic_result_file();
  ResultFile s1 = whole, s2 = whole;
  s1.cases = {whole.cases[1]};  // shards hold any subset, in any order
  s2.cases = {whole.cases[0]};
  const auto p1 = (dir / "s1.h5").string(), p2 = (dir / "s2.h5").string();
  write_result_file(p1, s1);
  write_result_file(p2, s2);
  const ResultFile merged = merge_shards({read_result_file(p1), read_result_file(p2)}, {p1, p2});
  CHECK(merged.complete);
  io::testing::check_same_file(whole, merged);
  CHECK(compare_results(whole, merged, {0.0, 0.0}).equal);
}

TEST_CASE("merge refuses repeated cases and shards of another study, naming the files", "[io]") {
  const ResultFile whole = synthetic_result_file();
  CHECK_THROWS_WITH(
      merge_shards({whole, whole}, {"a.h5", "b.h5"}),
      Catch::Contains("b.h5") && Catch::Contains("case index 0") && Catch::Contains("a.h5"));
  ResultFile other = whole;
  other.study_yaml += "# edited\n";
  other.cases.clear();
  CHECK_THROWS_AS(merge_shards({whole, other}, {"a.h5", "b.h5"}), InputError);
  CHECK_THROWS_WITH(merge_shards({whole, other}, {"a.h5", "b.h5"}),
                    Catch::Contains("b.h5: not a shard of the same study as 'a.h5'"));
}

TEST_CASE("a merge missing an index or with an incomplete shard is incomplete", "[io]") {
  ResultFile s1 = synthetic_result_file(), s2 = s1;
  s1.cases = {s1.cases[0]};
  s2.cases.clear();
  CHECK_FALSE(merge_shards({s1, s2}).complete);  // index 1 of study_cases = 2 missing
  ResultFile t1 = synthetic_result_file(), t2 = t1;
  t1.cases = {t1.cases[0]};
  t2.cases = {t2.cases[1]};
  t2.complete = false;
  CHECK_FALSE(merge_shards({t1, t2}).complete);
  t2.complete = true;
  CHECK(merge_shards({t1, t2}).complete);
}
