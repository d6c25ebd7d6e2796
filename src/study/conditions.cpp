#include "ccflutter/study/conditions.hpp"

#include <cmath>

#include "ccflutter/core/atmosphere.hpp"
#include "ccflutter/study/value.hpp"

namespace ccflutter::study {

io::CaseConditions case_conditions(const stability::CaseDefinition& c) {
  return {c.flight.density, c.flight.speed_of_sound, c.structural_damping};
}

namespace conditions_impl {

double number_at(const Value& tree, const std::string& path, double fallback) {
  const Value* v = find_path(tree, path);
  if (!v || !v->is_scalar()) return fallback;
  return v->as_number().value_or(fallback);
}

io::CaseConditions from_config(const Value& tree) {
  const Value* u = find_path(tree, "units");
  const UnitSystem units = u && u->is_scalar() && u->text() == "SI" ? UnitSystem::SI : UnitSystem::US;
  const AtmosphereState atm = isa(number_at(tree, "flight.altitude", 0.0), units);
  const Value* model = find_path(tree, "model");
  const bool section = model && model->is_scalar() && model->text() == "section";
  return {number_at(tree, "flight.density", atm.density),
          number_at(tree, "flight.speed_of_sound", atm.speed_of_sound),
          number_at(tree, section ? "section.structural_damping" : "wing.structural_damping", 0.0)};
}

}  // namespace conditions_impl

void fill_missing_conditions(io::ResultFile& file) {
  for (auto& c : file.cases) {
    io::CaseConditions& k = c.conditions;
    if (std::isfinite(k.density) && std::isfinite(k.speed_of_sound) &&
        std::isfinite(k.structural_damping))
      continue;
    try {
      const io::CaseConditions from = conditions_impl::from_config(
          parse_yaml(c.resolved_yaml, "config_yaml of case " + c.id));
      if (!std::isfinite(k.density)) k.density = from.density;
      if (!std::isfinite(k.speed_of_sound)) k.speed_of_sound = from.speed_of_sound;
      if (!std::isfinite(k.structural_damping)) k.structural_damping = from.structural_damping;
    } catch (const std::exception&) {
      // unreadable config or altitude outside the ISA: the conditions stay unknown (EAS empty)
    }
  }
}

}  // namespace ccflutter::study
