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

}  // namespace ccflutter::stability
