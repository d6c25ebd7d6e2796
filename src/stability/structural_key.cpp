// structural_key() of model_builder.hpp, on its own so that the config loader (which decides
// the finite-difference step of a sensitivity parameter by it) links without the structure
// layer (the fuzz target, CMakeLists.txt CCFLUTTER_FUZZ).
#include <fmt/format.h>

#include "ccflutter/stability/model_builder.hpp"

namespace ccflutter::stability {

std::string structural_key(const CaseDefinition& c) {
  // Shortest round-trip text of every structural input ({} formats doubles that way).
  std::string k = fmt::format("{}|{}|", static_cast<int>(c.support), c.elastic_modes);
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
