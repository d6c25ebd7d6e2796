// Sensitivities through the command line (docs/SENSITIVITIES.md): a case rerun from the cache
// reads back the sensitivities it was computed with (summary, summary --json and the outcome
// table equal the computed run's), and a row without a derivative is printed and stored as its
// status with no number.
#include <catch2/catch.hpp>

#include <cmath>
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

TEST_CASE("a case rerun from the cache reads back its sensitivities, rows without a derivative show no number",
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

  // Stored: NaN with its status in HDF5, null in --json, "-" in the text, for every status that
  // has no number (the interior 1T minimum's location: ill_conditioned, docs/SENSITIVITIES.md).
  const auto file = ccflutter::io::read_result_file(cached);
  REQUIRE(file.cases.size() == 1);
  int without = 0;
  for (const auto& s : file.cases[0].result.sensitivities) {
    INFO(s.parameter << " -> " << s.quantity << " (" << s.mode << "): " << s.status);
    const bool number = s.status == "ok" || s.status == "sweep_end" || s.status == "real_root";
    CHECK(std::isfinite(s.derivative) == number);
    if (!number) ++without;
  }
  CHECK(without > 0);
  for (const auto& row : json_b["cases"][0]["sensitivities"])
    if (row["status"] == "ill_conditioned") CHECK(row["derivative"].is_null());
  const std::regex ill(R"(least_damping_velocity +[0-9.]+ +\S+ \[[^\]]*\] +- +- +ill_conditioned)");
  CHECK(std::regex_search(text_b.out, ill));
  CHECK(text_b.out.find("nan ") == std::string::npos);
}
