// Design-space answers through the CLI (issue 15): search studies against a dense scan and a
// closed form, refine studies, shards and merge, reruns from the cache, `ccflutter table`.
// The Hodges & Pierce typical section keeps the cases cheap (milliseconds).
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>

#include "../test_support.hpp"
#include "ccflutter/io/outcome_table.hpp"
#include "ccflutter/io/result_file.hpp"

using ccflutter::testing::run_cli;
using ccflutter::testing::temp_dir;
namespace fs = std::filesystem;
using namespace ccflutter;

namespace {

const std::string kSection = std::string(CCFLUTTER_SOURCE_DIR) + "/tests/data/configs/hodges_pierce.yaml";

std::string write(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path.string();
}

const io::OutcomeTable& table_of(const io::ResultFile& f, const std::string& name) {
  for (const auto& t : f.design_tables)
    if (t.name == name) return t;
  FAIL("no design table " << name);
  throw 0;
}

double number(const io::OutcomeTable& t, const std::string& column, std::size_t row) {
  const auto* c = t.find(column);
  REQUIRE(c);
  return c->numbers.at(row);
}

std::string text(const io::OutcomeTable& t, const std::string& column, std::size_t row) {
  const auto* c = t.find(column);
  REQUIRE(c);
  return c->texts.at(row);
}

/// "N cases: C computed, K cached, F failed" of a run's stderr.
std::smatch totals(const std::string& err) {
  static const std::regex line(R"((\d+) cases: (\d+) computed, (\d+) cached, (\d+) failed)");
  std::smatch m;
  REQUIRE(std::regex_search(err, m, line));
  return m;
}

/// The omega_theta at which the 1T flutter onset of the section equals `target`, by linear
/// interpolation of a dense scan (the cross-check of the search).
double dense_crossing(const fs::path& dir, double target) {
  const std::string study = write(dir / "dense.yaml", "study: dense\nbase: " + kSection + R"(
sweep:
  product: {section.omega_theta: {start: 60, stop: 140, num: 161}}
)");
  const std::string out = (dir / "dense.h5").string();
  const auto r = run_cli("run " + study + " -q --no-cache -o " + out);
  REQUIRE(r.exit_code == 0);
  const auto f = io::read_result_file(out);
  std::vector<double> x, y;
  for (const auto& c : f.cases) {
    x.push_back(std::stod(c.parameters.at(0).second));
    y.push_back(io::case_outcome(c, "flutter_onset_tas", "1T") - target);
  }
  for (std::size_t i = 0; i + 1 < x.size(); ++i)
    if ((y[i] < 0) != (y[i + 1] < 0)) return x[i] - y[i] * (x[i + 1] - x[i]) / (y[i + 1] - y[i]);
  FAIL("the dense scan does not cross the target");
  return 0;
}

}  // namespace

TEST_CASE("a search finds what a dense scan interpolates, caches every case, reruns nothing",
          "[design][search]") {
  const auto dir = temp_dir("design_search");
  const std::string study = write(dir / "search.yaml", "study: search\nbase: " + kSection + R"(
search:
  parameter: section.omega_theta
  range: [60, 140]
  outcome: flutter_onset
  mode: 1T
  target: 200
  tolerance: 1e-9
)");
  const std::string out = (dir / "out.h5").string(), cache = (dir / "cache").string();
  auto r = run_cli("run " + study + " -o " + out + " --cache " + cache);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto first = totals(r.err);
  const int evaluations = std::stoi(first[1]);
  CHECK(std::stoi(first[2]) == evaluations);  // all computed
  CHECK(evaluations <= 25);
  const auto f = io::read_result_file(out);
  CHECK(f.complete);
  CHECK(static_cast<int>(f.cases.size()) == evaluations);
  CHECK(f.swept_keys == std::vector<std::string>{"section.omega_theta"});
  const auto& s = table_of(f, "search");
  REQUIRE(s.rows() == 1);
  CHECK(text(s, "status", 0) == "found");
  const double critical = number(s, "critical_value", 0);
  CHECK(number(s, "outcome_at_critical", 0) == Approx(200).epsilon(1e-7));
  // the flutter speed is nearly linear in omega_theta: linear interpolation of 161 points agrees
  // to about 1e-6; the search converged to 1e-9
  CHECK(critical == Approx(dense_crossing(dir, 200)).epsilon(1e-5));
  // the case at the critical value is one of the file's cases
  const std::string at = text(s, "critical_case_id", 0);
  CHECK(std::any_of(f.cases.begin(), f.cases.end(), [&](const auto& c) { return c.id == at; }));

  r = run_cli("run " + study + " -o " + out + " --cache " + cache);
  REQUIRE(r.exit_code == 0);
  const auto again = totals(r.err);
  CHECK(again[2] == "0");  // computed
  CHECK(std::stoi(again[3]) == evaluations);
  CHECK(table_of(io::read_result_file(out), "search").find("critical_value")->numbers.at(0) ==
        critical);
  fs::remove_all(dir);
}

TEST_CASE("a search per combination, shards split the tasks and merge to the same file",
          "[design][search]") {
  const auto dir = temp_dir("design_shards");
  const std::string study = write(dir / "s.yaml", "study: s\nbase: " + kSection + R"(
sweep:
  product: {section.mass_ratio: [10, 20, 40]}
search:
  parameter: section.omega_theta
  range: [60, 140]
  scan: 5
  outcome: flutter_onset_eas
  mode: 1T
  target: 200
  tolerance: 1e-6
)");
  const std::string whole = (dir / "whole.h5").string();
  REQUIRE(run_cli("run " + study + " -q --no-cache -o " + whole).exit_code == 0);
  for (int k = 0; k < 2; ++k)
    REQUIRE(run_cli("run " + study + " -q --no-cache --shard " + std::to_string(k) + "/2 -o " +
                    (dir / ("part" + std::to_string(k) + ".h5")).string())
                .exit_code == 0);
  const auto part0 = io::read_result_file((dir / "part0.h5").string());
  CHECK_FALSE(part0.cases.empty());
  const std::string merged = (dir / "merged.h5").string();
  auto r = run_cli("merge " + merged + " " + (dir / "part1.h5").string() + " " +
                   (dir / "part0.h5").string());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto m = io::read_result_file(merged);
  CHECK(m.complete);
  for (const char* t : {"modes", "cases", "events", "search", "tasks"}) {
    const auto a = run_cli(std::string("table --csv --table ") + t + " " + whole);
    const auto b = run_cli(std::string("table --csv --table ") + t + " " + merged);
    INFO(t);
    REQUIRE(a.exit_code == 0);
    CHECK(a.out == b.out);
  }
  const auto f = io::read_result_file(whole);
  const auto& s = table_of(f, "search");
  REQUIRE(s.rows() == 3);
  for (std::size_t k = 0; k < 3; ++k) CHECK(text(s, "status", k) == "found");
  // case indices: task * max_evaluations + evaluation
  const int stride = std::stoi(s.attribute("max_evaluations"));
  for (const auto& c : f.cases) CHECK(c.index / stride == (c.id.find("mass_ratio=10_") == 0 ? 0
                                                          : c.id.find("mass_ratio=20_") == 0 ? 1
                                                                                              : 2));
  // a shard alone is incomplete after a merge of itself
  r = run_cli("merge " + (dir / "alone.h5").string() + " " + (dir / "part0.h5").string());
  REQUIRE(r.exit_code == 0);
  CHECK_FALSE(io::read_result_file((dir / "alone.h5").string()).complete);
  fs::remove_all(dir);
}

TEST_CASE("search outcomes: not bracketed with the range seen, beyond the airspeed range",
          "[design][search]") {
  const auto dir = temp_dir("design_nb");
  const std::string study = write(dir / "nb.yaml", "study: nb\nbase: " + kSection + R"(
search: {parameter: section.omega_theta, range: [60, 140], scan: 4,
         outcome: required_structural_damping, mode: 1T, target: 5}
)");
  const std::string out = (dir / "out.h5").string();
  REQUIRE(run_cli("run " + study + " -q --no-cache -o " + out).exit_code == 0);
  const auto f = io::read_result_file(out);
  const auto& s = table_of(f, "search");
  REQUIRE(s.rows() == 1);
  CHECK(text(s, "status", 0) == "not_bracketed");
  CHECK(std::isnan(number(s, "critical_value", 0)));
  CHECK(number(s, "outcome_min", 0) < number(s, "outcome_max", 0));
  CHECK(number(s, "outcome_max", 0) < 5);
  CHECK(number(s, "evaluations", 0) == 4);
  // An onset that leaves the airspeeds (20-300 m/s) before it reaches 1000 m/s: the bracket
  // closes on where it leaves, and says so.
  const std::string beyond = write(dir / "beyond.yaml", "study: beyond\nbase: " + kSection + R"(
search: {parameter: section.omega_theta, range: [60, 160], scan: 4, outcome: flutter_onset,
         mode: 1T, target: 1000, absolute_tolerance: 0.01}
)");
  REQUIRE(run_cli("run " + beyond + " -q --no-cache -o " + out).exit_code == 0);
  const auto beyond_file = io::read_result_file(out);
  const auto& b = table_of(beyond_file, "search");
  REQUIRE(b.rows() == 1);
  CHECK(text(b, "status", 0) == "beyond_airspeed_range");
  CHECK(number(b, "bracket_high", 0) - number(b, "bracket_low", 0) <= 0.01);
  CHECK(number(b, "outcome_low", 0) <= 300);
  CHECK(std::isnan(number(b, "outcome_high", 0)));  // no onset up to 300 m/s
  // --dry-run shows the scan of the first round
  const auto r = run_cli("run " + study + " --dry-run --no-cache -o " + out);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("4 cases: 4 to run, 0 cached"));
  CHECK_THAT(r.out, Catch::Contains("the first round of a search/refine study"));
  fs::remove_all(dir);
}

TEST_CASE("refine locates where a divergence leaves the airspeed range (closed form)",
          "[design][refine]") {
  // The section's torsional divergence speed is proportional to omega_theta (a static
  // instability: only the torsion stiffness counts), U_D = 2.8284 omega_theta here, and the
  // airspeeds end at 300: the 1B divergence onset leaves the range at omega_theta = 300/2.8284.
  const auto dir = temp_dir("design_refine");
  const std::string single = (dir / "one.h5").string();
  REQUIRE(run_cli("run " + kSection + " -q --no-cache -o " + single).exit_code == 0);
  const auto one = io::read_result_file(single);
  const double ud = io::case_outcome(one.cases.at(0), "divergence_onset_tas", "1B");
  REQUIRE(std::isfinite(ud));
  const double expected = 300.0 / (ud / 100.0);  // omega_theta = 100 in the config
  const std::string study = write(dir / "r.yaml", "study: r\nbase: " + kSection + R"(
sweep:
  product: {section.omega_theta: [90, 100, 110, 120]}
refine: {parameter: section.omega_theta, absolute_tolerance: 0.01}
)");
  const std::string out = (dir / "out.h5").string();
  auto r = run_cli("run " + study + " -q --no-cache -o " + out);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto f = io::read_result_file(out);
  const auto& t = table_of(f, "refine");
  bool found = false;
  for (std::size_t k = 0; k < t.rows(); ++k) {
    if (text(t, "change", k) != "-1B:divergence_onset") continue;
    found = true;
    CHECK(text(t, "status", k) == "located");
    CHECK(number(t, "width", k) <= 0.01);
    CHECK(number(t, "low", k) <= expected * (1 + 1e-6));
    CHECK(number(t, "high", k) >= expected * (1 - 1e-6));
  }
  CHECK(found);
  // the sweep's own cases keep indices 0..3; refinements come after
  for (const auto& c : f.cases)
    if (c.id.rfind("omega_theta=", 0) == 0 && c.index < 4) CHECK(c.parameters.size() == 1);
  CHECK(f.cases.size() > 4);
  fs::remove_all(dir);
}

TEST_CASE("ccflutter table: text, CSV, JSON, bad options exit 2 and say why", "[design][table]") {
  const auto dir = temp_dir("design_table");
  const std::string out = (dir / "hp.h5").string();
  REQUIRE(run_cli("run " + kSection + " -q --no-cache -o " + out).exit_code == 0);
  auto r = run_cli("table " + out);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("flutter_onset_eas"));
  CHECK_THAT(r.out, Catch::Contains("[m/s]"));
  r = run_cli("table " + out + " --csv --mode 1T");
  REQUIRE(r.exit_code == 0);
  CHECK(std::count(r.out.begin(), r.out.end(), '\n') == 2);
  r = run_cli("table " + out + " --json --table cases");
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("\"schema\": \"ccflutter-outcomes\""));
  r = run_cli("table " + out + " --where \"flutter_onset_tas >< 3\"");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("--where: at character 20"));
  r = run_cli("table " + out + " --table nothing");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("it has: modes, cases, events"));
  r = run_cli("table " + out + " --mode 9Z");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("no mode '9Z'"));
  r = run_cli("table " + out + " --columns case_id,nope");
  CHECK(r.exit_code == 2);
  r = run_cli("table " + (dir / "missing.h5").string());
  CHECK(r.exit_code == 2);
  r = run_cli("table " + out + " --csv --json");
  CHECK(r.exit_code == 2);
  fs::remove_all(dir);
}

TEST_CASE("the Goland envelope's sea-level point is the single case's flutter speed",
          "[design][envelope]") {
  const auto dir = temp_dir("design_envelope");
  const std::string single = (dir / "goland.h5").string(), env = (dir / "env.h5").string();
  REQUIRE(run_cli("run configs/goland.yaml -q --no-cache -o " + single).exit_code == 0);
  const std::string study = write(dir / "env.yaml", "study: env\nbase: " + std::string(CCFLUTTER_SOURCE_DIR) +
                                                        "/configs/goland.yaml" + R"(
set: {flight.density: null, flight.velocity: {start: 100, stop: 280, num: 181}}
sweep:
  product: {flight.altitude: [0, 10000]}
)");
  REQUIRE(run_cli("run " + study + " -q --no-cache -o " + env).exit_code == 0);
  const auto one = io::read_result_file(single);
  const auto f = io::read_result_file(env);
  const double v1 = io::case_outcome(one.cases.at(0), "first_flutter_tas", "");
  REQUIRE(f.cases.size() == 2);
  const double v0 = io::case_outcome(f.cases[0], "first_flutter_tas", "");
  // ISA sea level is 1.2249991 kg/m^3, the config's 1.225: 7e-7 apart in density
  CHECK(v0 == Approx(v1).epsilon(1e-7));
  CHECK(io::case_outcome(f.cases[0], "first_flutter_eas", "") == v0);  // EAS = TAS at ISA 0
  const double tas = io::case_outcome(f.cases[1], "first_flutter_tas", "");
  const double eas = io::case_outcome(f.cases[1], "first_flutter_eas", "");
  CHECK(tas > v0);  // thinner air: a higher true airspeed ...
  CHECK(eas < v0);  // ... and, for the Goland wing, a lower equivalent one
  CHECK(eas == Approx(tas * std::sqrt(f.cases[1].conditions.density / f.cases[0].conditions.density)));
  fs::remove_all(dir);
}
