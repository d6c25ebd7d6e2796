// `ccflutter aero`: module check of the section aerodynamics (MODEL.md §3). Prints the transfer
// functions at reduced frequencies and the indicial responses of one section model.
#include <cctype>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "ccflutter/aero/section_response.hpp"
#include "ccflutter/core/error.hpp"

namespace ccflutter::cli {

namespace {

using Json = nlohmann::ordered_json;

/// Comma-separated numbers; several occurrences of the option are joined.
std::vector<double> parse_list(const std::string& option, const std::vector<std::string>& texts,
                               const std::string& allowed) {
  std::vector<double> out;
  for (const auto& text : texts) {
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = text.find(',', start);
      const std::string item = text.substr(start, comma == std::string::npos ? comma : comma - start);
      if (item.empty()) {
        bad_option(option, fmt::format("'{}' has an empty item; allowed: a comma-separated list of {}",
                                       text, allowed));
      }
      out.push_back(parse_number(option, item, allowed));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  return out;
}

aero::AeroModel parse_model(const std::string& text) {
  if (text == "leishman") return aero::AeroModel::Leishman;
  if (text == "wagner") return aero::AeroModel::Wagner;
  if (text == "quasi_steady") return aero::AeroModel::QuasiSteady;
  bad_option("--model",
             fmt::format("'{}' is not a section model; allowed: leishman, wagner, quasi_steady", text));
}

/// Mach range of each model: the compressible model has a lower limit (MODEL §3); the
/// incompressible ones ignore M but keep the subsonic upper limit of the strip model.
void check_mach(aero::AeroModel model, const std::string& model_name, double mach) {
  if (model == aero::AeroModel::Leishman) {
    if (!(mach >= aero::kLeishmanMinMach) || !(mach < aero::kMaxMach)) {
      bad_option("--mach",
                 fmt::format("{} is outside the range of the leishman model: allowed {} <= M < {} "
                             "({} is the lower limit of the compressible model; --model wagner is "
                             "incompressible)",
                             mach, aero::kLeishmanMinMach, aero::kMaxMach, aero::kLeishmanMinMach));
    }
  } else if (!(mach >= 0.0) || !(mach < aero::kMaxMach)) {
    bad_option("--mach",
               fmt::format("{} is outside the range of the {} model: allowed 0 <= M < {} (the model "
                           "is incompressible and otherwise ignores M)",
                           mach, model_name, aero::kMaxMach));
  }
}

struct AeroArgs {
  std::string model, mach, lift_slope, aero_center, moment_slope, pitch_rate_lift_slope, b5, kappa;
  std::vector<std::string> k, step;
  bool json = false;
  CLI::Option *aero_center_opt = nullptr, *moment_slope_opt = nullptr,
              *pitch_rate_opt = nullptr, *b5_opt = nullptr, *kappa_opt = nullptr,
              *step_opt = nullptr;
};

/// The validated inputs.
struct AeroInputs {
  aero::AeroModel model;
  std::string model_name;
  double mach;
  aero::SectionAirfoil airfoil;
  aero::IndicialCoefficients coefficients;
  std::vector<double> k, s;
};

AeroInputs validate(const AeroArgs& a) {
  AeroInputs in;
  in.model = parse_model(a.model);
  in.model_name = a.model;
  const bool leishman = in.model == aero::AeroModel::Leishman;
  in.mach = parse_number("--mach", a.mach, "a Mach number");
  check_mach(in.model, a.model, in.mach);

  const double lift_slope = parse_number("--lift-slope", a.lift_slope, "a lift slope [per rad]");
  const bool has_xac = a.aero_center_opt->count() > 0;
  const bool has_cm = a.moment_slope_opt->count() > 0;
  if (has_xac && has_cm) {
    bad_option("--aero-center",
               "--aero-center and --moment-slope are mutually exclusive; give one of them "
               "(moment_slope = lift_slope (1/4 - x_ac))");
  }
  if (!has_xac && !has_cm) {
    bad_option("--aero-center",
               "one of --aero-center (x_ac, chords aft of the leading edge) and --moment-slope "
               "(dCm_c/4/dalpha, per rad) is required");
  }
  in.airfoil.lift_slope = lift_slope;
  in.airfoil.moment_slope =
      has_cm ? parse_number("--moment-slope", a.moment_slope, "a moment slope dCm_c/4/dalpha [per rad]")
             : lift_slope * (0.25 - parse_number("--aero-center", a.aero_center,
                                                 "x_ac in chords aft of the leading edge"));
  in.airfoil.pitch_rate_lift_slope = lift_slope;

  for (const auto* opt : {a.pitch_rate_opt, a.b5_opt, a.kappa_opt}) {
    if (!leishman && opt->count() > 0) {
      bad_option(opt->get_name(), fmt::format("applies only to --model leishman, not to {}", a.model));
    }
  }
  if (a.pitch_rate_opt->count() > 0) {
    in.airfoil.pitch_rate_lift_slope = parse_number(
        "--pitch-rate-lift-slope", a.pitch_rate_lift_slope, "a lift slope [per rad]");
  }
  if (a.b5_opt->count() > 0) {
    in.coefficients.b5 = parse_number("--b5", a.b5, "a number > 0");
    if (!(in.coefficients.b5 > 0.0)) {
      bad_option("--b5", fmt::format("{} is not allowed: b5 must be > 0 (default 5; some sources use 0.5)",
                                     in.coefficients.b5));
    }
  }
  if (a.kappa_opt->count() > 0) {
    in.coefficients.kappa = parse_number("--kappa", a.kappa, "a number > 0");
    if (!(in.coefficients.kappa > 0.0)) {
      bad_option("--kappa", fmt::format("{} is not allowed: kappa must be > 0 (default 1; 0.75 is a "
                                        "common correlation setting)",
                                        in.coefficients.kappa));
    }
  }

  // Every model is finite at k = 0 (the steady values), so k >= 0 is allowed throughout.
  in.k = parse_list("--k", a.k, "reduced frequencies k = omega b / V >= 0");
  for (const double k : in.k) {
    if (!(k >= 0.0)) {
      bad_option("--k", fmt::format("{} is not allowed: reduced frequencies k = omega b / V must be "
                                    ">= 0 (k = 0 gives the steady values)",
                                    k));
    }
  }
  if (a.step_opt->count() > 0) {
    in.s = parse_list("--step", a.step, "distances s = 2 V t / c >= 0");
    for (const double s : in.s) {
      if (!(s >= 0.0)) {
        bad_option("--step",
                   fmt::format("{} is not allowed: s = 2 V t / c must be >= 0", s));
      }
    }
  }
  return in;
}

Json complex_json(std::complex<double> z) { return Json{{"re", z.real()}, {"im", z.imag()}}; }

/// Values that print as zero at 5 decimals print as 0.00000, never -0.00000.
double tidy(double v) { return std::abs(v) < 5e-6 ? 0.0 : v; }

std::string complex_text(std::complex<double> z) {
  const double re = tidy(z.real()), im = tidy(z.imag());
  return fmt::format("{:.5f} {} {:.5f}i", re, std::signbit(im) ? '-' : '+', std::abs(im));
}

void print_text(const AeroInputs& in, const std::vector<aero::SectionResponse>& responses,
                const std::vector<aero::SectionStep>& steps) {
  const auto& f = in.airfoil;
  std::cout << fmt::format("section aerodynamics: {} model, M = {}\n", in.model_name, in.mach);
  const std::string xac =
      f.lift_slope != 0.0 ? fmt::format("x_ac = {:.6g} chord", 0.25 - f.moment_slope / f.lift_slope)
                          : std::string("x_ac undefined, zero lift slope");
  std::cout << fmt::format("  lift slope {:.6g} /rad, moment slope {:.6g} /rad ({})\n", f.lift_slope,
                           f.moment_slope, xac);
  if (in.model == aero::AeroModel::Leishman) {
    std::cout << fmt::format("  pitch-rate lift slope {:.6g} /rad, b5 = {}, kappa = {}\n",
                             f.pitch_rate_lift_slope, in.coefficients.b5, in.coefficients.kappa);
  }
  std::cout << "  moments about the quarter chord; inputs alpha at c/4 [rad], q = theta_dot c / V\n";

  std::cout << "\ntransfer functions H(ik), k = omega b / V:\n";
  std::cout << fmt::format("  {:>10} {:>22} {:>22} {:>22} {:>22}\n", "k", "CL_alpha", "CL_q",
                           "CM_alpha", "CM_q");
  for (const auto& r : responses) {
    std::cout << fmt::format("  {:>10.6g} {:>22} {:>22} {:>22} {:>22}\n", r.k,
                             complex_text(r.CL_alpha), complex_text(r.CL_q),
                             complex_text(r.CM_alpha), complex_text(r.CM_q));
  }
  if (steps.empty()) return;
  std::cout << "\nindicial (unit step) responses, s = 2 V t / c:\n";
  std::cout << fmt::format("  {:>10} {:>12} {:>12} {:>12} {:>12}\n", "s", "CL_alpha", "CL_q",
                           "CM_alpha", "CM_q");
  for (const auto& st : steps) {
    std::cout << fmt::format("  {:>10.6g} {:>12.5f} {:>12.5f} {:>12.5f} {:>12.5f}\n", st.s,
                             tidy(st.CL_alpha), tidy(st.CL_q), tidy(st.CM_alpha), tidy(st.CM_q));
  }
  if (in.model != aero::AeroModel::Leishman) {
    std::cout << "  (the apparent-mass impulse at s = 0 is omitted; its -pi/8 q couple is in CM_q)\n";
  }
}

int run_aero(const AeroArgs& args) {
  const AeroInputs in = validate(args);
  std::vector<aero::SectionResponse> responses;
  std::vector<aero::SectionStep> steps;
  try {
    responses =
        aero::section_frequency_response(in.model, in.airfoil, in.mach, in.k, in.coefficients);
    if (!in.s.empty())
      steps = aero::section_step_response(in.model, in.airfoil, in.mach, in.s, in.coefficients);
  } catch (const InputError&) {
    throw;
  } catch (const Error& e) {
    // The inputs were checked above; what the aero layer still rejects is the operating point.
    bad_option("--mach", describe(e));
  }

  if (!args.json) {
    print_text(in, responses, steps);
    return kOk;
  }
  Json out;
  out["model"] = in.model_name;
  out["mach"] = in.mach;
  out["lift_slope"] = in.airfoil.lift_slope;
  out["moment_slope"] = in.airfoil.moment_slope;
  Json rs = Json::array();
  for (const auto& r : responses) {
    rs.push_back(Json{{"k", r.k},
                      {"CL_alpha", complex_json(r.CL_alpha)},
                      {"CL_q", complex_json(r.CL_q)},
                      {"CM_alpha", complex_json(r.CM_alpha)},
                      {"CM_q", complex_json(r.CM_q)}});
  }
  out["responses"] = rs;
  Json ss = Json::array();
  for (const auto& st : steps) {
    ss.push_back(Json{{"s", st.s},
                      {"CL_alpha", st.CL_alpha},
                      {"CL_q", st.CL_q},
                      {"CM_alpha", st.CM_alpha},
                      {"CM_q", st.CM_q}});
  }
  out["steps"] = ss;
  std::cout << out.dump(1) << '\n';
  return kOk;
}

constexpr const char* kAeroFooter = R"(
Module check of the section aerodynamics (MODEL.md section 3). Prints the transfer functions
H(ik) of C_L and C_M (about the quarter chord) with respect to alpha (at the quarter chord, rad)
and q = theta_dot c / V, at reduced frequencies k = omega b / V (b = c/2), and with --step the
responses to unit steps of alpha and of q at s = 2 V t / c (distance travelled in half chords).
Only k (or s) and M matter; no airspeed, chord or density is needed.

Models:
  leishman      compressible 8-state indicial model (Leishman 1988, state-space form of
                Leishman & Nguyen 1990); allowed 0.05 <= M < 0.95
  wagner        incompressible: R.T. Jones' Wagner approximation with Theodorsen's apparent
                mass; allowed 0 <= M < 0.95, M otherwise unused
  quasi_steady  the wagner model with phi(s) = 1 (Theodorsen with C(k) = 1); 0 <= M < 0.95

Airfoil: give exactly one of --aero-center (x_ac) and --moment-slope (dCm_c/4/dalpha);
moment_slope = lift_slope (1/4 - x_ac). --pitch-rate-lift-slope (the slope in Leishman's
circulatory pitch-rate couple, default the lift slope), --b5 and --kappa apply to leishman only.
k = 0 gives the steady values. The wagner and quasi_steady step responses omit the apparent-mass
impulse at s = 0 (a Dirac delta) and keep its non-impulsive couple -(pi/8) q in CM_q.
Negative values may be written --lift-slope=-6.76.

Output: an aligned table, or with --json
  {"model": "leishman", "mach": 0.3, "lift_slope": .., "moment_slope": ..,
   "responses": [{"k": .., "CL_alpha": {"re": .., "im": ..}, "CL_q": {..}, "CM_alpha": {..},
                  "CM_q": {..}}],
   "steps": [{"s": .., "CL_alpha": .., "CL_q": .., "CM_alpha": .., "CM_q": ..}]}
("steps" is empty without --step; doubles at full precision).

Example (the reference values of MODEL.md section 3):
  ccflutter aero --model leishman --mach 0.3 --lift-slope 6.5865684 --aero-center 0.25 \
      --k 0.05,0.1,0.5,1 --step 0,0.5,2,10

Exit codes: 0 ok; 2 invalid input (one line naming the option and what is allowed).)";

Command add_aero(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "aero", "Section aerodynamics driver (module check): transfer functions and step responses");
  auto a = std::make_shared<AeroArgs>();
  sub->add_option("--model", a->model, "section model: leishman, wagner or quasi_steady")
      ->required()
      ->type_name("MODEL");
  sub->add_option("--mach", a->mach, "(normal) Mach number M")->required()->type_name("M");
  sub->add_option("--lift-slope", a->lift_slope, "lift slope dCl/dalpha [per rad]")
      ->required()
      ->type_name("CLA");
  a->aero_center_opt =
      sub->add_option("--aero-center", a->aero_center,
                      "aerodynamic centre x_ac [chords aft of the LE]; excludes --moment-slope")
          ->type_name("X");
  a->moment_slope_opt =
      sub->add_option("--moment-slope", a->moment_slope,
                      "moment slope dCm_c/4/dalpha [per rad]; excludes --aero-center")
          ->type_name("S");
  a->pitch_rate_opt =
      sub->add_option("--pitch-rate-lift-slope", a->pitch_rate_lift_slope,
                      "leishman: slope in the circulatory pitch-rate couple [per rad] "
                      "(default: the lift slope)")
          ->type_name("S");
  a->b5_opt = sub->add_option("--b5", a->b5, "leishman: pitch-rate moment exponent b5 (default 5)")
                  ->type_name("B");
  a->kappa_opt =
      sub->add_option("--kappa", a->kappa, "leishman: empirical factor on the K's (default 1)")
          ->type_name("K");
  sub->add_option("--k", a->k, "reduced frequencies k = omega b / V, comma-separated, >= 0")
      ->required()
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->type_name("K1,K2,...");
  a->step_opt = sub->add_option("--step", a->step,
                                "indicial responses at s = 2 V t / c, comma-separated, >= 0")
                    ->expected(1)
                    ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
                    ->type_name("S1,S2,...");
  sub->add_flag("--json", a->json, "JSON on stdout");
  sub->footer(kAeroFooter);
  return {sub, [a] { return run_aero(*a); }};
}

}  // namespace

const bool aero_registered = register_command(90, add_aero);

}  // namespace ccflutter::cli
