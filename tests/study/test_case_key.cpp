// Case keys (DESIGN.md §4): equal for equivalent inputs however they are written, changed for
// exactly the cases whose physics changed, and tied to airfoil table content, not file names.

#include <catch2/catch.hpp>

#include <filesystem>
#include <regex>
#include <set>

#include "../test_support.hpp"
#include "ccflutter/core/version.hpp"
#include "ccflutter/study/case_key.hpp"
#include "ccflutter/study/study.hpp"
#include "study_test_support.hpp"

using namespace ccflutter;
using namespace ccflutter::study;
using ccflutter::testing::repo_file;
using ccflutter::testing::slurp;
using ccflutter::testing::study_file;
using ccflutter::testing::write_file;

namespace fs = std::filesystem;

namespace {

std::vector<std::string> keys_of(const std::string& path,
                                 const std::vector<std::string>& sets = {}) {
  InputCache cache;
  std::vector<std::string> keys;
  for (const auto& c : load_study(path, sets).cases) keys.push_back(case_key(c.tree, cache));
  return keys;
}

const std::string kBaseline = CCFLUTTER_SOURCE_DIR "/configs/baseline.yaml";

std::string block_study(const std::string& sweeps, const std::string& extra_set = "") {
  return "study: equivalent\nbase: " + kBaseline +
         "\nset:\n  wing.elements: 6\n  analysis.elastic_modes: 2\n  wing.chord: 3.0\n" +
         extra_set + "sweep:\n  product:\n    wing.sweep: [" + sweeps +
         "]\n    wing.structural_damping: [0, 0.02]\n";
}

}  // namespace

TEST_CASE("a case key is a SHA-256 hex digest", "[study]") {
  const auto keys = keys_of(repo_file("configs/baseline.yaml"));
  REQUIRE(keys.size() == 1);
  CHECK(std::regex_match(keys[0], std::regex("[0-9a-f]{64}")));
}

TEST_CASE("the key is made with this build's numerics hash", "[study]") {
  // The numerics hash itself and the effect of a changed numerics source: test_numerics_hash.cpp.
  CHECK(std::regex_match(std::string(numerics_hash()), std::regex("[0-9a-f]{64}")));
  InputCache cache;
  for (const auto& c : load_study(study_file("sweep24.yaml")).cases) {
    CHECK(case_key(c.tree, cache) == case_key(c.tree, cache, numerics_hash()));
    CHECK(case_key(c.tree, cache) != case_key(c.tree, cache, std::string(64, '0')));
  }
}

TEST_CASE("equivalent study files give the same keys", "[study]") {
  // key order, 3 vs 3.0, 30 vs 3e+1, flow vs block style, list vs map sweep, same values via
  // the base (wing.chord: 3) or via set, different study names
  const auto block = keys_of(study_file("equiv_block.yaml"));
  const auto flow = keys_of(study_file("equiv_flow.yaml"));
  REQUIRE(block.size() == 4);
  CHECK(block == flow);
  CHECK(std::set<std::string>(block.begin(), block.end()).size() == 4);
  // a study that changes nothing has the key of its base config
  const auto dir = ccflutter::testing::temp_dir("key_same");
  const auto plain = write_file(dir / "plain.yaml", "study: plain\nbase: " + kBaseline +
                                                        "\nset: {wing.chord: 3, description: other}\n");
  CHECK(keys_of(plain) == keys_of(kBaseline));
  fs::remove_all(dir);
}

TEST_CASE("changing one swept value changes the keys of exactly its cases", "[study]") {
  const auto dir = ccflutter::testing::temp_dir("key_change");
  const auto before = keys_of(write_file(dir / "a.yaml", block_study("0, 30")));
  const auto after = keys_of(write_file(dir / "b.yaml", block_study("0, 35")));
  REQUIRE(before.size() == 4);
  REQUIRE(after.size() == 4);
  CHECK(after[0] == before[0]);  // sweep=0 cases unchanged
  CHECK(after[1] == before[1]);
  CHECK(after[2] != before[2]);  // sweep=35
  CHECK(after[3] != before[3]);
  // a change outside the sweep changes every case
  const auto all = keys_of(write_file(dir / "c.yaml", block_study("0, 30", "  wing.semispan: 29\n")));
  for (std::size_t i = 0; i < 4; ++i) CHECK(all[i] != before[i]);
  // so does --set; a description does not
  const auto set = keys_of(dir / "a.yaml", {"flight.alpha=4.0"});
  CHECK(set == before);
  CHECK(keys_of(dir / "a.yaml", {"description=anything"}) == before);
  CHECK(keys_of(dir / "a.yaml", {"flight.altitude=1000"})[0] != before[0]);
  fs::remove_all(dir);
}

TEST_CASE("airfoil tables enter the key by content, not by name", "[study]") {
  const auto dir = ccflutter::testing::temp_dir("key_table");
  const std::string table = slurp(repo_file("configs/airfoils/cc17_representative.yaml"));
  const std::string config = slurp(kBaseline);
  const auto original = keys_of(kBaseline);

  // the same config and table in another folder
  const auto moved = write_file(dir / "cfg/baseline.yaml", config);
  write_file(dir / "cfg/airfoils/cc17_representative.yaml", table);
  CHECK(keys_of(moved) == original);

  // the table copied under another name
  write_file(dir / "tables/renamed.yaml", table);
  CHECK(keys_of(moved, {"wing.airfoil.file=" + (dir / "tables/renamed.yaml").string()}) == original);
  const auto renamed = write_file(dir / "cfg/renamed.yaml",
                                  "base: baseline.yaml\nwing: {airfoil: {file: ../tables/renamed.yaml}}\n");
  CHECK(keys_of(renamed) == original);

  // the table edited: one slope changed
  std::string edited = table;
  const auto at = edited.find("5.728285");
  REQUIRE(at != std::string::npos);
  edited.replace(at, 8, "5.728286");
  write_file(dir / "cfg/airfoils/cc17_representative.yaml", edited);
  CHECK(keys_of(moved) != original);
  CHECK(keys_of(renamed) == original);  // still points at the unedited copy
  fs::remove_all(dir);
}

TEST_CASE("physical_config drops the description and names tables by hash", "[study]") {
  InputCache cache;
  const Value tree = load_study(kBaseline).cases[0].tree;
  const Value p = physical_config(tree, cache);
  CHECK(find_path(p, "description") == nullptr);
  const std::string hash = cache.content_hash(repo_file("configs/airfoils/cc17_representative.yaml"));
  CHECK(find_path(p, "wing.airfoil.file")->text() == "sha256:" + hash);
  CHECK(find_path(tree, "wing.airfoil.file")->text() == "airfoils/cc17_representative.yaml");
  // a missing table is an input error, not a key
  Value broken = tree;
  set_path(broken, "wing.airfoil.file", Value::scalar("no/such/table.yaml"));
  CHECK_THROWS_AS(case_key(broken, cache), InputError);
}
