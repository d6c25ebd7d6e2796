// Sensitivities through the command line (docs/SENSITIVITIES.md): a case rerun from the cache
// reads back the sensitivities it was computed with (summary, summary --json and the outcome
// table equal the computed run's), and a row without a derivative is printed and stored as its
// status with no number.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "../test_support.hpp"
#include "ccflutter/io/result_file.hpp"

using ccflutter::testing::run_cli;
using ccflutter::testing::temp_dir;

namespace {

/// The summary without its first line (the file's creation time and command differ by run).
std::string without_header(const std::string& summary) { return summary.substr(summary.find('\n') + 1); }

}  // namespace

TEST_CASE("a case rerun from the cache reads back its sensitivities",
          "[integration][sensitivity][cache]") {
  const auto dir = temp_dir("sensitivity_cache");
  const std::string config = "configs/baseline_sensitivities.yaml";
  const std::string cache = (dir / "cache").string();
  const std::string computed = (dir / "computed.h5").string(), cached = (dir / "cached.h5").string();
  auto r = run_cli("run " + config + " -q --cache '" + cache + "' -o '" + computed + "'");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  r = run_cli("run " + config + " --cache '" + cache + "' -o '" + cached + "'");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.find("0 computed, 1 cached") != std::string::npos);

  // summary, summary --json and the sensitivities outcome table: identical.
  const auto text_a = run_cli("summary '" + computed + "'"), text_b = run_cli("summary '" + cached + "'");
  REQUIRE(text_a.exit_code == 0);
  CHECK(text_a.out.find("sensitivities (normalised") != std::string::npos);
  CHECK(without_header(text_a.out) == without_header(text_b.out));
  const auto json_a = nlohmann::json::parse(run_cli("summary --json '" + computed + "'").out);
  const auto json_b = nlohmann::json::parse(run_cli("summary --json '" + cached + "'").out);
  REQUIRE(json_a["cases"][0].contains("sensitivities"));
  CHECK(json_a["cases"][0]["sensitivities"].size() == 108);  // 18 event quantities x 6 parameters
  CHECK(json_a["cases"][0]["sensitivities"] == json_b["cases"][0]["sensitivities"]);
  const auto table_a = run_cli("table '" + computed + "' --table sensitivities --csv");
  const auto table_b = run_cli("table '" + cached + "' --table sensitivities --csv");
  REQUIRE(table_a.exit_code == 0);
  CHECK(table_a.out.size() > 1000);
  CHECK(table_a.out == table_b.out);

  // Every row of the baseline has its number (the interior 1T minimum's location too,
  // docs/SENSITIVITIES.md): finite exactly where the status carries one.
  const auto file = ccflutter::io::read_result_file(cached);
  REQUIRE(file.cases.size() == 1);
  for (const auto& s : file.cases[0].result.sensitivities) {
    INFO(s.parameter << " -> " << s.quantity << " (" << s.mode << "): " << s.status);
    CHECK((s.status == "ok" || s.status == "sweep_end" || s.status == "real_root"));
    CHECK(std::isfinite(s.derivative));
  }
}

TEST_CASE("rows without a derivative are NaN in HDF5, null in --json and '-' in the summary, also when cached",
          "[integration][sensitivity][cache]") {
  // The typical section with omega_h = omega_theta and the CG on the elastic axis: a repeated
  // structural frequency, so the modes of the perturbed structures cannot be formed and every
  // row of section.omega_h is `failed` (tests/stability/test_sensitivity.cpp, status failed).
  const auto dir = temp_dir("sensitivity_failed");
  const std::string config = (dir / "repeated.yaml").string();
  std::ofstream(config) << "units: SI\nmodel: section\n"
                           "flight: {density: 1.225, velocity: {start: 20, stop: 300, num: 57}}\n"
                           "section: {semichord: 1.0, elastic_axis: -0.2, cg_offset: 0.0, r2: 0.24,\n"
                           "          mass_ratio: 20, omega_h: 100, omega_theta: 100}\n"
                           "aero: {model: wagner}\n"
                           "analysis: {sensitivities: [section.omega_h]}\n";
  const std::string cache = (dir / "cache").string();
  const std::string computed = (dir / "computed.h5").string(), cached = (dir / "cached.h5").string();
  for (const auto& out : {computed, cached}) {
    const auto r = run_cli("run '" + config + "' -q --cache '" + cache + "' -o '" + out + "'");
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
  }
  const auto text_a = run_cli("summary '" + computed + "'"), text_b = run_cli("summary '" + cached + "'");
  REQUIRE(text_b.exit_code == 0);
  CHECK(without_header(text_a.out) == without_header(text_b.out));
  const std::regex failed(R"(least_damping_velocity +[0-9.]+ +section\.omega_h \[rad/s\] +- +- +failed)");
  CHECK(std::regex_search(text_b.out, failed));
  CHECK(text_b.out.find("nan ") == std::string::npos);
  const auto json = nlohmann::json::parse(run_cli("summary --json '" + cached + "'").out);
  const auto& rows = json["cases"][0]["sensitivities"];
  REQUIRE(rows.size() == 7);  // divergence onset, and 3 quantities of each of the two modes
  for (const auto& row : rows) {
    CHECK(row["status"] == "failed");
    CHECK(row["derivative"].is_null());
    CHECK(row["normalised"].is_null());
  }
  const auto file = ccflutter::io::read_result_file(cached);
  REQUIRE(file.cases.size() == 1);
  for (const auto& s : file.cases[0].result.sensitivities) {
    CHECK(s.status == "failed");
    CHECK(std::isnan(s.derivative));
    CHECK(std::isnan(s.normalised));
  }
}
