// `ccflutter airfoil`: module check of an airfoil table file: the interpolated slopes at one
// operating point (MODEL.md §2 and §6).
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "ccflutter/aero/airfoil_table.hpp"
#include "ccflutter/core/error.hpp"
#include "ccflutter/study/config.hpp"

namespace ccflutter::cli {

namespace {

using Json = nlohmann::ordered_json;

struct AirfoilArgs {
  std::string file, mach, cmu, alpha;
  bool json = false;
  CLI::Option* alpha_opt = nullptr;
};

std::string grid_range(const std::vector<double>& grid) {
  return grid.size() == 1 ? fmt::format("{}", grid.front())
                          : fmt::format("{} to {}", grid.front(), grid.back());
}

int run_airfoil(const AirfoilArgs& a) {
  const double mach = parse_number("--mach", a.mach, "a Mach number (the table's grid)");
  const double cmu = parse_number("--cmu", a.cmu, "a blowing coefficient C_mu (the table's grid)");

  study::InputCache cache;
  study::Diagnostics diag;
  const auto table = cache.airfoil_table(a.file, diag);
  diag.throw_if_any();
  if (!table) throw InputError(Diagnostic{a.file, 0, 0, "", "not a usable airfoil table"});

  double alpha = 0.0;
  if (a.alpha_opt->count() > 0) {
    alpha = parse_number("--alpha", a.alpha, "an angle of attack [deg] (the table's grid)");
  } else if (table->alpha.size() == 1) {
    alpha = table->alpha.front();
  } else {
    bad_option("--alpha", fmt::format("required: table '{}' holds {} angles of attack ({} deg)",
                                      table->name, table->alpha.size(), grid_range(table->alpha)));
  }

  aero::AirfoilPoint p{};
  try {
    p = aero::lookup(*table, mach, cmu, alpha);
  } catch (const InputError&) {
    throw;
  } catch (const Error& e) {
    throw InputError(Diagnostic{a.file, 0, 0, "", describe(e)});
  }
  const double x_ac = aero::aero_center(p);
  const bool has_xac = std::isfinite(x_ac);

  if (a.json) {
    Json out;
    out["table"] = table->name;
    out["mach"] = mach;
    out["cmu"] = cmu;
    out["alpha"] = alpha;
    out["lift_slope"] = p.lift_slope;
    out["moment_slope"] = p.moment_slope;
    out["aero_center"] = has_xac ? Json(x_ac) : Json(nullptr);
    out["clamped"] = p.clamped;
    std::cout << out.dump(1) << '\n';
    return kOk;
  }
  std::cout << fmt::format("airfoil table {} ({})\n", table->name, a.file);
  std::cout << fmt::format("  grid: alpha {} deg, mach {}, cmu {}; {}, extrapolation: {}\n",
                           grid_range(table->alpha), grid_range(table->mach),
                           grid_range(table->cmu),
                           table->interpolation == aero::Interpolation::Monotone ? "monotone"
                                                                                  : "bilinear",
                           table->extrapolation == aero::Extrapolation::Clamp ? "clamp" : "error");
  std::cout << fmt::format("  at M = {}, C_mu = {}, alpha = {} deg{}\n", mach, cmu, alpha,
                           p.clamped ? " (outside the grid, clamped to it)" : "");
  std::cout << fmt::format("  {:<14} {:>12.6f} /rad\n", "lift slope", p.lift_slope);
  std::cout << fmt::format("  {:<14} {:>12.6f} /rad (dCm_c/4/dalpha)\n", "moment slope",
                           p.moment_slope);
  if (has_xac) {
    std::cout << fmt::format("  {:<14} {:>12.6f} chords aft of the LE\n", "aero center", x_ac);
  } else {
    std::cout << fmt::format("  {:<14} {:>12}  (zero lift slope)\n", "aero center", "undefined");
  }
  return kOk;
}

constexpr const char* kAirfoilFooter = R"(
Module check of an airfoil table file (DESIGN.md section 4, MODEL.md sections 2 and 6): loads
and validates TABLE as a study would, then interpolates the lift slope dCl/dalpha and the moment
slope dCm_c/4/dalpha [per rad] at (M, C_mu, alpha) with the table's interpolation. The
aerodynamic centre is x_ac = 1/4 - moment_slope / lift_slope [chords aft of the LE], undefined
(null) where the lift slope is zero. A point outside the grid is an error unless the table says
extrapolation: clamp (then "clamped" is true). --alpha defaults to the table's angle of attack
when it holds one; a one-alpha table answers only at that alpha.

Output: an aligned summary, or with --json
  {"table": name, "mach": .., "cmu": .., "alpha": .., "lift_slope": .., "moment_slope": ..,
   "aero_center": .. or null, "clamped": true|false}

Example:
  ccflutter airfoil configs/airfoils/cc17_representative.yaml --mach 0.3 --cmu 0.02 --json

Exit codes: 0 ok; 2 invalid input (table problems with file:line:col, a point outside the grid).)";

Command add_airfoil(CLI::App& app) {
  auto* sub = app.add_subcommand("airfoil", "Airfoil table lookup (module check): slopes and x_ac");
  auto a = std::make_shared<AirfoilArgs>();
  sub->add_option("TABLE", a->file, "airfoil table YAML file")->required();
  sub->add_option("--mach", a->mach, "(normal) Mach number M")->required()->type_name("M");
  sub->add_option("--cmu", a->cmu, "blowing coefficient C_mu")->required()->type_name("C");
  a->alpha_opt = sub->add_option("--alpha", a->alpha,
                                 "angle of attack [deg] (default: the table's, if it holds one)")
                     ->type_name("A");
  sub->add_flag("--json", a->json, "JSON on stdout");
  sub->footer(kAirfoilFooter);
  return {sub, [a] { return run_airfoil(*a); }};
}

}  // namespace

const bool airfoil_registered = register_command(95, add_airfoil);

}  // namespace ccflutter::cli
