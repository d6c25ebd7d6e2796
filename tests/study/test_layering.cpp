// Layering of configs (DESIGN.md §4): deep merge of bases, `set:` semantics, base chains
// relative to their own folders, and cycles.

#include <catch2/catch.hpp>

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
Value yaml(const std::string& text, const std::string& origin = "test.yaml") {
  return parse_yaml(text, origin);
}
}  // namespace

TEST_CASE("merge_layer: maps merge recursively, lists and scalars replace, null removes",
          "[study]") {
  Value base = yaml("wing: {chord: 3, sweep: 0, blowing: {schedule: none}}\n"
                    "flight: {velocity: [1, 2, 3]}\ntail: {area: 18}\nunits: US\n",
                    "base.yaml");
  merge_layer(base, yaml("wing: {chord: 4, blowing: {cmu: 0.1}}\nflight: {velocity: [5]}\n"
                         "tail: null\nunits: SI\nfuselage: {mass: 1, inertia: null}\n",
                         "over.yaml"));
  CHECK(canonical(base) == canonical(yaml(
                               "wing: {chord: 4, sweep: 0, blowing: {schedule: none, cmu: 0.1}}\n"
                               "flight: {velocity: [5]}\nunits: SI\nfuselage: {mass: 1}\n")));
  // the merged values keep the location of the layer that wrote them
  CHECK(find_path(base, "wing.chord")->location().file_name() == "over.yaml");
  CHECK(find_path(base, "wing.sweep")->location().file_name() == "base.yaml");
  // a list is replaced by a map and vice versa
  merge_layer(base, yaml("flight: {velocity: {start: 1, stop: 2, num: 3}}\n"));
  CHECK(canonical(*find_path(base, "flight.velocity")) == R"({"num":3,"start":1,"stop":2})");
}

TEST_CASE("apply_set_map: dotted keys, nested maps as dotted paths, null removes", "[study]") {
  Value tree = yaml("wing: {chord: 3, blowing: {schedule: constant_cmu, cmu: 0.1}}\ntail: {area: 1}\n");
  apply_set_map(tree, yaml("wing.chord: 4\nwing: {blowing: {cmu: 0.2}, sweep: 30}\ntail: null\n"
                           "analysis.elastic_modes: 2\naero: {}\nwing.blowing.schedule: null\n"));
  CHECK(canonical(tree) ==
        canonical(yaml("wing: {chord: 4, blowing: {cmu: 0.2}, sweep: 30}\n"
                       "analysis: {elastic_modes: 2}\naero: {}\n")));
  // a set value keeps the location where the study wrote it
  CHECK(find_path(tree, "wing.sweep")->location().line == 2);
}

TEST_CASE("base chains resolve relative to each file's own folder", "[study]") {
  const Study s = load_study(study_file("chain/top.yaml"));
  REQUIRE(s.cases.size() == 1);
  CHECK(s.cases[0].id == "chain");
  const Value& t = s.cases[0].tree;
  CHECK(find_path(t, "wing.chord")->text() == "4");             // sub/mid.yaml
  CHECK(find_path(t, "wing.elements")->text() == "6");          // sub/low.yaml
  CHECK(find_path(t, "wing.semispan")->text() == "25");         // top set
  CHECK(find_path(t, "wing.EI")->text() == "1.494e+7");         // baseline
  CHECK(find_path(t, "tail") == nullptr);                       // removed by mid
  CHECK(find_path(t, "fuselage.mass")->text() == "400");        // extra, the second base
  CHECK(find_path(t, "fuselage.pitch_inertia")->text() == "34237");
  CHECK(canonical(*find_path(t, "flight.velocity")) == "[100,200,300]");
  CHECK(find_path(t, "wing.blowing.schedule")->text() == "constant_cmu");
  CHECK_THAT(find_path(t, "wing.chord")->location().file_name(), Catch::EndsWith("chain/sub/mid.yaml"));
  CHECK_THAT(find_path(t, "wing.airfoil.file")->location().file_name(),
             Catch::EndsWith("chain/sub/low.yaml"));
  CHECK(s.input_files.size() == 5);  // top, mid, low, baseline, extra
  CHECK_THAT(s.input_files[3], Catch::EndsWith("configs/baseline.yaml"));
  InputCache cache;
  const auto loaded = load_and_validate(study_file("chain/top.yaml"), {}, cache);
  REQUIRE(loaded.configs.size() == 1);
  CHECK(loaded.configs[0].definition.wing.chord == 4.0);
  CHECK(loaded.configs[0].referenced_files.size() == 1);  // the table, found from sub/
}

TEST_CASE("a study-less config may have its own base", "[study]") {
  const auto dir = ccflutter::testing::temp_dir("cfgbase");
  write_file(dir / "configs/wide.yaml",
             "base: " CCFLUTTER_SOURCE_DIR "/configs/baseline.yaml\nwing: {chord: 5}\n");
  const auto top = write_file(dir / "wider.yaml", "base: configs/wide.yaml\nwing: {semispan: 20}\n");
  const Study s = load_study(top);
  CHECK_FALSE(s.is_study);
  REQUIRE(s.cases.size() == 1);
  CHECK(s.cases[0].id == "wider");
  CHECK(find_path(s.cases[0].tree, "base") == nullptr);
  CHECK(find_path(s.cases[0].tree, "wing.chord")->text() == "5");
  CHECK(find_path(s.cases[0].tree, "wing.semispan")->text() == "20");
  InputCache cache;
  CHECK_NOTHROW(load_and_validate(top, {}, cache));
  std::filesystem::remove_all(dir);
}

TEST_CASE("base cycles are errors naming the chain", "[study]") {
  const auto msg = input_error([] { load_study(study_file("cycle_study.yaml")); });
  CHECK_THAT(msg, Catch::Contains("cycle_b.yaml:1:7: base: cycle of base files: "));
  CHECK_THAT(msg, Catch::Matches(".*/cycle_a\\.yaml -> .*/cycle_b\\.yaml -> .*/cycle_a\\.yaml"));
  const auto dir = ccflutter::testing::temp_dir("selfcycle");
  const auto self = write_file(dir / "self.yaml", "study: self\nbase: [./self.yaml]\n");
  CHECK_THAT(input_error([&] { load_study(self); }),
             Catch::Contains("self.yaml:2:8: base: cycle of base files: "));
  std::filesystem::remove_all(dir);
}

TEST_CASE("a diamond of bases is not a cycle, a later base wins with its whole chain", "[study]") {
  const auto dir = ccflutter::testing::temp_dir("diamond");
  write_file(dir / "d.yaml", "base: " CCFLUTTER_SOURCE_DIR "/configs/baseline.yaml\n");
  write_file(dir / "b.yaml", "base: d.yaml\nwing: {chord: 4}\n");
  write_file(dir / "c.yaml", "base: d.yaml\nwing: {sweep: 10}\n");
  const auto a = write_file(dir / "a.yaml", "study: a\nbase: [b.yaml, c.yaml]\n");
  const Study s = load_study(a);
  // c.yaml, merged after b.yaml, brings d.yaml's chord back: bases are merged resolved
  CHECK(find_path(s.cases[0].tree, "wing.chord")->text() == "3");
  CHECK(find_path(s.cases[0].tree, "wing.sweep")->text() == "10");
  CHECK(s.input_files.size() == 5);  // a, b, d, baseline, c: each file once
  std::filesystem::remove_all(dir);
}

TEST_CASE("a missing base, a sweeping base and a bad base value are located errors", "[study]") {
  const auto dir = ccflutter::testing::temp_dir("badbase");
  write_file(dir / "sweeping.yaml",
             "study: s\nbase: " CCFLUTTER_SOURCE_DIR "/configs/baseline.yaml\n"
             "sweep: {product: {wing.sweep: [0, 1]}}\n");
  const auto top = write_file(dir / "top.yaml",
                              "study: top\nbase: [nope.yaml, sweeping.yaml, {a: 1}]\nset: [1]\n");
  const auto msg = input_error([&] { load_study(top); });
  CHECK_THAT(msg, Catch::Contains("top.yaml:2:8: base: base file 'nope.yaml' not found"));
  CHECK_THAT(msg, Catch::Contains("sweeping.yaml:3:8: sweep: a study used as a base gives one "
                                  "config and cannot sweep"));
  CHECK_THAT(msg, Catch::Contains("top.yaml:2:34: base[2]: must be a file path"));
  CHECK_THAT(msg, Catch::Contains("top.yaml:3:6: set: must be a map of key.path: value, got a list"));
  std::filesystem::remove_all(dir);
}
