#include "ccflutter/stability/analysis.hpp"

#include <algorithm>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "ccflutter/core/error.hpp"
#include "ccflutter/stability/crossings.hpp"
#include "ccflutter/stability/mode_shape.hpp"
#include "ccflutter/stability/root_locus.hpp"
#include "ccflutter/stability/sensitivity.hpp"

namespace ccflutter::stability {

namespace {

/// Largest acceptable eigen residual ||A v - p v|| / (||A|| ||v||) of a reported root.
constexpr double kResidualLimit = 1e-10;

void fill_locus(const RootLocus& locus, double speed_of_sound, CaseResult& r) {
  const auto& v = locus.velocities();
  const int nv = static_cast<int>(v.size()), nm = locus.tracked_modes();
  r.velocity = v;
  r.mach.clear();
  for (double x : v) r.mach.push_back(x / speed_of_sound);
  r.mode_label = locus.labels();
  r.natural_frequency = locus.natural_frequencies();
  r.eigenvalue.resize(nv, nm);
  r.damping.resize(nv, nm);
  r.frequency.resize(nv, nm);
  r.tracking_confidence.resize(nv, nm);
  r.tracking_flagged.resize(nv, nm);
  for (int k = 0; k < nv; ++k)
    for (int j = 0; j < nm; ++j) {
      const auto& s = locus.states()[k];
      const auto p = s.roots[j].p;
      r.eigenvalue(k, j) = p;
      r.damping(k, j) = damping_ratio(p);
      r.frequency(k, j) = p.imag();
      r.tracking_confidence(k, j) = s.confidence[j];
      r.tracking_flagged(k, j) = s.flagged[j];
    }
}

void add_notes(const RootLocus& locus, CaseResult& r) {
  const auto& v = locus.velocities();
  std::vector<double> incompressible, clamped;
  double worst_residual = 0;
  int flagged = 0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const auto& s = locus.states()[k];
    if (s.notes.incompressible) incompressible.push_back(v[k]);
    if (s.notes.clamped) clamped.push_back(v[k]);
    for (std::size_t j = 0; j < s.roots.size(); ++j) {
      worst_residual = std::max(worst_residual, s.roots[j].residual);
      flagged += s.flagged[j];
    }
  }
  if (!incompressible.empty())
    r.notes.push_back(fmt::format(
        "aero.low_mach: incompressible (Wagner) aerodynamics used at {} airspeeds from {} to {} "
        "(normal Mach below 0.05); the damping jumps where the model switches",
        incompressible.size(), incompressible.front(), incompressible.back()));
  if (!clamped.empty())
    r.notes.push_back(fmt::format(
        "airfoil table lookups clamped to the grid at {} airspeeds from {} to {}", clamped.size(),
        clamped.front(), clamped.back()));
  if (flagged > 0)
    r.notes.push_back(fmt::format(
        "mode tracking ambiguous at {} points even at the minimum step (tracking_flagged)", flagged));
  if (worst_residual > kResidualLimit)
    r.notes.push_back(fmt::format("largest eigen residual of a reported root: {:.3g}", worst_residual));
}

}  // namespace

CaseResult analyse_case(const CaseDefinition& c, std::shared_ptr<const StructuralCase> structure) {
  CaseResult r;
  r.units = c.units;
  try {
    const AeroelasticModel model(c, structure);
    const RootLocus locus(model, c.flight.velocities);
    fill_locus(locus, c.flight.speed_of_sound, r);
    CaseEvents events = find_events(locus, c.structural_damping, c.flight.speed_of_sound);
    if (!events.failures.empty())
      throw NumericalError("consistency check failed: " + fmt::format("{}", fmt::join(events.failures, "; ")));
    r.crossings = std::move(events.crossings);
    r.min_damping = std::move(events.min_damping);
    add_notes(locus, r);
    r.notes.insert(r.notes.end(), events.notes.begin(), events.notes.end());
    // The mode at each crossing, from its root at the refined crossing airspeed.
    r.crossing_modes = CrossingModeFinder{locus, model}(r.crossings, r.notes);
    const ContinuationCounts all = locus.counts(), start = locus.start_counts();
    r.solver.knots = static_cast<int>(locus.knots().size());
    r.solver.start_steps = start.knots;
    r.solver.rejected_steps = all.rejected;
    r.solver.eigen_steps = all.eigen_steps;
    r.solver.eigen_solves = all.eigen_solves;
    r.solver.newton_solves = all.newton_solves;
    r.solver.event_evaluations = events.evaluations;
    r.solver.transitions = all.transitions;
    if (!c.sensitivities.empty()) {
      const RootQuery root = [&](int mode, double v) -> std::optional<RootGuess> {
        const auto t = locus.at(locus.interval(v), mode, v, false);
        if (!t) return std::nullopt;
        return RootGuess{t->p, t->z};
      };
      r.sensitivities = compute_sensitivities({model, structure, r.mode_label, root, r.crossings,
                                               r.min_damping, r.velocity, r.eigenvalue, locus.scale()});
    }
  } catch (const std::exception& e) {
    r = CaseResult{};
    r.units = c.units;
    r.status = CaseStatus::Failed;
    r.message = describe(e);
  }
  return r;
}

CaseResult analyse_case(const CaseDefinition& c) {
  try {
    return analyse_case(c, std::make_shared<const StructuralCase>(build_structure(c)));
  } catch (const std::exception& e) {
    CaseResult r;
    r.units = c.units;
    r.status = CaseStatus::Failed;
    r.message = describe(e);
    return r;
  }
}

}  // namespace ccflutter::stability
