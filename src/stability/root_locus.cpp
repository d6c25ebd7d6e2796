#include "ccflutter/stability/root_locus.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ccflutter/core/error.hpp"

namespace ccflutter::stability {

namespace {

double frequency_scale(const AeroelasticModel& m) {
  const Eigen::VectorXd w = m.natural_frequencies();
  double scale = 0;
  for (int i = m.rigid_modes(); i < w.size(); ++i) scale = scale == 0 ? w(i) : std::min(scale, w(i));
  return scale > 0 ? scale : 1.0;
}

}  // namespace

RootLocus::RootLocus(const AeroelasticModel& model, std::vector<double> velocities)
    : model_(model),
      velocities_(std::move(velocities)),
      neutral_(neutral_subspace(model)),
      tracker_(model.definition().tracking, frequency_scale(model)),
      fast_(model.definition().solver == SolverKind::Reduced) {
  if (velocities_.empty()) throw Error("no airspeeds to analyse");
  eval_ = [this](double v) { return solve_roots(model_.modal_system(v), v, neutral_); };

  const auto& modes = model.structure().basis.modes;
  const int rigid = model.rigid_modes(), n = model.modes();
  std::vector<std::pair<double, int>> expected;
  if (rigid > 0) {
    labels_.push_back("SP");
    natural_.push_back(0.0);
  }
  for (int i = rigid; i < n; ++i) {
    expected.emplace_back(modes[i].frequency, i);
    labels_.push_back(modes[i].label);
    natural_.push_back(modes[i].frequency);
  }

  // Start from the in-vacuo modes: continue the air density from ~0 to its value at V0.
  const double v0 = velocities_.front();
  const RootEvaluator by_density = [this, v0](double log_factor) {
    return solve_roots(model_.modal_system(v0, std::pow(10.0, log_factor)), v0, neutral_);
  };
  double t = -kContinuationDecades;
  TrackState s = tracker_.start(by_density(t), t, expected, rigid > 0 ? 1 : 0, n);
  while (t < 0) {
    // Quarter decades: the short period grows like sqrt(density) from zero, by 1.33 a step.
    t = std::min(0.0, t + kContinuationStep);
    const auto form = rational_form(model_.modal_system(v0, std::pow(10.0, t)));
    s = step(s, nullptr, t, *form, -1, by_density);
  }
  s.t = v0;
  {
    const ModalSystem system = model_.modal_system(v0);
    const auto form = rational_form(system);
    if (!form) throw NumericalError("the aerodynamic state matrix is not diagonal");
    polish(s, *form);
    parity_.push_back(stability::zero_crossing_sign(*form, v0, neutral_));
  }
  states_.push_back(std::move(s));
  for (std::size_t k = 1; k < velocities_.size(); ++k) {
    const TrackState* before = k >= 2 ? &states_[k - 2] : nullptr;
    const ModalSystem system = model_.modal_system(velocities_[k]);
    const auto form = rational_form(system);
    states_.push_back(step(states_[k - 1], before, velocities_[k], *form, -1, eval_));
    parity_.push_back(stability::zero_crossing_sign(*form, velocities_[k], neutral_));
  }
}

bool RootLocus::zero_crossing_sign(double v) const {
  return stability::zero_crossing_sign(*rational_form(model_.modal_system(v)), v, neutral_);
}

void RootLocus::polish(TrackState& s, const RationalForm& form) const {
  for (auto& r : s.roots) {
    polish_root(form, r.p, r.z);
    if (r.has_partner) polish_root(form, r.partner, r.partner_z);
  }
}

TrackState RootLocus::step(const TrackState& prev, const TrackState* prev2, double v,
                           const RationalForm& form, int mode, const RootEvaluator& eval) const {
  if (fast_) {
    if (auto s = newton_step(prev, prev2, v, form, mode)) return std::move(*s);
  }
  TrackState s = tracker_.advance(eval, prev, prev2, v);
  polish(s, form);
  return s;
}

namespace {

std::complex<double> extrapolate(std::complex<double> now, std::complex<double> before, double t,
                                 double t_now, double t_before) {
  return t_now == t_before ? now : now + (now - before) * ((t - t_now) / (t_now - t_before));
}

}  // namespace

std::optional<TrackState> RootLocus::newton_step(const TrackState& prev, const TrackState* prev2,
                                                 double v, const RationalForm& form,
                                                 int only) const {
  const int m = static_cast<int>(prev.roots.size());
  for (const auto& r : prev.roots)  // near-real pairs: the eigen path sees them split
    if (r.p.imag() != 0.0 && r.p.imag() <= kNewtonMinImag * std::abs(r.p)) return std::nullopt;
  TrackState s;
  s.t = v;
  s.notes = form.notes;
  const double floor = 1e-3 * frequency_scale(model_);
  std::vector<std::complex<double>> predicted(m);
  // One Newton solve per root: complex for an oscillatory root, real for a real one (and for
  // both roots of a split pair, which then reports the larger).
  const auto solve = [&](std::complex<double> guess, const Eigen::VectorXcd& z, bool real,
                         NewtonRoot& out) {
    out = newton_root(form, guess, z, real, 0.5 * std::abs(guess) + floor);
    if (!out.converged || mac(out.z, z) < kNewtonMinMac) return false;
    return real || out.p.imag() > kNewtonMinImag * std::abs(out.p);
  };
  for (int i = 0; i < m; ++i) {
    const TrackedRoot& a = prev.roots[i];
    const bool real = a.p.imag() == 0.0;
    predicted[i] = prev2 ? extrapolate(a.p, prev2->roots[i].p, v, prev.t, prev2->t) : a.p;
    if (real) predicted[i] = predicted[i].real();
    if (only >= 0 && i != only) {  // a query for one mode: the others stay at their prediction
      TrackedRoot t = a;
      t.p = predicted[i];
      s.roots.push_back(std::move(t));
      continue;
    }
    NewtonRoot r;
    if (!solve(predicted[i], a.z, real, r)) return std::nullopt;
    TrackedRoot t{r.p, r.z, false, {}, {}, r.residual};
    if (a.has_partner) {
      const bool paired_before = prev2 && prev2->roots[i].has_partner;
      const std::complex<double> guess =
          paired_before ? extrapolate(a.partner, prev2->roots[i].partner, v, prev.t, prev2->t).real()
                        : a.partner;
      NewtonRoot q;
      if (!solve(guess, a.partner_z, true, q)) return std::nullopt;
      // The pair about to merge (or both solves on one root): the eigen path decides.
      if (std::abs(q.p - r.p) < 0.1 * std::abs(a.p - a.partner)) return std::nullopt;
      t.has_partner = true;
      if (q.p.real() > r.p.real()) {
        t = TrackedRoot{q.p, q.z, true, r.p, r.z, q.residual};
      } else {
        t.partner = q.p;
        t.partner_z = q.z;
      }
    }
    s.roots.push_back(std::move(t));
  }
  // Confidence: the prediction error against the distance to every other known root (other
  // modes and partners, the conjugate, the aerodynamic poles); low means a jump was possible.
  for (int i = 0; i < m; ++i) {
    if (only >= 0 && i != only) {
      s.confidence.push_back(1.0);
      s.flagged.push_back(0);
      continue;
    }
    const auto& r = s.roots[i];
    double distance = r.p.imag() > 0 ? 2.0 * r.p.imag() : std::numeric_limits<double>::infinity();
    if (r.has_partner) distance = std::min(distance, std::abs(r.p - r.partner));
    for (int k = 0; k < m; ++k) {
      if (k == i) continue;
      const auto& o = s.roots[k];
      distance = std::min({distance, std::abs(r.p - o.p), std::abs(r.p - std::conj(o.p))});
      if (o.has_partner) distance = std::min(distance, std::abs(r.p - o.partner));
    }
    for (double pole : form.poles) distance = std::min(distance, std::abs(r.p - pole));
    const double error = std::abs(r.p - predicted[i]);
    const double confidence = error == 0 ? 1.0 : std::max(0.0, 1.0 - error / distance);
    if (confidence < model_.definition().tracking.min_confidence) return std::nullopt;
    s.confidence.push_back(confidence);
    s.flagged.push_back(0);
  }
  return s;
}

TrackedRoot RootLocus::at(int mode, double v) const {
  auto it = std::upper_bound(velocities_.begin(), velocities_.end(), v);
  std::size_t k = it == velocities_.begin() ? 0 : static_cast<std::size_t>(it - velocities_.begin()) - 1;
  if (velocities_[k] == v) return states_[k].roots[mode];
  const TrackState* before = k >= 1 ? &states_[k - 1] : nullptr;
  return step(states_[k], before, v, *rational_form(model_.modal_system(v)), mode, eval_).roots[mode];
}

}  // namespace ccflutter::stability
