#pragma once
// The structural part of a case: FE model and retained modes. It depends only on the structural
// inputs, so the runner shares one per distinct structure across cases (DESIGN.md §1).

#include <string>

#include "ccflutter/stability/case_definition.hpp"
#include "ccflutter/structure/modes.hpp"
#include "ccflutter/structure/structural_model.hpp"

namespace ccflutter::stability {

struct StructuralCase {
  structure::StructuralModel model;
  structure::ModalBasis basis;
};

StructuralCase build_structure(const CaseDefinition& c);

/// The assembled structural model of a case, without its modes.
structure::StructuralModel build_structural_model(const CaseDefinition& c);

/// A key of exactly the inputs build_structure() uses: cases with equal keys share one
/// structural model (DESIGN.md §1).
std::string structural_key(const CaseDefinition& c);

}  // namespace ccflutter::stability
