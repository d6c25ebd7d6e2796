// Bad input gives exit code 2 and a located message; valid input is silent on stderr.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "../test_support.hpp"

using ccflutter::testing::run_cli;

namespace fs = std::filesystem;

TEST_CASE("every invalid config exits 2 with its located message", "[study][cli]") {
  const fs::path dir = fs::path(CCFLUTTER_SOURCE_DIR) / "tests/data/invalid";
  int count = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    std::ifstream in(entry.path());
    std::string first;
    std::getline(in, first);
    REQUIRE(first.rfind("# expect: ", 0) == 0);
    const std::string expected = first.substr(10);
    const std::string rel = "tests/data/invalid/" + entry.path().filename().string();
    const auto r = run_cli("validate " + rel);
    INFO(rel << "\nstderr:\n" << r.err);
    CHECK(r.signal == 0);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(rel + ":" + expected) != std::string::npos);
    CHECK(r.out.empty());
    ++count;
  }
  CHECK(count >= 12);
}

TEST_CASE("a valid config validates silently on stderr", "[study][cli]") {
  for (const char* f : {"configs/baseline.yaml", "configs/goland.yaml", "configs/goland_us.yaml"}) {
    const auto r = run_cli(std::string("validate ") + f);
    INFO(f << ": " << r.err);
    CHECK(r.exit_code == 0);
    CHECK(r.err.empty());
  }
}

TEST_CASE("several problems in one file are all reported", "[study][cli]") {
  const auto dir = ccflutter::testing::temp_dir("multi");
  const auto file = dir / "multi.yaml";
  std::ofstream(file) << "units: US\nmodel: cantilever\nflight: {velocity: [100, 200]}\n"
                         "wing: {semispan: -1, chord: 0, mass_per_length: 1, inertia_per_length: 1,\n"
                         "       EI: 1, GJ: 1, elements: 4, airfoil: {lift_slope: 6}, colour: red}\n";
  const auto r = run_cli("validate '" + file.string() + "'");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("4:18: wing.semispan: must be > 0") != std::string::npos);
  CHECK(r.err.find("4:29: wing.chord: must be > 0") != std::string::npos);
  CHECK(r.err.find("wing.airfoil: missing aero_center") != std::string::npos);
  CHECK(r.err.find("5:61: wing.colour: unknown key") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("a missing file and a --set override are reported as input errors", "[study][cli]") {
  auto r = run_cli("validate no/such/file.yaml");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("no/such/file.yaml: cannot open") != std::string::npos);
  r = run_cli("validate configs/baseline.yaml --set wing.chord=-3");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("--set wing.chord=-3:1:1: wing.chord: must be > 0") != std::string::npos);
  r = run_cli("validate configs/baseline.yaml --set wing.chord");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("--set: 'wing.chord' must have the form key.path=value") != std::string::npos);
}

TEST_CASE("modes --json prints labels and frequencies of the baseline", "[structure][cli]") {
  const auto r = run_cli("modes configs/baseline.yaml --json --set model=cantilever");
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.empty());
  CHECK(r.out.find("\"label\": \"1B\"") != std::string::npos);
  CHECK(r.out.find("\"kind\": \"torsion\"") != std::string::npos);
  CHECK(r.out.find("\"frequency_hz\": 3.000") != std::string::npos);  // 1B = 3.0 Hz (MODEL §6)
}
