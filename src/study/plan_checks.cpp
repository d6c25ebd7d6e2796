#include "ccflutter/study/plan_checks.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "ccflutter/aero/blowing.hpp"
#include "ccflutter/aero/section_model.hpp"

namespace ccflutter::study {

namespace {

using stability::CaseDefinition;
using structure::Support;

/// The elements whose blowing factor is the smallest and the largest along the span: C_mu is
/// proportional to the factor, and a table's C_mu range is an interval, so if both lie on the
/// grid every element does.
std::vector<int> extreme_elements(const CaseDefinition& c) {
  if (c.support == Support::Section || c.wing.elements < 1) return {0};
  int lo = 0, hi = 0;
  double f_lo = 0.0, f_hi = 0.0;
  for (int e = 0; e < c.wing.elements; ++e) {
    const double f = aero::spanwise_factor(c.blowing, e, c.wing.elements);
    if (e == 0 || f < f_lo) f_lo = f, lo = e;
    if (e == 0 || f > f_hi) f_hi = f, hi = e;
  }
  return lo == hi ? std::vector<int>{lo} : std::vector<int>{lo, hi};
}

double normal_mach(const CaseDefinition& c, double velocity) {
  const double sweep = c.support == Support::Section ? 0.0 : c.wing.sweep;
  return velocity * std::cos(sweep) / c.flight.speed_of_sound;
}

bool low_mach_fails(const CaseDefinition& c, double mach) {
  return c.aero.model == aero::AeroModel::Leishman && mach < aero::kLeishmanMinMach &&
         c.aero.low_mach == stability::LowMachPolicy::Error;
}

/// The airspeed between `pass` (the case passes there) and `fail` (it fails) where that changes:
/// the exact bound for the low-Mach limit, else bisection to 1e-9 relative.
double boundary(const CaseDefinition& c, double pass, double fail) {
  if (low_mach_fails(c, normal_mach(c, fail)) && !low_mach_fails(c, normal_mach(c, pass))) {
    const double sweep = c.support == Support::Section ? 0.0 : c.wing.sweep;
    return aero::kLeishmanMinMach * c.flight.speed_of_sound / std::cos(sweep);
  }
  for (int k = 0; k < 200 && std::abs(fail - pass) > 1e-9 * std::abs(pass); ++k) {
    const double mid = 0.5 * (pass + fail);
    (airspeed_problem(c, mid) ? fail : pass) = mid;
  }
  return pass;
}

}  // namespace

std::optional<std::string> airspeed_problem(const CaseDefinition& c, double velocity) {
  // The order of the model (stability/aeroelastic_system.cpp, modal_system): the Mach limit, then
  // the blowing and table lookups of the strips.
  const double mach = normal_mach(c, velocity);
  if (low_mach_fails(c, mach))
    return fmt::format("normal Mach {:.4f} is below {}, the lower limit of the compressible "
                       "(Leishman) model (aero.low_mach: error)",
                       mach, aero::kLeishmanMinMach);
  const bool section = c.support == Support::Section;
  const int elements = section ? 1 : c.wing.elements;
  try {
    for (int e : extreme_elements(c)) {
      const double cmu = section ? 0.0 : aero::blowing_cmu(c.blowing, mach, e, elements);
      c.airfoil.at(mach, cmu, c.flight.alpha_deg);
    }
    if (c.aero.pitch_rate_moment == stability::PitchRateMoment::Unblown)
      c.airfoil.at(mach, 0.0, c.flight.alpha_deg);
  } catch (const std::exception& e) {
    return fmt::format("normal Mach {:.4f}: {}", mach, e.what());
  }
  return std::nullopt;
}

std::optional<CaseProblem> case_problem(const StudyCase& sc, const CaseConfig& config) {
  const CaseDefinition& c = config.definition;
  const auto& v = c.flight.velocities;
  if (v.empty() || !(c.flight.speed_of_sound > 0)) return std::nullopt;
  std::vector<std::size_t> failing;
  std::optional<std::string> first_reason;
  for (std::size_t k = 0; k < v.size(); ++k)
    if (auto why = airspeed_problem(c, v[k])) {
      if (!first_reason) first_reason = why;
      failing.push_back(k);
    }
  if (failing.empty()) return std::nullopt;

  const std::string unit = unit_names(c.units).velocity;
  const std::size_t first = failing.front();
  std::string text = fmt::format("case {} will fail: at V = {:g} {}, {}; {} of {} airspeeds fail",
                                 sc.id, v[first], unit, *first_reason, failing.size(), v.size());
  if (failing.size() > 1)
    text += fmt::format(" ({:g} to {:g} {})", v[failing.front()], v[failing.back()], unit);
  // Where the sweep should start or end instead.
  std::size_t valid = 0;
  while (valid < v.size() && std::binary_search(failing.begin(), failing.end(), valid)) ++valid;
  if (valid == v.size()) {
    text += "; no airspeed of the sweep is valid";
    if (low_mach_fails(c, normal_mach(c, v.back())))
      text += fmt::format(" (the compressible model needs V >= {:.6g} {})",
                          aero::kLeishmanMinMach * c.flight.speed_of_sound /
                              std::cos(c.support == Support::Section ? 0.0 : c.wing.sweep),
                          unit);
  } else if (valid > 0) {  // the sweep starts in the failing range
    const bool low_mach = low_mach_fails(c, normal_mach(c, v[valid - 1]));
    text += fmt::format("; first valid airspeed of the sweep: {:g} {} (the limit is V >= {:.6g} {}{})",
                        v[valid], unit, boundary(c, v[valid], v[valid - 1]), unit,
                        low_mach ? "; or set aero.low_mach: incompressible" : "");
  } else {  // valid at the start, failing further on
    text += fmt::format("; the sweep is valid from {:g} to {:g} {} (the limit is V <= {:.6g} {})",
                        v.front(), v[first - 1], unit, boundary(c, v[first - 1], v[first]), unit);
  }
  // Point at what to change: the start (or stop) of a {start, stop, num} sweep, the first failing
  // value of a list.
  std::string key = "flight.velocity";
  const Value* at = find_path(sc.tree, key);
  if (at && at->is_map() && valid < v.size()) {
    const std::string end = valid > 0 ? "start" : "stop";
    if (const Value* e = at->find(end)) at = e, key += "." + end;
  } else if (at && at->is_sequence() && first < at->items().size()) {
    at = &at->items()[first];
    key += fmt::format("[{}]", first);
  }
  const SourceLocation where = at ? at->location() : sc.tree.location();
  return CaseProblem{sc.index, sc.id, Diagnostic{where.file_name(), where.line, where.column, key, text}};
}

std::vector<CaseProblem> plan_problems(const LoadedStudy& study) {
  std::vector<CaseProblem> out;
  for (std::size_t i = 0; i < study.configs.size() && i < study.study.cases.size(); ++i)
    if (auto p = case_problem(study.study.cases[i], study.configs[i])) out.push_back(std::move(*p));
  return out;
}

void throw_plan_problems(const std::vector<CaseProblem>& problems, std::size_t total_cases) {
  std::vector<Diagnostic> list;
  for (const auto& p : problems) list.push_back(p.diagnostic);
  list.push_back(Diagnostic{"", 0, 0, "",
                            fmt::format("{} of {} case(s) will fail for a reason the config shows; "
                                        "nothing was run",
                                        problems.size(), total_cases)});
  throw InputError(list);
}

}  // namespace ccflutter::study
