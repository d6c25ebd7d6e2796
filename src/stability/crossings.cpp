#include "ccflutter/stability/crossings.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace ccflutter::stability {

namespace {

constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
/// Slope standing for +-infinity at a square-root end (a split): finite, so that brackets of
/// the slope keep their sign.
constexpr double kSteep = 1e300;

bool is_below(double f) { return f < 0.0; }

int slope_sign(double df) {
  if (std::isnan(df)) return 0;
  return df > 0 ? 1 : (df < 0 ? -1 : 0);
}

bool usable_slope(double df) { return std::isfinite(df) && std::abs(df) < 1e100; }

}  // namespace

EventScan scan_events(const std::vector<Sample>& knots, const ScalarFunction& f, double xtol,
                      bool least_wanted) {
  EventScan out;
  if (knots.empty()) return out;
  const ScalarFunction counted = [&](double x) {
    ++out.evaluations;
    Sample s = f(x);
    s.x = x;
    return s;
  };
  const ScalarFunction slope = [&](double x) {
    const Sample s = counted(x);
    return Sample{x, s.df, kUnknown, s.ok && std::isfinite(s.df)};
  };
  const auto clipped_slope = [](const Sample& s) {
    return Sample{s.x, std::clamp(s.df, -kSteep, kSteep), kUnknown, true};
  };
  const auto fail = [&](const std::string& why) {
    if (out.consistent) out.inconsistency = why;
    out.consistent = false;
  };
  // 1. Samples: the knots and the stationary points of the cubic model of each interval; the
  // brackets of the extrema: where the slope changes sign between consecutive samples.
  struct Bracket {
    Sample u, w;
    bool minimum;
    double bound;  ///< rough bound of the extreme value (below a minimum, above a maximum)
  };
  std::vector<Sample> points;
  std::vector<Bracket> brackets;
  for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
    const Sample& A = knots[k];
    const Sample& B = knots[k + 1];
    std::vector<Sample> probe{A};
    if (usable_slope(A.df) && usable_slope(B.df)) {
      const Hermite model{A.x, B.x, A.f, B.f, A.df, B.df};
      for (double x : model.stationary_points()) {
        const Sample s = counted(x);
        if (s.ok) probe.push_back(s);
      }
    }
    probe.push_back(B);
    for (std::size_t i = 0; i + 1 < probe.size(); ++i) {
      const Sample& u = probe[i];
      const Sample& w = probe[i + 1];
      points.push_back(u);
      const int su = slope_sign(u.df), sw = slope_sign(w.df);
      if (su == 0 || sw == 0 || su == sw) continue;
      const double steepest = std::max(std::abs(clipped_slope(u).f), std::abs(clipped_slope(w).f));
      const double reach = 0.5 * (w.x - u.x) * steepest;
      const bool minimum = su < 0;
      brackets.push_back({u, w, minimum,
                          minimum ? std::min(u.f, w.f) - reach : std::max(u.f, w.f) + reach});
    }
  }
  points.push_back(knots.back());
  // 2. Refine an extremum where it may change the sign pattern (a minimum between samples not
  // below zero, a maximum between samples below), or may be the least value when wanted.
  double least = points.front().f;
  for (const Sample& p : points) least = std::min(least, p.f);
  std::vector<const Bracket*> order;
  for (const Bracket& b : brackets) order.push_back(&b);
  std::sort(order.begin(), order.end(), [](const Bracket* a, const Bracket* b) { return a->bound < b->bound; });
  for (const Bracket* b : order) {
    const bool sign_matters = b->minimum ? (!is_below(b->u.f) && !is_below(b->w.f) && is_below(b->bound))
                                         : (is_below(b->u.f) && is_below(b->w.f) && !is_below(b->bound));
    const bool least_matters = least_wanted && b->minimum && b->bound < least;
    if (!sign_matters && !least_matters) continue;
    const ScalarZero z = find_zero(slope, clipped_slope(b->u), clipped_slope(b->w), xtol);
    Sample e = counted(z.x);
    if (!e.ok) {
      fail(fmt::format("the function could not be evaluated at its extremum near {}", z.x));
      continue;
    }
    out.extrema.push_back({e, b->minimum, z.status});
    points.push_back(e);
    least = std::min(least, e.f);
  }
  std::stable_sort(points.begin(), points.end(), [](const Sample& a, const Sample& b) { return a.x < b.x; });
  // 3. Zeros: every sign change between consecutive samples ("below" is f < 0).
  out.least = points.front();
  bool state = is_below(points.front().f);
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const Sample& u = points[i];
    const Sample& w = points[i + 1];
    if (u.f < out.least.f) out.least = u;
    if (is_below(u.f) == is_below(w.f)) continue;
    const ScalarZero z = find_zero(counted, u, w, xtol);
    if (z.status == Convergence::NoBracket || z.status == Convergence::NotFinite)
      fail(fmt::format("no crossing found between {} and {}", u.x, w.x));
    out.zeros.push_back({z.x, is_below(w.f), z.status});
    state = !state;
    if (state != is_below(w.f))
      fail(fmt::format("f({}) = {:.6g} does not match the crossings found before it", w.x, w.f));
  }
  if (points.back().f < out.least.f) out.least = points.back();
  // 4. Independent check: between consecutive zeros f has the sign the zeros say it has.
  for (std::size_t i = 0; i + 1 < out.zeros.size(); ++i) {
    const double a = out.zeros[i].x, b = out.zeros[i + 1].x;
    if (!(b - a > 4 * xtol)) continue;
    const Sample mid = counted(0.5 * (a + b));
    if (mid.ok && mid.f != 0.0 && is_below(mid.f) != out.zeros[i].falling)
      fail(fmt::format("f = {:.6g} at {} between the crossings at {} and {}", mid.f, mid.x, a, b));
  }
  std::sort(out.extrema.begin(), out.extrema.end(),
            [](const EventScan::Extremum& a, const EventScan::Extremum& b) { return a.at.x < b.at.x; });
  return out;
}

namespace {

/// Damping ratio and its slope from a root and dp/dV: zeta = -sigma / |p|,
/// dzeta = -omega (omega dsigma - sigma domega) / |p|^3.
Sample damping_sample(double v, const TrackedRoot& r, double zeta_s) {
  const double sigma = r.p.real(), omega = r.p.imag(), radius = std::abs(r.p);
  Sample s;
  s.x = v;
  s.f = damping_ratio(r.p) + zeta_s;
  s.df = r.has_derivative
             ? -omega * (omega * r.dp.real() - sigma * r.dp.imag()) / (radius * radius * radius)
             : kUnknown;
  s.ok = r.kind() == RootKind::Oscillatory;
  return s;
}

Sample real_sample(double v, const TrackedRoot& r, double scale) {
  Sample s;
  s.x = v;
  s.f = r.p.real() / scale;
  s.df = r.has_derivative ? r.dp.real() / scale : kUnknown;
  s.ok = r.kind() != RootKind::Oscillatory;
  return s;
}

/// A run of knot intervals where a mode is of one class (oscillatory or real), cut at splits.
struct Segment {
  bool oscillatory;
  std::vector<Sample> samples;   ///< knots and split points
  bool starts_at_sweep = false;  ///< begins at the first airspeed
};

/// Which crossing a zero of the event function is.
CrossingKind kind_of(bool oscillatory, bool falling) {
  if (oscillatory) return falling ? CrossingKind::FlutterOnset : CrossingKind::FlutterRecovery;
  return falling ? CrossingKind::DivergenceRecovery : CrossingKind::DivergenceOnset;
}

Crossing make_crossing(const std::string& mode, CrossingKind kind, double v, double frequency,
                       double speed_of_sound, double threshold, bool at_start) {
  Crossing c;
  c.mode = mode;
  c.kind = kind;
  c.velocity = v;
  c.frequency = frequency;
  c.mach = v / speed_of_sound;
  c.damping_threshold = threshold;
  c.at_sweep_start = at_start;
  return c;
}

/// An untracked branch is named after the retained mode that dominates its vector (rigid
/// coordinates belong to the short period).
std::string dominant_label(const RootLocus& locus, const Eigen::VectorXcd& z) {
  Eigen::Index i = 0;
  z.cwiseAbs().maxCoeff(&i);
  // Tracked labels are [SP, elastic...] for an aircraft (coordinates PL, PT, elastic...).
  return locus.labels()[locus.aircraft() ? std::max<Eigen::Index>(0, i - 1) : i];
}

struct ModeEvents {
  std::vector<Crossing> flutter, divergence_start, divergence;
  std::pair<double, double> oscillatory_min{kUnknown, kUnknown};  // (velocity, zeta)
  std::pair<double, double> first_unstable_real{kUnknown, kUnknown};
  std::vector<std::pair<std::size_t, int>> real_zeros_per_interval;  // (knot interval, count)
};

class EventFinder {
 public:
  EventFinder(const RootLocus& locus, double zeta_s, double speed_of_sound, CaseEvents& out)
      : locus_(locus), knots_(locus.knots()), zeta_s_(zeta_s), a_(speed_of_sound), out_(out) {
    const double vmax = std::max(std::abs(knots_.front().t), std::abs(knots_.back().t));
    xtol_ = kCrossingTolerance * vmax;
  }

  void run() {
    const int m = locus_.tracked_modes();
    std::vector<ModeEvents> events(m);
    std::vector<std::vector<int>> real_zeros(m, std::vector<int>(knots_.size(), 0));
    for (int j = 0; j < m; ++j) mode_events(j, events[j], real_zeros[j]);
    // Divergence of untracked branches.
    std::vector<std::string> started;
    for (const auto& e : events)
      for (const auto& c : e.divergence_start) started.push_back(c.mode);
    std::vector<Crossing> untracked_start, untracked;
    start_untracked(started, untracked_start);
    for (std::size_t k = 0; k + 1 < knots_.size(); ++k) {
      int explained = 0;
      for (int j = 0; j < m; ++j) explained += real_zeros[j][k] + partner_sign_changes(k, j);
      const bool flipped = knots_[k].parity != knots_[k + 1].parity;
      if (flipped != (explained % 2 == 1)) untracked_crossing(k, untracked);
    }
    // Output order: flutter by mode, then divergence at the sweep start, then the rest by V.
    for (auto& e : events) out_.crossings.insert(out_.crossings.end(), e.flutter.begin(), e.flutter.end());
    std::vector<Crossing> interior;
    for (auto& e : events) {
      out_.crossings.insert(out_.crossings.end(), e.divergence_start.begin(), e.divergence_start.end());
      interior.insert(interior.end(), e.divergence.begin(), e.divergence.end());
    }
    out_.crossings.insert(out_.crossings.end(), untracked_start.begin(), untracked_start.end());
    interior.insert(interior.end(), untracked.begin(), untracked.end());
    std::stable_sort(interior.begin(), interior.end(),
                     [](const Crossing& a, const Crossing& b) { return a.velocity < b.velocity; });
    out_.crossings.insert(out_.crossings.end(), interior.begin(), interior.end());
    for (int j = 0; j < m; ++j) out_.min_damping.push_back(min_damping(j, events[j]));
  }

 private:
  const std::string& label(int j) const { return locus_.labels()[j]; }

  /// The mode's root at v inside its knot interval, with slope.
  std::optional<TrackedRoot> root_at(int j, double v) const {
    const std::size_t k = locus_.interval(v);
    return locus_.at(k, j, v, true);
  }

  std::vector<Segment> segments(int j) {
    std::vector<Segment> out;
    const double scale = locus_.scale();
    const auto sample = [&](double v, const TrackedRoot& r, bool osc) {
      return osc ? damping_sample(v, r, zeta_s_) : real_sample(v, r, scale);
    };
    const auto osc = [&](std::size_t k) { return knots_[k].roots[j].kind() == RootKind::Oscillatory; };
    out.push_back({osc(0), {sample(knots_[0].t, knots_[0].roots[j], osc(0))}, true});
    for (std::size_t k = 0; k + 1 < knots_.size(); ++k) {
      const bool a = osc(k), b = osc(k + 1);
      if (a != b) {
        double m = 0.0;
        auto at = locus_.transition(k, j, &m);
        if (!at) {
          out_.failures.push_back(fmt::format(
              "mode {}: the point where its pair {} between V = {} and {} could not be located",
              label(j), a ? "splits into two real roots" : "joins into a complex pair", knots_[k].t,
              knots_[k + 1].t));
          at = 0.5 * (knots_[k].t + knots_[k + 1].t);
        }
        // Limits at the split: zeta -> -sign(m), the real root -> m, slopes infinite.
        // A split (a oscillatory): zeta runs into its limit, the larger real root leaves m
        // upwards; a join: the real root runs down into m, zeta leaves its limit.
        const double zeta = m > 0 ? -1.0 : (m < 0 ? 1.0 : 0.0);
        const double towards = zeta > 0 ? kSteep : -kSteep;  // slope of zeta approaching it
        const Sample osc_limit{*at, zeta + zeta_s_, a ? towards : -towards};
        const Sample real_limit{*at, m / scale, a ? kSteep : -kSteep};
        out.back().samples.push_back(a ? osc_limit : real_limit);
        out.push_back({b, {b ? osc_limit : real_limit}, false});
      }
      out.back().samples.push_back(sample(knots_[k + 1].t, knots_[k + 1].roots[j], b));
    }
    return out;
  }

  void note_status(int j, const char* what, double v, Convergence status) {
    if (status == Convergence::Converged) return;
    out_.notes.push_back(fmt::format("mode {}: the {} near V = {:.7g} was not refined to {:g}: {}",
                                     label(j), what, v, kCrossingTolerance, to_string(status)));
  }

  void mode_events(int j, ModeEvents& e, std::vector<int>& real_zeros) {
    const double scale = locus_.scale();
    for (const Segment& seg : segments(j)) {
      const bool osc = seg.oscillatory;
      const ScalarFunction f = [&](double v) {
        const auto r = root_at(j, v);
        if (!r) return Sample{v, kUnknown, kUnknown, false};
        return osc ? damping_sample(v, *r, zeta_s_) : real_sample(v, *r, scale);
      };
      const EventScan scan = scan_events(seg.samples, f, xtol_, osc);
      out_.evaluations += scan.evaluations;
      if (!scan.consistent)
        out_.failures.push_back(fmt::format("mode {}: the {} crossings found are inconsistent: {}",
                                            label(j), osc ? "flutter" : "divergence",
                                            scan.inconsistency));
      for (const auto& x : scan.extrema) note_status(j, x.minimum ? "minimum" : "maximum", x.at.x, x.status);
      const Sample& first = seg.samples.front();
      if (osc) {
        if (seg.starts_at_sweep && is_below(first.f))
          e.flutter.push_back(make_crossing(label(j), CrossingKind::FlutterOnset, first.x,
                                            std::abs(knots_[0].roots[j].p.imag()), a_, 0.0 - zeta_s_,
                                            true));
        for (const auto& z : scan.zeros) {
          note_status(j, "flutter crossing", z.x, z.status);
          const auto r = root_at(j, z.x);
          e.flutter.push_back(make_crossing(label(j), kind_of(true, z.falling), z.x,
                                            r ? std::abs(r->p.imag()) : kUnknown, a_, 0.0 - zeta_s_,
                                            false));
        }
        const double zeta = scan.least.f - zeta_s_;
        if (std::isnan(e.oscillatory_min.second) || zeta < e.oscillatory_min.second)
          e.oscillatory_min = {scan.least.x, zeta};
      } else {
        if (seg.starts_at_sweep && first.f > 0)
          e.divergence_start.push_back(
              make_crossing(label(j), CrossingKind::DivergenceOnset, first.x, 0.0, a_, 0.0, true));
        double unstable = first.f > 0 ? first.x : kUnknown;
        for (const auto& z : scan.zeros) {
          note_status(j, "divergence crossing", z.x, z.status);
          e.divergence.push_back(
              make_crossing(label(j), kind_of(false, z.falling), z.x, 0.0, a_, 0.0, false));
          if (std::isnan(unstable) && !z.falling) unstable = z.x;
          ++real_zeros[std::min(locus_.interval(z.x), knots_.size() - 1)];
        }
        if (!std::isnan(unstable) &&
            (std::isnan(e.first_unstable_real.first) || unstable < e.first_unstable_real.first))
          e.first_unstable_real = {unstable, -1.0};
      }
    }
  }

  /// Sign changes of mode j's split partner over knot interval k (to account for the parity).
  int partner_sign_changes(std::size_t k, int j) const {
    const TrackedRoot& a = knots_[k].roots[j];
    const TrackedRoot& b = knots_[k + 1].roots[j];
    if (a.has_partner && b.has_partner) return (a.partner.real() > 0) != (b.partner.real() > 0);
    // A pair that splits or joins inside: the partner meets the reported root at the centre.
    double m = 0.0;
    if (a.has_partner != b.has_partner && a.kind() != b.kind() &&
        (a.kind() == RootKind::Oscillatory || b.kind() == RootKind::Oscillatory) &&
        locus_.transition(k, j, &m)) {
      const double end = a.has_partner ? a.partner.real() : b.partner.real();
      return (end > 0) != (m > 0);
    }
    return 0;
  }

  void start_untracked(std::vector<std::string>& started, std::vector<Crossing>& out) {
    const TrackState& s = knots_.front();
    for (const auto& c : locus_.start_roots().candidates) {
      if (!c.is_real() || !(c.p.real() > 0)) continue;
      bool owned = false;
      const double tolerance = 1e-6 * (std::abs(c.p) + locus_.scale());
      for (const auto& r : s.roots)
        owned = owned || (r.p.imag() == 0.0 && std::abs(r.p - c.p) < tolerance) ||
                (r.has_partner && std::abs(r.partner - c.p) < tolerance);
      if (owned) continue;
      const std::string mode = dominant_label(locus_, c.z);
      if (std::find(started.begin(), started.end(), mode) != started.end()) continue;
      started.push_back(mode);
      out.push_back(make_crossing(mode, CrossingKind::DivergenceOnset, s.t, 0.0, a_, 0.0, true));
    }
  }

  /// A real root of an untracked branch crosses zero in knot interval k: where det T(0) does.
  void untracked_crossing(std::size_t k, std::vector<Crossing>& out) {
    const ScalarFunction g = [&](double v) {
      return Sample{v, scaled_zero_determinant(locus_.form(v)), kUnknown, true};
    };
    const ScalarZero z = find_zero(g, g(knots_[k].t), g(knots_[k + 1].t), xtol_);
    out_.evaluations += z.evaluations + 2;
    if (z.status == Convergence::NoBracket) {
      out_.failures.push_back(fmt::format(
          "the sign of det T(0) changes between V = {} and {} but no crossing was found there",
          knots_[k].t, knots_[k + 1].t));
      return;
    }
    // The root at zero there: its vector names the branch, its slope says onset or recovery.
    const RationalForm form = locus_.form_with_derivative(z.x);
    const Eigen::VectorXcd x = zero_root_vector(form).cast<Complex>();
    const NewtonRoot r = newton_root(form, 0.0, x, {true, 1e3 * locus_.scale(), 12, locus_.scale()});
    if (!r.converged()) {
      out_.failures.push_back(
          fmt::format("a real root crosses zero near V = {} but cannot be followed there", z.x));
      return;
    }
    const double slope = root_derivative(form, r).real();
    const std::string mode = dominant_label(locus_, r.z);
    if (z.status != Convergence::Converged)
      out_.notes.push_back(fmt::format("a divergence crossing ({}) near V = {:.7g} was not refined to {:g}: {}",
                                       mode, z.x, kCrossingTolerance, to_string(z.status)));
    out.push_back(make_crossing(mode,
                                slope > 0 ? CrossingKind::DivergenceOnset : CrossingKind::DivergenceRecovery,
                                z.x, 0.0, a_, 0.0, false));
  }

  MinDamping min_damping(int j, const ModeEvents& e) const {
    const auto& osc = e.oscillatory_min;
    const double required = std::isnan(osc.second) ? 0.0 : std::max(0.0, -osc.second);
    // A real root has zeta = -1 (unstable) or +1: the overall minimum is the first unstable real
    // point if there is one, else the oscillatory minimum (else the mode is real and stable).
    std::pair<double, double> all = osc;
    if (!std::isnan(e.first_unstable_real.first)) all = e.first_unstable_real;
    if (std::isnan(all.second)) all = {knots_.front().t, 1.0};
    return {label(j), all.second, all.first, required};
  }

  const RootLocus& locus_;
  const std::vector<TrackState>& knots_;
  double zeta_s_, a_, xtol_ = 0.0;
  CaseEvents& out_;
};

}  // namespace

CaseEvents find_events(const RootLocus& locus, double structural_damping, double speed_of_sound) {
  CaseEvents out;
  EventFinder(locus, structural_damping, speed_of_sound, out).run();
  return out;
}

}  // namespace ccflutter::stability
