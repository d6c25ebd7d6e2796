#pragma once
// One case from definition to result: structure (shared), aerodynamics, tracked root locus,
// crossings and damping figures of merit.

#include <memory>

#include "ccflutter/stability/case_definition.hpp"
#include "ccflutter/stability/case_result.hpp"
#include "ccflutter/stability/model_builder.hpp"

namespace ccflutter::stability {

/// Never throws for numerical or aerodynamic trouble: a case that cannot be analysed is returned
/// with status Failed and the reason (the study goes on).
CaseResult analyse_case(const CaseDefinition& definition,
                        std::shared_ptr<const StructuralCase> structure);

/// Convenience: builds the structure too.
CaseResult analyse_case(const CaseDefinition& definition);

}  // namespace ccflutter::stability
