// Study expansion (DESIGN.md §4): counts and order of product x zip, ranges, --set, case ids,
// and the located errors of malformed studies.

#include <catch2/catch.hpp>

#include <regex>
#include <set>

#include "../test_support.hpp"
#include "ccflutter/study/loader.hpp"
#include "ccflutter/study/study.hpp"
#include "study_test_support.hpp"

using namespace ccflutter;
using namespace ccflutter::study;
using ccflutter::testing::input_error;
using ccflutter::testing::study_file;
using ccflutter::testing::write_file;

namespace {

std::string text_at(const Value& tree, const std::string& path) {
  const Value* v = find_path(tree, path);
  return v ? v->text() : "<absent>";
}

double number_at(const Value& tree, const std::string& path) {
  const Value* v = find_path(tree, path);
  REQUIRE(v);
  REQUIRE(v->as_number());
  return *v->as_number();
}

std::vector<std::string> ids_of(const Study& s) {
  std::vector<std::string> ids;
  for (const auto& c : s.cases) ids.push_back(c.id);
  return ids;
}

/// A study in a temp dir over the baseline (studies there do not need to validate).
std::string temp_study(const std::string& name, const std::string& body) {
  const auto dir = ccflutter::testing::temp_dir("study");
  return write_file(dir / (name + ".yaml"),
                    "study: " + name + "\nbase: " CCFLUTTER_SOURCE_DIR "/configs/baseline.yaml\n" +
                        body);
}

}  // namespace

TEST_CASE("product x zip expands to the product of the groups, first group slowest", "[study]") {
  const Study s = load_study(study_file("free_free.yaml"));
  CHECK(s.is_study);
  CHECK(s.name == "fig10_sweep_free_free");
  REQUIRE(s.cases.size() == 9);
  CHECK(s.swept_keys == std::vector<std::string>{"wing.sweep", "fuselage.pitch_inertia"});
  CHECK(ids_of(s) == std::vector<std::string>{
                         "base_sweep=-45", "half_sweep=-45", "quarter_sweep=-45",
                         "base_sweep=0", "half_sweep=0", "quarter_sweep=0",
                         "base_sweep=45", "half_sweep=45", "quarter_sweep=45"});
  const double inertia[] = {34237, 17118, 8559};
  for (std::size_t i = 0; i < s.cases.size(); ++i) {
    const auto& c = s.cases[i];
    INFO(c.id);
    CHECK(c.index == static_cast<int>(i));
    CHECK(number_at(c.tree, "wing.sweep") == -45.0 + 45.0 * static_cast<double>(i / 3));
    CHECK(number_at(c.tree, "fuselage.pitch_inertia") == inertia[i % 3]);
    REQUIRE(c.parameters.size() == 2);
    CHECK(c.parameters[0].first == "wing.sweep");
    CHECK(c.parameters[1].first == "fuselage.pitch_inertia");
    CHECK(c.labels.size() == 1);
    CHECK(find_path(c.tree, "tail") == nullptr);  // set: {tail: null}
    CHECK(number_at(c.tree, "wing.root_offset") == 0.0);
    CHECK(number_at(c.tree, "wing.chord") == 3.0);  // from the base
  }
}

TEST_CASE("several groups as a list: 3 x 2 x 2 x 2 = 24 cases, last key fastest", "[study]") {
  const Study s = load_study(study_file("sweep24.yaml"));
  REQUIRE(s.cases.size() == 24);
  CHECK(s.description == "baseline aircraft, coarse mesh, two elastic modes, 11 airspeeds");
  CHECK(s.swept_keys == std::vector<std::string>{"wing.sweep", "fuselage.pitch_inertia",
                                                 "wing.blowing", "tail"});
  CHECK(s.cases[0].id == "unblown_tail_sweep=-30_pitch_inertia=34237");
  CHECK(s.cases[1].id == "unblown_no_tail_sweep=-30_pitch_inertia=34237");
  CHECK(s.cases[2].id == "blown_tail_sweep=-30_pitch_inertia=34237");
  CHECK(s.cases[4].id == "unblown_tail_sweep=-30_pitch_inertia=17118");
  CHECK(s.cases[23].id == "blown_no_tail_sweep=30_pitch_inertia=17118");
  CHECK(find_path(s.cases[0].tree, "tail.area") != nullptr);
  CHECK(find_path(s.cases[1].tree, "tail") == nullptr);  // a swept null removes the key
  CHECK(text_at(s.cases[2].tree, "wing.blowing.schedule") == "constant_pressure_ratio");
  CHECK(text_at(s.cases[0].tree, "wing.blowing.schedule") == "none");
  CHECK(find_path(s.cases[0].tree, "wing.blowing.cmu_mach2") == nullptr);  // swept maps replace
  for (const auto& c : s.cases) {
    CHECK(number_at(c.tree, "wing.elements") == 6);
    CHECK(number_at(c.tree, "flight.velocity.num") == 11);
  }
}

TEST_CASE("within one product the last key varies fastest", "[study]") {
  const Study s = load_study(temp_study("order", "sweep:\n  product: {wing.chord: [1, 2], "
                                                 "wing.sweep: [10, 20, 30]}\n"));
  CHECK(ids_of(s) == std::vector<std::string>{
                         "chord=1_sweep=10", "chord=1_sweep=20", "chord=1_sweep=30",
                         "chord=2_sweep=10", "chord=2_sweep=20", "chord=2_sweep=30"});
}

TEST_CASE("a range {start, stop, num} sweeps evenly with exact end points", "[study]") {
  const Study s = load_study(study_file("cantilever_blowing.yaml"));
  REQUIRE(s.cases.size() == 4);
  CHECK(ids_of(s) == std::vector<std::string>{"cmu_mach2=0", "cmu_mach2=0.002",
                                              "cmu_mach2=0.004", "cmu_mach2=0.006"});
  CHECK(number_at(s.cases[3].tree, "wing.blowing.cmu_mach2") == 0.006);
  CHECK(text_at(s.cases[0].tree, "wing.blowing.schedule") == "constant_pressure_ratio");
}

TEST_CASE("the example studies validate", "[study]") {
  for (const auto* f : {"sweep24.yaml", "free_free.yaml", "cantilever_blowing.yaml",
                        "equiv_block.yaml", "equiv_flow.yaml", "chain/top.yaml"}) {
    INFO(f);
    InputCache cache;
    CHECK_NOTHROW(load_and_validate(study_file(f), {}, cache));
  }
}

TEST_CASE("command-line --set applies to every case after the study's set and sweep", "[study]") {
  const Study s = load_study(study_file("sweep24.yaml"), {"wing.chord=4", "wing.elements=8"});
  REQUIRE(s.cases.size() == 24);
  for (const auto& c : s.cases) {
    CHECK(number_at(c.tree, "wing.chord") == 4);
    CHECK(number_at(c.tree, "wing.elements") == 8);  // over the study's set (6)
  }
  // Not over the sweep: every case would run at 10 while its id and /study/ showed the swept
  // value. A swept key, a map holding one or a key inside one is refused, located.
  for (const char* set : {"wing.sweep=10", "wing={sweep: 10}", "wing.sweep.x=1"}) {
    const std::string message =
        ccflutter::testing::input_error([&] { load_study(study_file("free_free.yaml"), {set}); });
    INFO(set);
    CHECK_THAT(message, Catch::Contains(std::string("--set ") + set + ":1:1: ") &&
                            Catch::Contains("the study sweeps 'wing.sweep' (") &&
                            Catch::Contains("free_free.yaml:7:13): --set cannot override a swept key"));
  }
  CHECK_NOTHROW(load_study(study_file("free_free.yaml"), {"wing.sweeps_x=1"}));  // no overlap
}

TEST_CASE("a study-less config is one case named by its file stem", "[study]") {
  const Study s = load_study(ccflutter::testing::repo_file("configs/baseline.yaml"),
                             {"wing.sweep=5"});
  CHECK_FALSE(s.is_study);
  REQUIRE(s.cases.size() == 1);
  CHECK(s.cases[0].id == "baseline");
  CHECK(s.name == "baseline");
  CHECK(s.cases[0].parameters.empty());
  CHECK(number_at(s.cases[0].tree, "wing.sweep") == 5);
  CHECK(s.input_files.size() == 1);
}

TEST_CASE("a study with one case is named by the study", "[study]") {
  const Study s = load_study(temp_study("my study", "set: {wing.chord: 4}\n"
                                                    "sweep: {product: {wing.sweep: [15]}}\n"));
  REQUIRE(s.cases.size() == 1);
  CHECK(s.cases[0].id == "my_study");
  REQUIRE(s.cases[0].parameters.size() == 1);
  CHECK(s.cases[0].parameters[0].second.text() == "15");
}

TEST_CASE("case ids are readable, HDF5-safe and unique", "[study]") {
  const std::regex allowed("[A-Za-z0-9_.=+-]+");
  for (const auto* f : {"sweep24.yaml", "free_free.yaml", "cantilever_blowing.yaml"}) {
    const auto ids = ids_of(load_study(study_file(f)));
    for (const auto& id : ids) CHECK(std::regex_match(id, allowed));
    CHECK(std::set<std::string>(ids.begin(), ids.end()).size() == ids.size());
  }
  SECTION("labels are sanitised, equal labels disambiguated in order") {
    const Study s = load_study(temp_study(
        "labels", "sweep:\n  zip: {wing.sweep: [0, 10, 20, 30], label: [high blowing, x, x, x_2]}\n"));
    CHECK(ids_of(s) == std::vector<std::string>{"high_blowing", "x", "x_3", "x_2"});
  }
  SECTION("keys whose last part is shared keep more of their path") {
    const Study s = load_study(
        temp_study("shared", "sweep:\n  product: {wing.cg_offset: [0, 0.1], "
                             "section.cg_offset: [0.2, 0.3], wing.chord: [1, 2]}\n"));
    CHECK(s.cases[0].id == "wing.cg_offset=0_section.cg_offset=0.2_chord=1");
  }
  SECTION("a key with a single value is a parameter but not part of the id") {
    const Study s = load_study(
        temp_study("single", "sweep:\n  product: {wing.chord: [4], wing.sweep: [0, 1.5e+1]}\n"));
    CHECK(ids_of(s) == std::vector<std::string>{"sweep=0", "sweep=15"});
    CHECK(s.cases[1].parameters.size() == 2);
  }
  SECTION("non-scalar values are named by position, null as null") {
    const Study s = load_study(temp_study(
        "maps", "sweep:\n  product: {tail: [null, {area: 9, arm: 30, lift_slope: 6}]}\n"));
    CHECK(ids_of(s) == std::vector<std::string>{"tail=null", "tail=v2"});
  }
  CHECK(unique_ids({"a", "a", "a_2", "a"}) == std::vector<std::string>{"a", "a_3", "a_2", "a_4"});
  CHECK(sanitize_id("x/y z:1") == "x_y_z_1");
  CHECK(sanitize_id("..") == "case..");
  CHECK(sanitize_id("") == "case");
}

TEST_CASE("zip lists of unequal length are an error naming every key and its length", "[study]") {
  const auto msg = input_error([] { load_study(study_file("zip_mismatch.yaml")); });
  CHECK_THAT(msg, Catch::Contains("zip_mismatch.yaml:5:5: sweep.zip: zip lists must have equal "
                                  "lengths: wing.sweep has 3, fuselage.pitch_inertia has 2, "
                                  "label has 3"));
}

TEST_CASE("a bad swept value is reported at its line in the study, naming the case", "[study]") {
  InputCache cache;
  const auto msg = input_error([&] { load_and_validate(study_file("bad_sweep.yaml"), {}, cache); });
  CHECK_THAT(msg, Catch::Contains("bad_sweep.yaml:7:25: wing.sweep: |sweep| must be < 80 deg, "
                                  "got 85 (cases sweep=85_structural_damping=0, "
                                  "sweep=85_structural_damping=0.01)"));
  CHECK(std::count(msg.begin(), msg.end(), '\n') == 0);  // one problem, reported once

  const auto single = temp_study("one_key", "set: {wing.elements: 6}\n"
                                            "sweep:\n  product:\n    wing.sweep: [0, 85]\n");
  const auto msg1 = input_error([&] { load_and_validate(single, {}, cache); });
  CHECK_THAT(msg1, Catch::Contains("one_key.yaml:6:21: wing.sweep: |sweep| must be < 80 deg, got "
                                   "85 (case sweep=85)"));
}

TEST_CASE("a problem shared by every case is reported once", "[study]") {
  InputCache cache;
  const auto msg = input_error(
      [&] { load_and_validate(study_file("free_free.yaml"), {"wing.chord=-1"}, cache); });
  CHECK_THAT(msg, Catch::Contains("wing.chord: must be > 0 (normal to the elastic axis), got -1 "
                                  "(all 9 cases)"));
  CHECK(std::count(msg.begin(), msg.end(), '\n') == 0);
}

TEST_CASE("unknown study keys are errors with did-you-mean", "[study]") {
  const auto msg = input_error([] { load_study(study_file("unknown_key.yaml")); });
  CHECK_THAT(msg, Catch::Contains("unknown_key.yaml:3:1: sweeep: unknown study key; did you mean "
                                  "'sweep'? allowed: study, description, base, set, sweep"));
  CHECK_THAT(msg, Catch::Contains("unknown_key.yaml:5:1: wing: unknown study key; 'wing' is a "
                                  "config key: in a study put it under set:"));
  const auto group = input_error([] {
    load_study(temp_study("g", "sweep:\n  prodct: {wing.sweep: [0]}\n  zip: {wing.chord: []}\n"));
  });
  CHECK_THAT(group, Catch::Contains("sweep.prodct: unknown sweep group; did you mean 'product'?"));
  CHECK_THAT(group, Catch::Contains("sweep.zip.wing.chord: an empty list gives no cases"));
}

TEST_CASE("malformed sweeps are located errors", "[study]") {
  const auto msg = input_error([] {
    load_study(temp_study("m", "sweep:\n  product:\n    wing.sweep: 5\n"
                               "    wing.chord: {start: 1, stop: 2, nmu: 3}\n"
                               "    label: [a]\n"));
  });
  CHECK_THAT(msg, Catch::Contains("m.yaml:5:17: sweep.product.wing.sweep: must be a list of "
                                  "values or a range {start, stop, num}, got a number"));
  CHECK_THAT(msg, Catch::Contains("sweep.product.wing.chord.nmu: unknown key; did you mean 'num'?"));
  CHECK_THAT(msg, Catch::Contains("sweep.product.label: label names zipped cases"));
  const auto twice = input_error([] {
    load_study(temp_study("t", "sweep: [{product: {wing.sweep: [0, 1]}}, "
                               "{zip: {wing.sweep: [2, 3]}}]\n"));
  });
  CHECK_THAT(twice, Catch::Contains("wing.sweep: is swept twice"));
}

TEST_CASE("more than kMaxCases cases is an input error before expansion", "[study]") {
  const auto msg = input_error([] {
    load_study(temp_study("huge", "sweep:\n  product:\n"
                                  "    wing.sweep: {start: 0, stop: 10, num: 1000}\n"
                                  "    wing.chord: {start: 1, stop: 2, num: 1000}\n"
                                  "    wing.semispan: {start: 1, stop: 2, num: 100000}\n"));
  });
  CHECK_THAT(msg, Catch::Contains("sweep: expands to 100000000000 cases, more than the limit of "
                                  "100000; split the study"));
  const auto num = input_error([] {
    load_study(temp_study("num", "sweep: {product: {wing.sweep: {start: 0, stop: 1, num: 1e+9}}}\n"));
  });
  CHECK_THAT(num, Catch::Contains("sweep.product.wing.sweep.num: must be a whole number from 1 to "
                                  "100000, got 1e+9"));
}

TEST_CASE("validate prints a per-study summary and names bad cases", "[study][cli]") {
  auto r = ccflutter::testing::run_cli("validate tests/data/studies/sweep24.yaml");
  CHECK(r.exit_code == 0);
  CHECK(r.out == "tests/data/studies/sweep24.yaml: 24 cases, valid\n");
  r = ccflutter::testing::run_cli("validate tests/data/studies/bad_sweep.yaml");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::StartsWith("tests/data/studies/bad_sweep.yaml:7:25: wing.sweep:"));
}
