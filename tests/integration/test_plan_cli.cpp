// Failures visible, early (docs/CONFIG.md "Checks before running"): validate and run --dry-run
// name every case that will fail and exit 2 before anything runs; run warns first and computes;
// run -q still prints one line per failed case with its reason.
#include <catch2/catch.hpp>

#include <filesystem>

#include "../test_support.hpp"

using ccflutter::testing::run_cli;
namespace fs = std::filesystem;

namespace {
int count(const std::string& text, const std::string& word) {
  int n = 0;
  for (std::size_t pos = 0; (pos = text.find(word, pos)) != std::string::npos; pos += word.size()) ++n;
  return n;
}
}  // namespace

TEST_CASE("validate of a sweep -45..45 deg from 60 ft/s names each failing case, exit 2",
          "[study][cli][plan]") {
  const auto r = run_cli("validate tests/data/plan/sweep_from_60.yaml");
  INFO(r.err);
  CHECK(r.exit_code == 2);
  CHECK(r.out.empty());
  CHECK(count(r.err, " will fail: ") == 4);
  CHECK(r.err.find("case sweep=-45 will fail") != std::string::npos);
  CHECK(r.err.find("case sweep=45 will fail") != std::string::npos);
  CHECK(r.err.find("case sweep=-30 will fail") != std::string::npos);
  CHECK(r.err.find("case sweep=30 will fail") != std::string::npos);
  CHECK(r.err.find("case sweep=0 ") == std::string::npos);
  CHECK(count(r.err, "first valid airspeed of the sweep: 80 ft/s") == 2);
  CHECK(count(r.err, "first valid airspeed of the sweep: 70 ft/s") == 2);
  CHECK(r.err.find("4 of 7 case(s) will fail") != std::string::npos);
}

TEST_CASE("run --dry-run lists the plan, then the failing cases, exit 2", "[study][cli][plan]") {
  const auto dir = ccflutter::testing::temp_dir("plan_dry");
  const auto r = run_cli("run tests/data/plan/sweep_from_60.yaml --dry-run --cache " +
                         (dir / "cache").string());
  INFO(r.err);
  CHECK(r.exit_code == 2);
  CHECK(r.out.find("7 cases: 7 to run, 0 cached") != std::string::npos);
  CHECK(count(r.err, " will fail: ") == 4);
  CHECK(!fs::exists(dir / "cache"));  // nothing ran, nothing was written
  fs::remove_all(dir);
}

TEST_CASE("run -q of a study with a failing case prints it and the other cases complete",
          "[study][cli][plan]") {
  const auto dir = ccflutter::testing::temp_dir("plan_quiet");
  const auto r = run_cli("run tests/data/runner/one_fails.yaml -q --no-cache -o " +
                         (dir / "out.h5").string(), 300);
  INFO(r.err);
  CHECK(r.exit_code == 1);
  // announced before the run ...
  CHECK(r.err.find("warning: ") != std::string::npos);
  CHECK(r.err.find("case v40 will fail") != std::string::npos);
  // ... and reported when it fails, with its id and reason, although -q
  CHECK(r.err.find("case 1 v40: failed") != std::string::npos);
  CHECK(r.err.find("below 0.05") != std::string::npos);
  CHECK(count(r.err, ": failed in ") == 1);
  CHECK(r.err.find("[") == std::string::npos);  // no progress line
  CHECK(fs::exists(dir / "out.h5"));
  fs::remove_all(dir);
}
