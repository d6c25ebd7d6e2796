#include "ccflutter/stability/mode_shape.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "ccflutter/core/error.hpp"
#include "ccflutter/stability/roots.hpp"

namespace ccflutter::stability {

using Eigen::VectorXcd;

namespace {

bool shape_is_divergence(CrossingKind k) {
  return k == CrossingKind::DivergenceOnset || k == CrossingKind::DivergenceRecovery;
}

int shape_tracked_index(const RootLocus& locus, const std::string& label) {
  const auto& labels = locus.labels();
  const auto it = std::find(labels.begin(), labels.end(), label);
  return it == labels.end() ? -1 : static_cast<int>(it - labels.begin());
}

/// Label of the retained coordinate with the largest entry (tracked labels are [SP, elastic...]
/// for an aircraft, whose coordinates are PL, PT, elastic...): as the crossing finder names an
/// untracked branch.
std::string shape_branch_label(const RootLocus& locus, const VectorXcd& z) {
  Eigen::Index i = 0;
  z.cwiseAbs().maxCoeff(&i);
  return locus.labels()[locus.aircraft() ? std::max<Eigen::Index>(0, i - 1) : i];
}

/// The static vector of a free aircraft's divergence: the elastic coordinates of z~ only.
VectorXcd shape_elastic_part(const VectorXcd& form_vector, int rigid) {
  VectorXcd z = form_vector;
  z.head(rigid).setZero();
  return z;
}

}  // namespace

CrossingMode CrossingModeFinder::shape(const Crossing& c, int crossing) const {
  CrossingMode m;
  m.crossing = crossing;
  m.mode = c.mode;
  m.kind = c.kind;
  m.velocity = c.velocity;
  const double v = c.velocity;
  const RationalForm form = locus.form(v);
  const int j = shape_tracked_index(locus, c.mode);
  const bool divergence = shape_is_divergence(c.kind);
  Complex p = 0.0;
  VectorXcd zf;  // the root's vector in form coordinates
  std::optional<TrackedRoot> tracked;
  if (j >= 0) tracked = locus.at(locus.interval(v), j, v, false);
  if (!divergence) {
    if (!tracked) throw Error(fmt::format("the root of mode {} cannot be evaluated at V = {}", c.mode, v));
    p = tracked->p;
    zf = tracked->z;
  } else if (!c.at_sweep_start) {
    // A real root through zero (tracked or not: an untracked branch is named after its largest
    // coordinate, crossings.cpp): the static vector of T(0), polished by Newton.
    const NewtonRoot r = newton_root(form, 0.0, zero_root_vector(form).cast<Complex>(),
                                     {true, 1e3 * locus.scale(), 12, locus.scale()});
    if (!r.converged()) throw Error(fmt::format("the static root of {} at V = {} did not converge", c.mode, v));
    p = r.p;
    zf = r.z;
  } else if (tracked && tracked->kind() != RootKind::Oscillatory && tracked->p.real() > 0) {
    p = tracked->p;  // the tracked mode's real root, unstable at the first airspeed
    zf = tracked->z;
  } else {
    // An untracked real root unstable at the first airspeed (crossings.cpp, start_untracked).
    const Candidate* best = nullptr;
    for (const auto& x : locus.start_roots().candidates)
      if (x.is_real() && x.p.real() > 0 && shape_branch_label(locus, x.z) == c.mode &&
          (!best || x.p.real() > best->p.real()))
        best = &x;
    if (!best) throw Error(fmt::format("no unstable real root of {} at the first airspeed", c.mode));
    p = best->p;
    zf = best->z;
  }
  m.eigenvalue = p;
  m.residual = rational_residual(form, p, zf);
  const bool static_root = divergence && !c.at_sweep_start;
  if (static_root && form.deflated) {
    m.modal = shape_elastic_part(zf, model.rigid_modes());
    m.rigid_body_known = false;
  } else {
    m.modal = static_root ? zf : form.modal_vector(p, zf);
  }
  fill_shape(model, m);
  return m;
}

std::vector<CrossingMode> CrossingModeFinder::operator()(const std::vector<Crossing>& crossings,
                                                         std::vector<std::string>& notes) const {
  std::vector<CrossingMode> out;
  for (std::size_t k = 0; k < crossings.size(); ++k) {
    const Crossing& c = crossings[k];
    try {
      out.push_back(shape(c, static_cast<int>(k)));
    } catch (const std::exception& e) {
      notes.push_back(fmt::format("no mode shape for the {} {} at V = {:.7g}: {}", c.mode,
                                  to_string(c.kind), c.velocity, describe(e)));
    }
  }
  return out;
}

void fill_shape(const AeroelasticModel& model, CrossingMode& m) {
  const auto& s = model.structure();
  const auto& def = model.definition();
  const bool section = s.model.support == structure::Support::Section;
  m.semichord = section ? def.section.semichord : 0.5 * def.wing.chord;
  m.coordinate.clear();
  for (const auto& info : s.basis.modes) m.coordinate.push_back(info.label);
  if (m.modal.size() != s.basis.shapes_full.cols())
    throw Error(fmt::format("mode shape: {} modal coordinates for {} retained modes",
                            m.modal.size(), s.basis.shapes_full.cols()));
  const VectorXcd full = s.basis.shapes_full.cast<Complex>() * m.modal;
  const int nodes = s.model.full_dofs / 3;
  const double spacing = section ? 0.0 : def.wing.semispan / def.wing.elements;
  m.station.resize(nodes);
  m.bending.resize(nodes);
  m.twist.resize(nodes);
  for (int i = 0; i < nodes; ++i) {
    m.station[i] = i * spacing;
    m.bending(i) = full(3 * i) / m.semichord;
    m.twist(i) = full(3 * i + 2);
  }
  if (s.model.rigid_dofs == 2) {
    const VectorXcd free = s.basis.shapes.cast<Complex>() * m.modal;
    m.plunge = free(0) / m.semichord;
    m.pitch = free(1);
  }
  // Scale: the largest of |bending| and |twist| becomes 1 at phase 0.
  Complex ref = 0.0;
  for (int i = 0; i < nodes; ++i)
    for (Complex x : {m.bending(i), m.twist(i)})
      if (std::abs(x) > std::abs(ref)) ref = x;
  if (ref == 0.0) throw Error("mode shape: the wing does not move");
  m.modal /= ref;
  m.bending /= ref;
  m.twist /= ref;
  if (s.model.rigid_dofs == 2) {  // else exactly 0 (not a signed zero from 0 / ref)
    m.plunge /= ref;
    m.pitch /= ref;
  }
}

}  // namespace ccflutter::stability
