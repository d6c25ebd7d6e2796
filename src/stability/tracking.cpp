#include "ccflutter/stability/tracking.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ccflutter/core/error.hpp"
#include "ccflutter/stability/assignment.hpp"

namespace ccflutter::stability {

double mac(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) {
  const double na = a.squaredNorm(), nb = b.squaredNorm();
  if (na == 0 || nb == 0) return 0.0;
  return std::norm(a.dot(b)) / (na * nb);
}

double damping_ratio(std::complex<double> p) {
  const double r = std::abs(p);
  return r == 0 ? 0.0 : -p.real() / r;
}

TrackedRoot TrackedRoot::single(std::complex<double> p, Eigen::VectorXcd z, double residual) {
  TrackedRoot r;
  r.p = p;
  r.z = std::move(z);
  r.residual = residual;
  return r;
}

TrackedRoot TrackedRoot::real_pair(std::complex<double> p, Eigen::VectorXcd z,
                                   std::complex<double> partner, Eigen::VectorXcd partner_z,
                                   double residual) {
  TrackedRoot r = single(p, std::move(z), residual);
  r.has_partner = true;
  r.partner = partner;
  r.partner_z = std::move(partner_z);
  return r;
}

RootKind TrackedRoot::kind() const {
  if (p.imag() != 0.0) return RootKind::Oscillatory;
  return has_partner ? RootKind::RealPair : RootKind::Real;
}

double TrackedRoot::center() const {
  return has_partner ? 0.5 * (p.real() + partner.real()) : p.real();
}

double TrackedRoot::discriminant() const {
  if (has_partner) return std::pow(0.5 * (p.real() - partner.real()), 2);
  return -p.imag() * p.imag();
}

double TrackedRoot::center_slope() const {
  return has_partner ? 0.5 * (dp.real() + dpartner.real()) : dp.real();
}

double TrackedRoot::discriminant_slope() const {
  if (has_partner) return 0.5 * (p.real() - partner.real()) * (dp.real() - dpartner.real());
  return -2.0 * p.imag() * dp.imag();
}

std::pair<std::complex<double>, std::complex<double>> pair_roots(double center, double discriminant) {
  const double half = std::sqrt(std::abs(discriminant));
  if (discriminant < 0) return {{center, half}, {center, -half}};
  return {center + half, center - half};
}

ModeTracker::ModeTracker(TrackingOptions options, double frequency_scale)
    : options_(options), scale_floor_(1e-3 * std::max(frequency_scale, 1e-9)) {}

double ModeTracker::cost(const TrackedRoot& predicted, const Candidate& c) const {
  const double scale = std::max(std::abs(predicted.p), scale_floor_);
  return (1.0 - mac(predicted.z, c.z)) + std::abs(c.p - predicted.p) / scale;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A real root farther than this (in cost) is not the partner of a split pair.
constexpr double kPartnerCost = 2.0;

}  // namespace

TrackState ModeTracker::assign(const RootSet& roots, double t,
                               const std::vector<TrackedRoot>& predicted) const {
  // One assignment slot per mode, two for a mode that is a split real pair (both its roots are
  // predicted and matched, so the less stable one can be reported without losing the other).
  struct Slot {
    int mode;
    TrackedRoot guess;
  };
  std::vector<Slot> slots;
  for (int i = 0; i < static_cast<int>(predicted.size()); ++i) {
    slots.push_back({i, predicted[i]});
    if (predicted[i].has_partner)
      slots.push_back({i, TrackedRoot::single(predicted[i].partner, predicted[i].partner_z)});
  }
  const int count = static_cast<int>(roots.candidates.size());
  // A partner slot may stay empty (its pair merged back into one oscillatory root): one dummy
  // column per partner slot, at the partner cost; other slots cannot take it.
  std::vector<int> partner_slot;
  for (std::size_t k = 0; k < slots.size(); ++k)
    if (k > 0 && slots[k].mode == slots[k - 1].mode) partner_slot.push_back(static_cast<int>(k));
  const int partners = static_cast<int>(partner_slot.size());
  if (count + partners < static_cast<int>(slots.size()))
    throw NumericalError("fewer roots than tracked modes; the state matrix lost structural roots");
  Eigen::MatrixXd cost_matrix(slots.size(), count + partners);
  cost_matrix.rightCols(partners).setConstant(1e300);
  for (std::size_t k = 0; k < slots.size(); ++k)
    for (int j = 0; j < count; ++j) cost_matrix(k, j) = cost(slots[k].guess, roots.candidates[j]);
  for (int d = 0; d < partners; ++d) cost_matrix(partner_slot[d], count + d) = kPartnerCost;
  std::vector<int> chosen = solve_assignment(cost_matrix);
  for (int& j : chosen)
    if (j >= count) j = -1;  // an empty partner slot

  TrackState s;
  s.t = t;
  s.notes = roots.notes;
  std::vector<char> taken(count, 0);
  for (int j : chosen)
    if (j >= 0) taken[j] = 1;
  for (int i = 0; i < static_cast<int>(predicted.size()); ++i) {
    std::vector<int> mine;  // slot indices of mode i (an empty partner slot is dropped)
    for (std::size_t k = 0; k < slots.size(); ++k)
      if (slots[k].mode == i && chosen[k] >= 0) mine.push_back(static_cast<int>(k));
    int slot = mine[0], partner = -1;
    const Candidate* c = &roots.candidates[chosen[slot]];
    if (mine.size() == 2) {
      const Candidate* q = &roots.candidates[chosen[mine[1]]];
      // Report the less stable of the two; it keeps the other as partner only while both are
      // real (an oscillatory one means that root joined another pair: the split pair is gone).
      if (q->p.real() > c->p.real()) {
        std::swap(c, q);
        slot = mine[1];
      }
      if (c->is_real() && q->is_real()) partner = static_cast<int>(q - roots.candidates.data());
    } else if (c->is_real()) {
      // Just split: the other real root of the pair is the closest free real root like it.
      double best = kPartnerCost;
      for (int j = 0; j < count; ++j)
        if (!taken[j] && roots.candidates[j].is_real() && cost_matrix(slot, j) < best &&
            mac(c->z, roots.candidates[j].z) > 0.8) {
          best = cost_matrix(slot, j);
          partner = j;
        }
      if (partner >= 0) {
        taken[partner] = 1;
        const Candidate* q = &roots.candidates[partner];
        if (q->p.real() > c->p.real()) {
          partner = static_cast<int>(c - roots.candidates.data());
          c = q;
        }
      }
    }
    TrackedRoot r = TrackedRoot::single(c->p, c->z, c->residual);
    r.has_partner = partner >= 0;
    if (partner >= 0) {
      r.partner = roots.candidates[partner].p;
      r.partner_z = roots.candidates[partner].z;
    }
    const int reported = static_cast<int>(c - roots.candidates.data());
    // Confidence: 1 - best / runner-up, the runner-up excluding the mode's own partner.
    double runner_up = kInf;
    for (int j = 0; j < count; ++j)
      if (j != reported && j != partner) runner_up = std::min(runner_up, cost_matrix(slot, j));
    const double best = cost_matrix(slot, reported);
    s.confidence.push_back(runner_up == kInf || runner_up <= 0 ? 1.0
                                                               : std::max(0.0, 1.0 - best / runner_up));
    s.flagged.push_back(0);
    s.roots.push_back(std::move(r));
  }
  return s;
}

TrackState ModeTracker::match(const RootSet& roots, double t, const TrackState& prev,
                              const TrackState* prev2) const {
  std::vector<TrackedRoot> predicted = prev.roots;
  if (prev2 && prev.t != prev2->t) {
    const double f = (t - prev.t) / (prev.t - prev2->t);
    for (std::size_t i = 0; i < predicted.size(); ++i) {
      std::complex<double> p = prev.roots[i].p + (prev.roots[i].p - prev2->roots[i].p) * f;
      if (p.imag() < 0) p = {p.real(), 0.0};  // candidates live in the upper half plane
      predicted[i].p = p;
      if (prev.roots[i].has_partner && prev2->roots[i].has_partner)
        predicted[i].partner = prev.roots[i].partner +
                               (prev.roots[i].partner - prev2->roots[i].partner) * f;
    }
  }
  return assign(roots, t, predicted);
}

TrackState ModeTracker::advance(const RootEvaluator& eval, const TrackState& prev,
                                const TrackState* prev2, double t) const {
  // Recursive bisection of [prev.t, t] while any match is ambiguous.
  std::function<TrackState(const TrackState&, const TrackState*, double, int)> go =
      [&](const TrackState& a, const TrackState* a_prev, double tb, int depth) -> TrackState {
    TrackState b = match(eval(tb), tb, a, a_prev);
    const double worst = *std::min_element(b.confidence.begin(), b.confidence.end());
    if (worst >= options_.min_confidence) return b;
    if (depth >= options_.max_halvings) {
      for (std::size_t i = 0; i < b.confidence.size(); ++i)
        b.flagged[i] = b.confidence[i] < options_.min_confidence ? 1 : 0;
      return b;
    }
    const double tm = 0.5 * (a.t + tb);
    const TrackState m = go(a, a_prev, tm, depth + 1);
    return go(m, &a, tb, depth + 1);
  };
  return go(prev, prev2, t, 0);
}

TrackState ModeTracker::start(const RootSet& roots, double t,
                              const std::vector<std::pair<double, int>>& expected,
                              int near_zero_modes, int modal_dofs) const {
  std::vector<TrackedRoot> predicted;
  for (const auto& [omega, index] : expected) {
    Eigen::VectorXcd e = Eigen::VectorXcd::Zero(modal_dofs);
    e(index) = 1.0;
    predicted.push_back(TrackedRoot::single({0.0, omega}, e));
  }
  TrackState s = assign(roots, t, predicted);
  if (near_zero_modes == 0) return s;

  // The short period emerges from the double zero root of the free rigid body.
  std::vector<int> free;
  for (int j = 0; j < static_cast<int>(roots.candidates.size()); ++j) {
    bool used = false;
    for (const auto& r : s.roots) used = used || r.p == roots.candidates[j].p;
    if (!used) free.push_back(j);
  }
  std::sort(free.begin(), free.end(), [&](int a, int b) {
    return std::abs(roots.candidates[a].p) < std::abs(roots.candidates[b].p);
  });
  if (static_cast<int>(free.size()) < near_zero_modes)
    throw NumericalError("no roots left for the rigid-body modes");
  for (int k = 0; k < near_zero_modes; ++k) {
    const Candidate& c = roots.candidates[free[k]];
    TrackedRoot r = TrackedRoot::single(c.p, c.z, c.residual);
    if (c.is_real() && k + 1 < static_cast<int>(free.size()) &&
        roots.candidates[free[k + 1]].is_real()) {
      const Candidate& q = roots.candidates[free[k + 1]];
      r.has_partner = true;
      if (q.p.real() > c.p.real()) r = TrackedRoot::real_pair(q.p, q.z, c.p, c.z, q.residual);
      else {
        r.partner = q.p;
        r.partner_z = q.z;
      }
    }
    s.roots.insert(s.roots.begin() + k, r);
    s.confidence.insert(s.confidence.begin() + k, 1.0);
    s.flagged.insert(s.flagged.begin() + k, 0);
  }
  return s;
}

}  // namespace ccflutter::stability
