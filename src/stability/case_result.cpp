#include "ccflutter/stability/case_result.hpp"

#include "ccflutter/core/error.hpp"

namespace ccflutter::stability {

const char* to_string(CrossingKind k) {
  switch (k) {
    case CrossingKind::FlutterOnset: return "flutter_onset";
    case CrossingKind::FlutterRecovery: return "flutter_recovery";
    case CrossingKind::DivergenceOnset: return "divergence_onset";
    case CrossingKind::DivergenceRecovery: return "divergence_recovery";
  }
  return "?";
}

CrossingKind crossing_kind_from_string(const std::string& s) {
  for (auto k : {CrossingKind::FlutterOnset, CrossingKind::FlutterRecovery,
                 CrossingKind::DivergenceOnset, CrossingKind::DivergenceRecovery})
    if (s == to_string(k)) return k;
  throw Error("unknown crossing kind '" + s + "'");
}

double CrossingMode::participation(int i) const {
  const double total = modal.squaredNorm();
  return total > 0 ? std::norm(modal(i)) / total : 0.0;
}

const char* to_string(CaseStatus s) { return s == CaseStatus::Ok ? "ok" : "failed"; }

std::string sensitivity_quantity_units(const std::string& quantity, const std::string& velocity_units) {
  return quantity == "least_damping" || quantity == "required_structural_damping" ? "1" : velocity_units;
}

}  // namespace ccflutter::stability
