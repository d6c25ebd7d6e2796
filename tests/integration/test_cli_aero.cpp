// The module-check drivers `ccflutter aero` and `ccflutter airfoil`: MODEL.md §3 reference
// values through the command line, steady limits, and their input errors (exit 2, one line).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "../test_support.hpp"
#include "ccflutter/core/units.hpp"

using ccflutter::testing::run_cli;
using nlohmann::json;

namespace fs = std::filesystem;

namespace {

using ccflutter::units::kPi;
const std::string kTable = "configs/airfoils/cc17_representative.yaml";

/// MODEL §3 values are printed to 5 decimals: relative 1e-4, or their rounding for tiny values.
Approx ref(double v) { return Approx(v).epsilon(1e-4).margin(5e-6); }

json run_json(const std::string& args) {
  const auto r = run_cli(args);
  INFO("ccflutter " << args << "\nstderr:\n" << r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.empty());
  return json::parse(r.out);
}

/// Exit 2 with exactly one line on stderr, nothing on stdout.
std::string run_error(const std::string& args) {
  const auto r = run_cli(args);
  INFO("ccflutter " << args << "\nstdout:\n" << r.out << "\nstderr:\n" << r.err);
  CHECK(r.signal == 0);
  CHECK(r.exit_code == 2);
  CHECK(r.out.empty());
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  return r.err;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::string lift_slope_arg() { return fmt::format("{:.17g}", 2.0 * kPi / std::sqrt(0.91)); }

}  // namespace

TEST_CASE("aero: leishman reproduces the MODEL.md reference values", "[aero][cli]") {
  const json out =
      run_json("aero --model leishman --mach 0.3 --lift-slope " + lift_slope_arg() +
               " --aero-center 0.25 --k 0.05,0.1,0.5,1.0 --step 0,0.5,2,10 --json");
  std::set<std::string> keys;
  for (const auto& item : out.items()) keys.insert(item.key());
  CHECK(keys == std::set<std::string>{"model", "mach", "lift_slope", "moment_slope", "responses",
                                      "steps"});
  CHECK(out["model"] == "leishman");
  CHECK(out["mach"].get<double>() == 0.3);
  CHECK(out["lift_slope"].get<double>() == Approx(2.0 * kPi / std::sqrt(0.91)).epsilon(1e-15));
  CHECK(out["moment_slope"].get<double>() == 0.0);

  struct Row {
    double k, cla_re, cla_im, clq_re, clq_im, cma_re, cma_im, cmq_re, cmq_im;
  };
  const Row table[] = {
      {0.05, 6.29201, -0.65258, 3.14042, -0.46419, -0.00054, -0.04642, -0.41202, -0.02354},
      {0.1, 5.71574, -0.89567, 2.83565, -0.72231, -0.00217, -0.09281, -0.41308, -0.04705},
      {0.5, 3.94622, 1.56033, 1.48998, -0.40821, -0.05369, -0.45834, -0.44645, -0.23029},
      {1.0, 5.61511, 4.32236, 1.44130, 0.49745, -0.20736, -0.88258, -0.54233, -0.43193},
  };
  const json& responses = out["responses"];
  REQUIRE(responses.size() == 4);
  for (std::size_t i = 0; i < 4; ++i) {
    const Row& e = table[i];
    const json& r = responses[i];
    INFO("k = " << e.k);
    CHECK(r.size() == 5);
    CHECK(r["k"].get<double>() == e.k);
    CHECK(r["CL_alpha"]["re"].get<double>() == ref(e.cla_re));
    CHECK(r["CL_alpha"]["im"].get<double>() == ref(e.cla_im));
    CHECK(r["CL_q"]["re"].get<double>() == ref(e.clq_re));
    CHECK(r["CL_q"]["im"].get<double>() == ref(e.clq_im));
    CHECK(r["CM_alpha"]["re"].get<double>() == ref(e.cma_re));
    CHECK(r["CM_alpha"]["im"].get<double>() == ref(e.cma_im));
    CHECK(r["CM_q"]["re"].get<double>() == ref(e.cmq_re));
    CHECK(r["CM_q"]["im"].get<double>() == ref(e.cmq_im));
  }

  // Indicial responses: C_L/alpha at s = 0, 0.5, 2, 10 and C_M/q at s = 0, 0.5, 2;
  // piston theory at s = 0: C_L = 4 alpha/M + q/M, C_M = -alpha/M - 7 q/(12 M).
  const json& steps = out["steps"];
  REQUIRE(steps.size() == 4);
  const double s_values[] = {0.0, 0.5, 2.0, 10.0};
  const double cl_alpha[] = {13.33333, 7.89075, 4.18971, 5.99680};
  for (std::size_t i = 0; i < 4; ++i) {
    INFO("s = " << s_values[i]);
    CHECK(steps[i].size() == 5);
    CHECK(steps[i]["s"].get<double>() == s_values[i]);
    CHECK(steps[i]["CL_alpha"].get<double>() == ref(cl_alpha[i]));
  }
  CHECK(steps[0]["CM_q"].get<double>() == ref(-1.94444));
  CHECK(steps[1]["CM_q"].get<double>() == ref(-0.71350));
  CHECK(steps[2]["CM_q"].get<double>() == ref(-0.41352));
  CHECK(steps[0]["CL_q"].get<double>() == ref(1.0 / 0.3));
  CHECK(steps[0]["CM_alpha"].get<double>() == ref(-1.0 / 0.3));

  // Steady limits (k = 0, and a step long after): C_L/alpha -> 6.58657, C_M/q -> -0.41166.
  const json steady = run_json("aero --model leishman --mach 0.3 --lift-slope " +
                               lift_slope_arg() + " --aero-center 0.25 --k 0 --step 1e5 --json");
  CHECK(steady["responses"][0]["CL_alpha"]["re"].get<double>() == ref(6.58657));
  CHECK(steady["responses"][0]["CL_alpha"]["im"].get<double>() == Approx(0.0).margin(1e-12));
  CHECK(steady["responses"][0]["CM_q"]["re"].get<double>() == ref(-0.41166));
  CHECK(steady["steps"][0]["CL_alpha"].get<double>() == ref(6.58657));
  CHECK(steady["steps"][0]["CM_q"].get<double>() == ref(-0.41166));
}

TEST_CASE("aero: wagner and quasi-steady approach the steady values at small k", "[aero][cli]") {
  // x_ac = 0.3: moment_slope = CLa (1/4 - 0.3); steady C_M/q = moment_slope/2 - pi/8.
  const double cla = 2.0 * kPi;
  const double cm = cla * (0.25 - 0.3);
  for (const std::string model : {"wagner", "quasi_steady"}) {
    INFO(model);
    const json out = run_json("aero --model " + model + " --mach 0 --lift-slope " +
                              fmt::format("{:.17g}", cla) +
                              " --aero-center 0.3 --k 0.001,0 --step 0,1e6 --json");
    CHECK(out["moment_slope"].get<double>() == Approx(cm).epsilon(1e-12));
    for (std::size_t i = 0; i < 2; ++i) {
      const json& r = out["responses"][i];
      const double tol = i == 0 ? 1e-3 : 1e-12;  // k = 0.001, then exactly steady at k = 0
      CHECK(r["CL_alpha"]["re"].get<double>() == Approx(cla).epsilon(tol));
      CHECK(r["CL_q"]["re"].get<double>() == Approx(cla / 2).epsilon(tol));
      CHECK(r["CM_alpha"]["re"].get<double>() == Approx(cm).epsilon(tol));
      CHECK(r["CM_q"]["re"].get<double>() == Approx(cm / 2 - kPi / 8).epsilon(tol));
      for (const char* c : {"CL_alpha", "CL_q", "CM_alpha", "CM_q"})
        CHECK(std::abs(r[c]["im"].get<double>()) < 0.01 * cla);
    }
    const json& late = out["steps"][1];
    CHECK(late["CL_alpha"].get<double>() == Approx(cla).epsilon(1e-9));
    CHECK(late["CM_q"].get<double>() == Approx(cm / 2 - kPi / 8).epsilon(1e-9));
    // Wagner's phi(0) = 1/2; the quasi-steady model has no lag.
    const double phi0 = model == "wagner" ? 0.5 : 1.0;
    CHECK(out["steps"][0]["CL_alpha"].get<double>() == Approx(phi0 * cla).epsilon(1e-9));
  }
}

TEST_CASE("aero: the text table and --moment-slope", "[aero][cli]") {
  const auto r = run_cli(
      "aero --model leishman --mach 0.3 --lift-slope=-6.5 --moment-slope 1.2 --k 0.1 --step 1");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(contains(r.out, "CL_alpha"));
  CHECK(contains(r.out, "indicial"));
  const json out =
      run_json("aero --model leishman --mach 0.3 --lift-slope -6.5 --moment-slope 1.2 --k 0.1 --json");
  CHECK(out["lift_slope"].get<double>() == -6.5);
  CHECK(out["moment_slope"].get<double>() == 1.2);
  CHECK(out["steps"].empty());
  CHECK(run_cli("aero --help").exit_code == 0);
}

TEST_CASE("aero: invalid options exit 2 with a one-line message", "[aero][cli]") {
  const std::string base = "aero --model leishman --lift-slope 6.5 ";
  std::string err = run_error(base + "--mach 0.3 --aero-center 0.25 --moment-slope 0 --k 0.1");
  CHECK(contains(err, "--aero-center"));
  CHECK(contains(err, "--moment-slope"));
  CHECK(contains(err, "mutually exclusive"));
  err = run_error(base + "--mach 0.3 --k 0.1");
  CHECK(contains(err, "required"));

  err = run_error(base + "--mach 0.01 --aero-center 0.25 --k 0.1");
  CHECK(contains(err, "--mach"));
  CHECK(contains(err, "0.05"));
  CHECK(contains(err, "lower limit"));
  err = run_error(base + "--mach 0.95 --aero-center 0.25 --k 0.1");
  CHECK(contains(err, "--mach"));

  err = run_error(base + "--mach abc --aero-center 0.25 --k 0.1");
  CHECK(contains(err, "--mach: 'abc' is not a number"));
  err = run_error(base + "--mach 0.3 --aero-center 0.25x --k 0.1");
  CHECK(contains(err, "--aero-center"));
  err = run_error(base + "--mach 0.3 --aero-center 0.25 --k 0.1,-0.2");
  CHECK(contains(err, "--k: -0.2"));
  CHECK(contains(err, ">= 0"));
  err = run_error(base + "--mach 0.3 --aero-center 0.25 --k 0.1,,0.2");
  CHECK(contains(err, "--k"));
  err = run_error(base + "--mach 0.3 --aero-center 0.25 --k 0.1 --step -1");
  CHECK(contains(err, "--step"));
  err = run_error(base + "--mach 0.3 --aero-center 0.25 --k 0.1 --kappa 0");
  CHECK(contains(err, "--kappa"));
  err = run_error("aero --model theodorsen --mach 0.3 --lift-slope 6 --aero-center 0.25 --k 0.1");
  CHECK(contains(err, "leishman, wagner, quasi_steady"));
  err = run_error("aero --model wagner --mach 0.3 --lift-slope 6 --aero-center 0.25 --k 0.1 --b5 1");
  CHECK(contains(err, "--b5"));
  CHECK(contains(err, "leishman"));
}

TEST_CASE("airfoil: lookups in the representative CC table", "[aero][cli]") {
  json out = run_json("airfoil " + kTable + " --mach 0.3 --cmu 0.0444444 --json");
  CHECK(out["table"] == "cc17_representative");
  CHECK(out["lift_slope"].get<double>() == Approx(-6.76).margin(0.1));
  CHECK(out["clamped"] == false);
  CHECK(out["alpha"].get<double>() == 4.0);  // the table's one alpha
  const double x_ac = 0.25 - out["moment_slope"].get<double>() / out["lift_slope"].get<double>();
  CHECK(out["aero_center"].get<double>() == Approx(x_ac).epsilon(1e-12));

  out = run_json("airfoil " + kTable + " --mach 0.5 --cmu 0 --json");
  CHECK(out["lift_slope"].get<double>() == Approx(5.7296).epsilon(1e-9));
  CHECK(out["moment_slope"].get<double>() == Approx(0.0).margin(1e-12));
  CHECK(out["aero_center"].get<double>() == Approx(0.25).epsilon(1e-12));

  const auto text = run_cli("airfoil " + kTable + " --mach 0.5 --cmu 0");
  CHECK(text.exit_code == 0);
  CHECK(contains(text.out, "lift slope"));

  std::string err = run_error("airfoil " + kTable + " --mach 2 --cmu 0 --json");
  CHECK(contains(err, "outside the grid"));
  err = run_error("airfoil " + kTable + " --mach 0.3 --cmu 0 --alpha 5");
  CHECK(contains(err, "alpha"));
  err = run_error("airfoil " + kTable + " --mach 0.3 --cmu zero");
  CHECK(contains(err, "--cmu"));
  err = run_error("airfoil no/such/table.yaml --mach 0.3 --cmu 0");
  CHECK(contains(err, "no/such/table.yaml"));
}

TEST_CASE("airfoil: bad tables exit 2 located, zero lift slope has no aero center",
          "[aero][cli]") {
  const auto dir = ccflutter::testing::temp_dir("airfoil");
  const auto bad = dir / "nonmonotone.yaml";
  std::ofstream(bad) << "airfoil_table: bad\nalpha: 0\nmach: [0.1, 0.3, 0.2]\ncmu: [0, 0.1]\n"
                        "lift_slope: [[6, 5], [6, 5], [6, 5]]\n"
                        "moment_slope: [[0, 0], [0, 0], [0, 0]]\n";
  const std::string err = run_error("airfoil '" + bad.string() + "' --mach 0.2 --cmu 0");
  CHECK(std::regex_search(err, std::regex(std::regex_replace(
                                   bad.string(), std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)") +
                               R"(:\d+:\d+: )")));
  CHECK(contains(err, "mach grid is not strictly increasing"));

  const auto zero = dir / "zero.yaml";
  std::ofstream(zero) << "airfoil_table: zero\nalpha: 0\nmach: [0.1, 0.3]\ncmu: [0, 0.1]\n"
                         "extrapolation: clamp\n"
                         "lift_slope: [[6, 0], [6, 0]]\nmoment_slope: [[0, 1], [0, 1]]\n";
  json out = run_json("airfoil '" + zero.string() + "' --mach 0.2 --cmu 0.1 --json");
  CHECK(out["lift_slope"].get<double>() == 0.0);
  CHECK(out["aero_center"].is_null());
  CHECK(out["clamped"] == false);
  out = run_json("airfoil '" + zero.string() + "' --mach 0.5 --cmu 0 --json");
  CHECK(out["clamped"] == true);
  CHECK(out["lift_slope"].get<double>() == Approx(6.0));
  fs::remove_all(dir);
}
