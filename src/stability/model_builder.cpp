#include "ccflutter/stability/model_builder.hpp"

#include <fmt/format.h>

namespace ccflutter::stability {

structure::StructuralModel build_structural_model(const CaseDefinition& c) {
  switch (c.support) {
    case structure::Support::Section:
      return structure::build_section_model(c.section);
    case structure::Support::Aircraft:
      return structure::build_wing_model(c.wing, c.support, &c.fuselage.value());
    case structure::Support::Cantilever:
      break;
  }
  return structure::build_wing_model(c.wing, c.support);
}

StructuralCase build_structure(const CaseDefinition& c) {
  StructuralCase s;
  s.model = build_structural_model(c);
  const int modes = c.support == structure::Support::Section ? 2 : c.elastic_modes;
  s.basis = structure::compute_modes(s.model, modes);
  return s;
}

std::string structural_key(const CaseDefinition& c) {
  // Shortest round-trip text of every structural input ({} formats doubles that way).
  std::string k = fmt::format("{}|{}|", structure::to_string(c.support), c.elastic_modes);
  if (c.support == structure::Support::Section) {
    const auto& s = c.section;
    return k + fmt::format("{}|{}|{}|{}|{}|{}|{}", s.semichord, s.elastic_axis, s.cg_offset, s.r2,
                           s.mass_per_length, s.omega_h, s.omega_theta);
  }
  const auto& w = c.wing;
  k += fmt::format("{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}", w.semispan, w.chord, w.sweep, w.root_offset,
                   w.elastic_axis, w.cg_offset, w.mass_per_length, w.inertia_per_length, w.EI, w.GJ,
                   w.elements);
  for (const auto& p : w.point_masses)
    k += fmt::format("|pm {} {} {} {}", p.station, p.mass, p.inertia, p.offset);
  if (c.support == structure::Support::Aircraft && c.fuselage)
    k += fmt::format("|fuselage {} {}", c.fuselage->mass, c.fuselage->pitch_inertia);
  return k;
}

}  // namespace ccflutter::stability
