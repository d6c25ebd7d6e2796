// Per-case provenance (docs/DESIGN.md §5): every case records the build that computed it; a case
// read from the cache keeps its entry's commit and version, and `summary` (text and --json) names
// that build where it is not the file's.
#include <catch2/catch.hpp>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "../study/study_test_support.hpp"
#include "../test_support.hpp"
#include "ccflutter/core/version.hpp"
#include "ccflutter/io/result_file.hpp"
#include "ccflutter/study/runner.hpp"

using ccflutter::testing::run_cli;
namespace fs = std::filesystem;
namespace io = ccflutter::io;

TEST_CASE("a cached case keeps the commit that computed it and summary shows it", "[io][cache][provenance]") {
  const auto dir = ccflutter::testing::temp_dir("provenance");
  const std::string study = ccflutter::testing::write_file(
      dir / "two.yaml",
      "study: two_cases\nbase: " CCFLUTTER_SOURCE_DIR "/configs/baseline.yaml\n"
      "set: {model: cantilever, wing.elements: 4, analysis.elastic_modes: 2,\n"
      "      flight.velocity: {start: 100, stop: 300, num: 3}}\n"
      "sweep: {product: {wing.sweep: [0, 20]}}\n");
  const std::string cache = (dir / "cache").string();
  auto r = run_cli("run '" + study + "' -q --cache '" + cache + "' -o '" + (dir / "a.h5").string() + "'");
  REQUIRE(r.exit_code == 0);
  const auto first = io::read_result_file((dir / "a.h5").string());
  REQUIRE(first.cases.size() == 2);
  for (const auto& c : first.cases) {
    CHECK(c.git_commit == ccflutter::git_commit());  // computed now: this build
    CHECK(c.software_version == ccflutter::software_version());
  }

  // The entry of case sweep=20 as an older build would have written it (same key: same numerics).
  const std::string old_commit = "0123456789abcdef0123456789abcdef01234567";
  const std::string entry_path = ccflutter::study::cache_entry_path(cache, first.cases[1].key);
  io::ResultCase entry = io::read_case_entry(entry_path);
  CHECK(entry.git_commit == ccflutter::git_commit());
  entry.git_commit = old_commit;
  entry.software_version = "0.0.9";
  io::write_case_entry(entry_path, entry);
  // What that older build left has no study result stored by this one (result_store.hpp).
  fs::remove_all(dir / "cache" / "studies");

  r = run_cli("run '" + study + "' -q --cache '" + cache + "' -o '" + (dir / "b.h5").string() + "'");
  REQUIRE(r.exit_code == 0);
  const auto second = io::read_result_file((dir / "b.h5").string());
  REQUIRE(second.cases.size() == 2);
  CHECK(second.git_commit == ccflutter::git_commit());  // the file: this build
  CHECK(second.cases[0].git_commit == ccflutter::git_commit());
  CHECK(second.cases[1].git_commit == old_commit);  // the cached case: its own
  CHECK(second.cases[1].software_version == "0.0.9");

  const auto text = run_cli("summary '" + (dir / "b.h5").string() + "'");
  CHECK(text.exit_code == 0);
  CHECK(text.out.find("computed by ccflutter 0.0.9 (" + old_commit + ")") != std::string::npos);
  const auto at = text.out.find("'sweep=0'");
  REQUIRE(at != std::string::npos);
  CHECK(text.out.find("computed by", at) > text.out.find("'sweep=20'"));  // only the cached case

  const auto json = nlohmann::json::parse(run_cli("summary --json '" + (dir / "b.h5").string() + "'").out);
  CHECK(!json["cases"][0].contains("computed_by"));
  CHECK(json["cases"][1]["computed_by"]["git_commit"] == old_commit);
  CHECK(json["cases"][1]["computed_by"]["software_version"] == "0.0.9");
  fs::remove_all(dir);
}
