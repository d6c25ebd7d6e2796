#include "ccflutter/stability/continuation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "ccflutter/core/error.hpp"

namespace ccflutter::stability {

using Eigen::VectorXcd;
using Eigen::VectorXd;

RootSet FunctionFamily::roots(double, const RationalForm& form) const { return all_roots(form); }

RationalForm RootFamily::form_with_derivative(double t) const {
  RationalForm f = form(t);
  const double h = 1e-5 * std::max(std::abs(t), 1.0);
  const RationalForm a = form(t - h), b = form(t + h);
  if (a.poles.size() != f.poles.size() || b.poles.size() != f.poles.size())
    throw NumericalError("form_with_derivative: the family's poles change in number");
  FormDerivative d;
  d.M = (b.M - a.M) / (2 * h);
  d.C = (b.C - a.C) / (2 * h);
  d.K = (b.K - a.K) / (2 * h);
  for (std::size_t j = 0; j < f.poles.size(); ++j) {
    d.poles.push_back((b.poles[j] - a.poles[j]) / (2 * h));
    d.Q.push_back((b.Q[j] - a.Q[j]) / (2 * h));
  }
  f.derivative = std::move(d);
  return f;
}

void ContinuationCounts::add(const ContinuationCounts& o) {
  knots += o.knots;
  rejected += o.rejected;
  eigen_steps += o.eigen_steps;
  eigen_solves += o.eigen_solves;
  newton_solves += o.newton_solves;
  pair_solves += o.pair_solves;
  evaluations += o.evaluations;
  transitions += o.transitions;
}

namespace {

constexpr double kUnbounded = std::numeric_limits<double>::infinity();
/// Growth and shrink limits of the step per knot.
constexpr double kMaxGrowth = 2.0, kMinShrink = 0.2;
/// Consecutive rejections after which the eigen path takes the step.
constexpr int kMaxRejections = 8;
/// A corrected root whose vector correlates less than this with the prediction is a jump.
constexpr double kMinMac = 0.5;

bool pair_like(const TrackedRoot& r) { return r.kind() != RootKind::Real; }

/// z with its largest component turned real, then its real part: the real vector a complex
/// pair's vector tends to where the pair meets the real axis.
VectorXcd realified(const VectorXcd& z) {
  Eigen::Index k = 0;
  z.cwiseAbs().maxCoeff(&k);
  const double magnitude = std::abs(z(k));
  if (!(magnitude > 0)) return z;
  VectorXcd r = (z * (std::abs(z(k)) / z(k))).real().cast<Complex>();
  return r / r.norm();
}

/// A tracked root from its pair coordinates, vectors from `like`.
TrackedRoot from_pair(double center, double discriminant, const TrackedRoot& like) {
  TrackedRoot r;
  const auto [upper, lower] = pair_roots(center, discriminant);
  r.p = upper;
  if (discriminant >= 0) {
    r.has_partner = true;
    r.partner = lower;
    r.z = like.kind() == RootKind::Oscillatory ? realified(like.z) : like.z;
    r.partner_z = like.has_partner ? like.partner_z : r.z;
  } else {
    r.z = like.z;
  }
  return r;
}

/// Every root of mode i and its conjugates (the roots another mode must keep away from).
void mode_roots(const TrackedRoot& r, std::vector<Complex>& out) {
  out.push_back(r.p);
  if (r.p.imag() != 0.0) out.push_back(std::conj(r.p));
  if (r.has_partner) out.push_back(r.partner);
}

/// Prediction error of a corrected root in root-position terms: for pair coordinates the error
/// in d is turned into a root distance by 2 sqrt|d| (capped near a double root).
double prediction_error(const TrackedRoot& predicted, const TrackedRoot& got, double scale) {
  if (pair_like(predicted) && pair_like(got)) {
    const double dm = std::abs(got.center() - predicted.center());
    const double dd = std::abs(got.discriminant() - predicted.discriminant());
    const double separation =
        2.0 * std::sqrt(std::abs(got.discriminant())) + 0.1 * std::abs(got.p) + scale;
    return dm + dd / separation;
  }
  double e = std::abs(got.p - predicted.p);
  if (predicted.has_partner && got.has_partner) e = std::max(e, std::abs(got.partner - predicted.partner));
  return e;
}

}  // namespace

Continuation::Continuation(const RootFamily& family, ContinuationOptions options,
                           TrackingOptions tracking)
    : family_(family), options_(options), tracker_(tracking, 1e3 * options.scale) {}

// ------------------------------------------------------------------ prediction

namespace {

/// First-order prediction of a root from one knot at t0 (constant without a slope).
TrackedRoot taylor(const TrackedRoot& r, double t0, double t) {
  const double h = r.has_derivative ? t - t0 : 0.0;
  if (pair_like(r))
    return from_pair(r.center() + r.center_slope() * h, r.discriminant() + r.discriminant_slope() * h, r);
  TrackedRoot out = r;
  out.p = (r.p + r.dp * h).real();
  out.partner = (r.partner + r.dpartner * h).real();
  out.has_derivative = false;
  return out;
}

}  // namespace

TrackState Continuation::predict(const TrackState& a, const TrackState* b, double t) const {
  TrackState s;
  s.t = t;
  s.notes = a.notes;
  s.confidence = a.confidence;
  s.flagged = a.flagged;
  for (std::size_t i = 0; i < a.roots.size(); ++i) {
    const TrackedRoot& ra = a.roots[i];
    const TrackedRoot* rb = b ? &b->roots[i] : nullptr;
    const bool slopes = rb && ra.has_derivative && rb->has_derivative;
    // The vectors of the knot nearer t.
    const bool b_nearer = rb && std::abs(t - b->t) < std::abs(t - a.t);
    const TrackedRoot& near = b_nearer ? *rb : ra;
    if (slopes && pair_like(ra) && pair_like(*rb)) {
      // Pair coordinates are smooth through a split: Hermite in m and d.
      const double m =
          Hermite{a.t, b->t, ra.center(), rb->center(), ra.center_slope(), rb->center_slope()}.value(t);
      const double d = Hermite{a.t, b->t, ra.discriminant(), rb->discriminant(),
                               ra.discriminant_slope(), rb->discriminant_slope()}.value(t);
      s.roots.push_back(from_pair(m, d, near));
    } else if (slopes && ra.kind() == rb->kind()) {
      TrackedRoot r = near;
      r.p = hermite(a.t, ra.p, ra.dp, b->t, rb->p, rb->dp, t).real();
      if (ra.has_partner)
        r.partner = hermite(a.t, ra.partner, ra.dpartner, b->t, rb->partner, rb->dpartner, t).real();
      r.has_derivative = false;
      s.roots.push_back(std::move(r));
    } else {
      // One knot, or roots of different kinds: from the nearer knot alone.
      s.roots.push_back(b_nearer ? taylor(*rb, b->t, t) : taylor(ra, a.t, t));
    }
  }
  return s;
}

// ------------------------------------------------------------------ correction

namespace {

struct Solved {
  TrackedRoot root;
  NewtonRoot newton[2];  // reported, partner (left vectors for the slopes)
  bool slopes_possible = false;
};

}  // namespace

std::optional<TrackState> Continuation::correct(const TrackState& predicted,
                                                const RationalForm& form,
                                                bool slopes, int mode) const {
  const double scale = options_.scale;
  TrackState s = predicted;
  s.notes = form.notes;
  for (std::size_t i = 0; i < predicted.roots.size(); ++i) {
    if (mode >= 0 && static_cast<int>(i) != mode) continue;
    const TrackedRoot& pr = predicted.roots[i];
    const double max_move = 0.5 * std::abs(pr.p) + scale;
    Solved out;
    bool ok = false;
    if (pr.kind() == RootKind::Oscillatory) {
      ++counts_.newton_solves;
      const NewtonRoot r = newton_root(form, pr.p, pr.z, {false, max_move, 12, scale, slopes});
      if (r.converged() && !is_real_root(r.p, scale) &&
          r.p.imag() > 1e-6 * (std::abs(r.p) + scale)) {
        out.root = TrackedRoot::single(r.p, r.z, r.residual);
        out.newton[0] = r;
        ok = true;
      }
    } else if (pr.kind() == RootKind::RealPair) {
      counts_.newton_solves += 2;
      const double apart = pr.p.real() - pr.partner.real();
      const double move = std::min(max_move, 0.5 * apart);
      const NewtonRoot r1 = newton_root(form, pr.p, pr.z, {true, move, 12, scale, slopes});
      const NewtonRoot r2 = newton_root(form, pr.partner, pr.partner_z, {true, move, 12, scale, slopes});
      if (r1.converged() && r2.converged() &&
          std::abs(r1.p.real() - r2.p.real()) > 0.25 * apart) {
        const bool swap = r2.p.real() > r1.p.real();
        const NewtonRoot& hi = swap ? r2 : r1;
        const NewtonRoot& lo = swap ? r1 : r2;
        out.root = TrackedRoot::real_pair(hi.p, hi.z, lo.p, lo.z, hi.residual);
        out.newton[0] = hi;
        out.newton[1] = lo;
        ok = true;
      }
    } else {
      ++counts_.newton_solves;
      const NewtonRoot r = newton_root(form, pr.p, pr.z, {true, max_move, 12, scale, slopes});
      if (r.converged()) {
        out.root = TrackedRoot::single(r.p, r.z, r.residual);
        out.newton[0] = r;
        ok = true;
      }
    }
    if (!ok && pair_like(pr)) {
      // Near the real axis: the pair as a whole.
      ++counts_.pair_solves;
      const RootPair pair = solve_pair(form, pr.center(), scale, max_move);
      if (pair.converged() && pair.polished) {
        if (pair.discriminant > 0) {
          const NewtonRoot& hi = pair.roots[0];
          const NewtonRoot& lo = pair.roots[1];
          out.root = TrackedRoot::real_pair(hi.p, hi.z, lo.p, lo.z, hi.residual);
          out.newton[0] = hi;
          out.newton[1] = lo;
        } else {
          const NewtonRoot& r = pair.roots[0];
          out.root = TrackedRoot::single(r.p, r.z, r.residual);
          out.newton[0] = r;
        }
        ok = true;
      } else if (pair.converged()) {
        // Within rounding of a double root: the roots of the quadratic model (no slopes).
        out.root = from_pair(pair.center, pair.discriminant, pr);
        out.root.residual = rational_residual(form, out.root.p, out.root.z);
        s.roots[i] = out.root;
        continue;
      }
    }
    if (!ok) return std::nullopt;
    if (slopes) {
      out.root.dp = root_derivative(form, out.newton[0]);
      if (out.root.has_partner) out.root.dpartner = root_derivative(form, out.newton[1]);
      out.root.has_derivative = std::isfinite(std::abs(out.root.dp)) && std::isfinite(std::abs(out.root.dpartner));
    }
    s.roots[i] = std::move(out.root);
  }
  return s;
}

TrackState Continuation::eigen_step(const TrackState& from, const TrackState* before, double t,
                                    const RationalForm& form) const {
  const RootEvaluator eval = [&](double at) {
    ++counts_.eigen_solves;
    return at == t ? family_.roots(t, form) : family_.roots(at, family_.form(at));
  };
  TrackState s = tracker_.advance(eval, from, before, t);
  s.t = t;
  s.notes = form.notes;
  s.eigen = true;
  // Polish every root on the rational form; the slopes from its left and right vectors.
  const double scale = options_.scale;
  const bool slopes = form.derivative.has_value();
  for (auto& r : s.roots) {
    const auto polish = [&](Complex& p, VectorXcd& z, Complex& dp) {
      const NewtonRoot n = newton_root(form, p, z,
                                       {p.imag() == 0.0, 1e-6 * (std::abs(p) + scale), 8, scale, slopes});
      ++counts_.newton_solves;
      if (!n.converged()) {
        dp = kUnbounded;
        return rational_residual(form, p, z);
      }
      p = n.p;
      z = n.z;
      dp = slopes ? root_derivative(form, n) : kUnbounded;
      return n.residual;
    };
    r.residual = polish(r.p, r.z, r.dp);
    if (r.has_partner) polish(r.partner, r.partner_z, r.dpartner);
    r.has_derivative = std::isfinite(std::abs(r.dp)) && (!r.has_partner || std::isfinite(std::abs(r.dpartner)));
    if (!r.has_derivative) r.dp = r.dpartner = 0.0;
  }
  return s;
}

// ------------------------------------------------------------------ step acceptance

bool Continuation::acceptable(const TrackState& from, const TrackState& predicted,
                              const TrackState& got, const RationalForm& form, double* ratio) const {
  const double scale = options_.scale;
  const int m = static_cast<int>(got.roots.size());
  bool ok = true;
  double worst = 0.0;
  std::vector<std::vector<Complex>> roots(m);
  for (int i = 0; i < m; ++i) mode_roots(got.roots[i], roots[i]);
  for (int i = 0; i < m; ++i) {
    const TrackedRoot& r = got.roots[i];
    const TrackedRoot& pr = predicted.roots[i];
    if (!r.has_derivative) ok = false;
    // Distance to every other mode's roots and to the aerodynamic poles.
    double distance = kUnbounded;
    for (int k = 0; k < m; ++k) {
      if (k == i) continue;
      for (Complex a : roots[i])
        for (Complex b : roots[k]) distance = std::min(distance, std::abs(a - b));
    }
    for (double pole : form.poles)
      for (Complex a : roots[i]) distance = std::min(distance, std::abs(a - pole));
    const double error = prediction_error(pr, r, scale);
    // Relative to the size of the mode's roots (of the pair, for a real pair: its larger root may
    // pass through zero).
    const double size = std::max(std::abs(r.p), r.has_partner ? std::abs(r.partner) : 0.0);
    const double tolerance = options_.accuracy * (size + scale);
    const double safe = options_.safety * distance;
    worst = std::max({worst, error / tolerance, error / safe});
    if (!(error <= tolerance && error <= safe)) ok = false;
    if (mac(r.z, from.roots[i].kind() == r.kind() ? from.roots[i].z : pr.z) < kMinMac) ok = false;
    // A pair changing between complex and real must do it once inside the step, where the
    // Hermite model of its discriminant changes sign; two changes are resolved by smaller steps.
    const TrackedRoot& ra = from.roots[i];
    if (pair_like(ra) && pair_like(r) && ra.has_derivative && r.has_derivative) {
      const Hermite d{from.t, got.t, ra.discriminant(), r.discriminant(), ra.discriminant_slope(),
                      r.discriminant_slope()};
      int changes = 0;
      double previous = d.f0;
      for (double x : d.stationary_points()) {
        const double v = d.value(x);
        if ((v < 0) != (previous < 0)) ++changes;
        previous = v;
      }
      if ((d.f1 < 0) != (previous < 0)) ++changes;
      if (changes > 1) ok = false;
    }
    // Also the real/oscillatory class may not change on the Newton path (only the eigen path
    // can decide that a single real root joined an untracked one).
    if (!pair_like(ra) && pair_like(r) && !got.eigen) ok = false;
  }
  *ratio = worst;
  return ok;
}

// ------------------------------------------------------------------ the continuation

std::vector<TrackState> Continuation::run(TrackState start) {
  const ContinuationOptions& o = options_;
  const double range = o.t_end - o.t_begin;
  std::vector<TrackState> knots;
  {
    start.t = o.t_begin;
    const RationalForm form = family_.form_with_derivative(o.t_begin);
    auto polished = correct(start, form, true, -1);
    bool ok = polished.has_value();
    if (ok)
      for (const auto& r : polished->roots) ok = ok && r.has_derivative;
    TrackState s = ok ? std::move(*polished) : eigen_step(start, nullptr, o.t_begin, form);
    if (!ok) ++counts_.eigen_steps;
    if (o.parity) s.parity = zero_crossing_sign(form);
    knots.push_back(std::move(s));
  }
  if (!(range > 0)) return knots;
  double t = o.t_begin;
  double h = std::min(o.max_step, 0.01 * range);
  int rejections = 0;
  while (t < o.t_end) {
    if (static_cast<int>(knots.size()) > o.max_knots)
      throw NumericalError(fmt::format(
          "root continuation needed more than {} steps from {} to {} (stopped at {})", o.max_knots,
          o.t_begin, o.t_end, t));
    const TrackState& last = knots.back();
    const TrackState* before = knots.size() >= 2 ? &knots[knots.size() - 2] : nullptr;
    h = std::min(h, o.max_step);
    // A split or join predicted inside the step: step to its mirror image, so that the pair
    // lands as far on the other side as it was before (well separated, predictable).
    for (const auto& r : last.roots) {
      if (!pair_like(r) || !r.has_derivative) continue;
      const double d = r.discriminant(), dd = r.discriminant_slope();
      if (dd == 0 || (d + dd * h < 0) == (d < 0)) continue;
      const double to_transition = -d / dd;
      if (to_transition > 0) h = std::min(h, std::max(2.0 * to_transition, 2.0 * o.min_step));
    }
    if (t + h >= o.t_end - 1e-9 * range) h = o.t_end - t;
    const double tb = t + h;
    const RationalForm form = family_.form_with_derivative(tb);
    const TrackState predicted = predict(last, before, tb);
    std::optional<TrackState> got;
    if (o.eigen_every_step)
      got = eigen_step(last, before, tb, form);
    else
      got = correct(predicted, form, true, -1);
    double ratio = kUnbounded;
    bool ok = got && acceptable(last, predicted, *got, form, &ratio);
    const bool forced = !ok && (rejections + 1 >= kMaxRejections || h <= o.min_step);
    if (forced && !o.eigen_every_step) {
      got = eigen_step(last, before, tb, form);
      ++counts_.eigen_steps;
      ok = true;
    } else if (forced) {
      ok = true;  // the full solver's match is the answer at the minimum step
    }
    if (!ok) {
      ++counts_.rejected;
      ++rejections;
      const double shrink = std::isfinite(ratio) ? 0.9 * std::pow(ratio, -0.25) : 0.5;
      h = std::max(h * std::clamp(shrink, kMinShrink, 0.5), 0.5 * o.min_step);
      continue;
    }
    TrackState s = std::move(*got);
    s.t = tb;
    if (!s.eigen) {
      // Confidence: the prediction error against the distance to the nearest other root.
      for (std::size_t i = 0; i < s.roots.size(); ++i) {
        double distance = kUnbounded;
        std::vector<Complex> mine, other;
        mode_roots(s.roots[i], mine);
        for (std::size_t k = 0; k < s.roots.size(); ++k)
          if (k != i) mode_roots(s.roots[k], other);
        for (double pole : form.poles) other.push_back(pole);
        for (Complex a : mine)
          for (Complex b : other) distance = std::min(distance, std::abs(a - b));
        const double e = prediction_error(predicted.roots[i], s.roots[i], o.scale);
        s.confidence[i] = std::clamp(1.0 - e / distance, 0.0, 1.0);
        s.flagged[i] = 0;
      }
    }
    if (o.parity) s.parity = zero_crossing_sign(form);
    // Count the pairs that split or joined in the step.
    for (std::size_t i = 0; i < s.roots.size(); ++i)
      if ((s.roots[i].kind() == RootKind::Oscillatory) != (last.roots[i].kind() == RootKind::Oscillatory))
        ++counts_.transitions;
    const double growth = std::isfinite(ratio) && ratio > 0
                              ? 0.9 * std::pow(ratio, before ? -0.25 : -0.5)
                              : kMaxGrowth;
    h *= std::clamp(growth, 1.0, kMaxGrowth);
    if (s.eigen) h = std::max(h, 4.0 * o.min_step);
    rejections = 0;
    t = tb;
    knots.push_back(std::move(s));
    ++counts_.knots;
  }
  return knots;
}

// ------------------------------------------------------------------ between knots

std::optional<TrackState> Continuation::evaluate(const TrackState& a, const TrackState& b, double t,
                                                 int mode, bool slopes) const {
  ++counts_.evaluations;
  if (t == a.t && (!slopes || a.roots.empty() || a.roots.front().has_derivative)) return a;
  if (t == b.t && (!slopes || b.roots.empty() || b.roots.front().has_derivative)) return b;
  const RationalForm form = slopes ? family_.form_with_derivative(t) : family_.form(t);
  const TrackState predicted = predict(a, &b, t);
  std::optional<TrackState> got;
  if (!options_.eigen_every_step) got = correct(predicted, form, slopes, mode);
  if (!got) {
    TrackState e = eigen_step(predicted, nullptr, t, form);
    if (!slopes)
      for (auto& r : e.roots) r.has_derivative = false;
    got = std::move(e);
  }
  got->t = t;
  return got;
}

std::optional<double> Continuation::transition(const TrackState& a, const TrackState& b, int mode,
                                               double tolerance, double* center) const {
  const TrackedRoot& ra = a.roots[mode];
  const TrackedRoot& rb = b.roots[mode];
  const double scale = options_.scale;
  const auto discriminant_at = [&](double t, double* m) -> Sample {
    // The pair at t, seeded by the linear interpolation of the centres.
    const double w = (t - a.t) / (b.t - a.t);
    const double seed = (1 - w) * ra.center() + w * rb.center();
    const RationalForm form = family_.form(t);
    ++counts_.pair_solves;
    const RootPair pair =
        solve_pair(form, seed, scale, std::abs(ra.center() - rb.center()) + std::abs(seed) + scale);
    Sample s{t, pair.discriminant, std::numeric_limits<double>::quiet_NaN(), pair.converged()};
    if (m) *m = pair.center;
    return s;
  };
  const auto end_sample = [&](const TrackState& k, const TrackedRoot& r) {
    if (pair_like(r)) return Sample{k.t, r.discriminant(), std::numeric_limits<double>::quiet_NaN(), true};
    return discriminant_at(k.t, nullptr);
  };
  const Sample sa = end_sample(a, ra), sb = end_sample(b, rb);
  if (!sa.ok || !sb.ok) return std::nullopt;
  const ScalarZero z = find_zero([&](double t) { return discriminant_at(t, nullptr); }, sa, sb,
                                 tolerance, 200);
  if (z.status != Convergence::Converged) return std::nullopt;
  double m = z.at.x == sa.x ? ra.center() : (z.at.x == sb.x ? rb.center() : 0.0);
  if (z.at.x != sa.x && z.at.x != sb.x) discriminant_at(z.x, &m);
  if (center) *center = m;
  return z.x;
}

}  // namespace ccflutter::stability
