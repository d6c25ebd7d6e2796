#include "ccflutter/stability/model_builder.hpp"

namespace ccflutter::stability {

StructuralCase build_structure(const CaseDefinition& c) {
  StructuralCase s;
  switch (c.support) {
    case structure::Support::Section:
      s.model = structure::build_section_model(c.section);
      break;
    case structure::Support::Aircraft:
      s.model = structure::build_wing_model(c.wing, c.support, &c.fuselage.value());
      break;
    case structure::Support::Cantilever:
      s.model = structure::build_wing_model(c.wing, c.support);
      break;
  }
  const int modes = c.support == structure::Support::Section ? 2 : c.elastic_modes;
  s.basis = structure::compute_modes(s.model, modes);
  return s;
}

}  // namespace ccflutter::stability
