#include "ccflutter/stability/crossings.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

namespace ccflutter::stability {

namespace {

bool is_real(std::complex<double> p) { return p.imag() == 0.0; }

/// Illinois (modified regula falsi) on [a, b] with g(a), g(b) of opposite signs.
double refine_root(const std::function<double(double)>& g, double a, double b, double ga, double gb) {
  for (int it = 0; it < 100 && std::abs(b - a) > kCrossingTolerance * std::abs(b) * 0.5; ++it) {
    double x = b - gb * (b - a) / (gb - ga);
    if (!(x > std::min(a, b) && x < std::max(a, b))) x = 0.5 * (a + b);
    const double gx = g(x);
    if (gx == 0) return x;
    if ((gx > 0) == (gb > 0)) {
      b = x;
      gb = gx;
      ga *= 0.5;
    } else {
      a = b;
      ga = gb;
      b = x;
      gb = gx;
    }
  }
  return 0.5 * (a + b);
}

/// Split point of an interval whose ends differ in realness, by bisection on is_real.
double find_split(const std::function<std::complex<double>(double)>& p, double a, double b) {
  const bool real_a = is_real(p(a));
  while (std::abs(b - a) > kCrossingTolerance * std::abs(b) * 0.5) {
    const double m = 0.5 * (a + b);
    if (is_real(p(m)) == real_a) a = m;
    else b = m;
  }
  return 0.5 * (a + b);
}

/// Flutter crossings of one tracked mode: its oscillatory root through zeta = -zeta_s.
struct FlutterCrossings {
  const RootLocus& locus;
  int mode;
  double zeta_s;
  double speed_of_sound;
  std::vector<Crossing>& out;

  std::complex<double> p(double v) const { return locus.at(mode, v).p; }
  bool below(std::complex<double> q) const { return damping_ratio(q) < -zeta_s; }

  void add(double v, std::complex<double> root, bool onset, bool at_start) const {
    Crossing c;
    c.mode = locus.labels()[mode];
    c.kind = onset ? CrossingKind::FlutterOnset : CrossingKind::FlutterRecovery;
    c.velocity = v;
    c.frequency = std::abs(root.imag());
    c.mach = v / speed_of_sound;
    c.damping_threshold = 0.0 - zeta_s;  // +0 for zeta_s = 0
    c.at_sweep_start = at_start;
    out.push_back(c);
  }

  /// [a, b] with the root oscillatory at both ends.
  void refine(double a, double b, std::complex<double> pa, std::complex<double> pb) const {
    if (below(pa) == below(pb)) return;
    const auto g = [this](double v) { return damping_ratio(p(v)) + zeta_s; };
    const double v = refine_root(g, a, b, damping_ratio(pa) + zeta_s, damping_ratio(pb) + zeta_s);
    add(v, p(v), below(pb), false);
  }

  void interval(double a, double b, std::complex<double> pa, std::complex<double> pb) const {
    if (is_real(pa) && is_real(pb)) return;  // a real root: divergence-type, found globally
    if (!is_real(pa) && !is_real(pb)) return refine(a, b, pa, pb);
    // The pair splits (or merges) inside: only the oscillatory side can cross the threshold.
    const double s = find_split([this](double v) { return p(v); }, a, b);
    const double eps = kCrossingTolerance * s;
    if (!is_real(pa)) refine(a, s - eps, pa, p(s - eps));
    else refine(s + eps, b, p(s + eps), pb);
  }
};

int positive_real_count(const RootSet& roots) {
  int count = 0;
  for (const auto& c : roots.candidates) count += c.is_real() && c.p.real() > 0;
  return count;
}

/// The tracked mode whose reported root or split partner is this real root at airspeed v; -1 for
/// a root of an untracked (aerodynamic-lag) branch.
int owner(const RootLocus& locus, double v, const Candidate& root) {
  const double tolerance = 1e-6 * std::max(1.0, std::abs(root.p));
  for (int j = 0; j < locus.tracked_modes(); ++j) {
    const TrackedRoot r = locus.at(j, v);
    if ((is_real(r.p) && std::abs(r.p - root.p) < tolerance) ||
        (r.has_partner && std::abs(r.partner - root.p) < tolerance))
      return j;
  }
  return -1;
}

/// An untracked branch is named after the retained mode that dominates its modal part (rigid
/// coordinates belong to the short period).
std::string dominant_label(const RootLocus& locus, const Candidate& root) {
  Eigen::Index i = 0;
  root.z.cwiseAbs().maxCoeff(&i);
  const bool aircraft = locus.labels().front() == "SP";
  // Tracked labels are [SP, elastic...] for an aircraft (coordinates PL, PT, elastic...).
  return locus.labels()[aircraft ? std::max<Eigen::Index>(0, i - 1) : i];
}

const Candidate& nearest_zero_real(const RootSet& roots) {
  const Candidate* best = nullptr;
  for (const auto& c : roots.candidates)
    if (c.is_real() && (!best || std::abs(c.p) < std::abs(best->p))) best = &c;
  return *best;
}

bool right_half_plane(std::complex<double> p) { return p.real() > 0; }

/// Divergence-type crossings: a real root of any branch through zero (aerodynamic-lag branches
/// included: a section's static divergence appears on one), located by the sign of the rational
/// form at p = 0 (zero_crossing_sign), bisected to 1e-6. A tracked mode reports the crossing
/// only when its own (less stable) root changes side: when its split partner crosses while the
/// reported root stays unstable, the mode's stability has not changed.
void divergence_crossings(const RootLocus& locus, double speed_of_sound, std::vector<Crossing>& out) {
  const auto& v = locus.velocities();
  const auto add = [&](double at, const std::string& mode, bool onset, bool at_start) {
    Crossing c;
    c.mode = mode;
    c.kind = onset ? CrossingKind::DivergenceOnset : CrossingKind::DivergenceRecovery;
    c.velocity = at;
    c.frequency = 0.0;
    c.mach = at / speed_of_sound;
    c.damping_threshold = 0.0;
    c.at_sweep_start = at_start;
    out.push_back(c);
  };
  // At the start: every tracked mode that is a real unstable root, and untracked ones, once each.
  std::vector<std::string> started;
  const auto once = [&](const std::string& mode) {
    if (std::find(started.begin(), started.end(), mode) != started.end()) return;
    started.push_back(mode);
    add(v.front(), mode, true, true);
  };
  for (const auto& c : locus.roots(v.front()).candidates)
    if (c.is_real() && c.p.real() > 0) {
      const int j = owner(locus, v.front(), c);
      once(j >= 0 ? locus.labels()[j] : dominant_label(locus, c));
    }
  for (std::size_t k = 0; k + 1 < v.size(); ++k) {
    const bool before = locus.zero_crossing_sign_at(k);
    if (locus.zero_crossing_sign_at(k + 1) == before) continue;
    double a = v[k], b = v[k + 1];
    while (b - a > kCrossingTolerance * b * 0.5) {
      const double m = 0.5 * (a + b);
      if (locus.zero_crossing_sign(m) == before) a = m;
      else b = m;
    }
    const RootSet left = locus.roots(a), right = locus.roots(b);
    const double at = 0.5 * (a + b);
    const Candidate& root = nearest_zero_real(right);
    const int j = owner(locus, b, root);
    if (j < 0) {
      // Onset when the root moves into the right half plane: more positive real roots after.
      add(at, dominant_label(locus, root), positive_real_count(right) > positive_real_count(left),
          false);
      continue;
    }
    const bool was = right_half_plane(locus.at(j, a).p), is = right_half_plane(locus.at(j, b).p);
    if (was != is) add(at, locus.labels()[j], is, false);
  }
}

}  // namespace

std::vector<Crossing> find_crossings(const RootLocus& locus, double structural_damping,
                                     double speed_of_sound) {
  std::vector<Crossing> out;
  const auto& v = locus.velocities();
  const auto& states = locus.states();
  for (int j = 0; j < locus.tracked_modes(); ++j) {
    const FlutterCrossings m{locus, j, structural_damping, speed_of_sound, out};
    const std::complex<double> p0 = states[0].roots[j].p;
    if (!is_real(p0) && m.below(p0)) m.add(v[0], p0, true, true);
    for (std::size_t k = 0; k + 1 < v.size(); ++k)
      m.interval(v[k], v[k + 1], states[k].roots[j].p, states[k + 1].roots[j].p);
  }
  divergence_crossings(locus, speed_of_sound, out);
  return out;
}

namespace {

/// Golden-section refinement of a damping minimum on [a, b] (unimodal near the grid minimum).
std::pair<double, double> refine_minimum(const std::function<double(double)>& zeta, double a,
                                         double b) {
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - r * (b - a), d = a + r * (b - a);
  double fc = zeta(c), fd = zeta(d);
  while (std::abs(b - a) > 1e-5 * std::abs(b)) {
    if (fc < fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - r * (b - a);
      fc = zeta(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + r * (b - a);
      fd = zeta(d);
    }
  }
  return fc < fd ? std::pair{c, fc} : std::pair{d, fd};
}

/// Least damping of the oscillatory grid points, refined between neighbours when the minimum is
/// interior and its neighbours are oscillatory too. NaN when the mode is never oscillatory.
std::pair<double, double> least_oscillatory_damping(const RootLocus& locus, int j) {
  const auto& v = locus.velocities();
  const auto& s = locus.states();
  int best = -1;
  for (std::size_t k = 0; k < v.size(); ++k)
    if (!is_real(s[k].roots[j].p) &&
        (best < 0 || damping_ratio(s[k].roots[j].p) < damping_ratio(s[best].roots[j].p)))
      best = static_cast<int>(k);
  if (best < 0) return {std::nan(""), std::nan("")};
  const double zeta_best = damping_ratio(s[best].roots[j].p);
  const bool interior = best > 0 && best + 1 < static_cast<int>(v.size());
  if (!interior || is_real(s[best - 1].roots[j].p) || is_real(s[best + 1].roots[j].p))
    return {v[best], zeta_best};
  const auto zeta = [&](double x) {
    const auto p = locus.at(j, x).p;
    return is_real(p) ? 1.0 : damping_ratio(p);  // stay on the oscillatory branch
  };
  const auto [vmin, zmin] = refine_minimum(zeta, v[best - 1], v[best + 1]);
  return zmin < zeta_best ? std::pair{vmin, zmin} : std::pair{v[best], zeta_best};
}

}  // namespace

std::vector<MinDamping> find_min_damping(const RootLocus& locus) {
  std::vector<MinDamping> out;
  const auto& v = locus.velocities();
  const auto& s = locus.states();
  for (int j = 0; j < locus.tracked_modes(); ++j) {
    const auto oscillatory = least_oscillatory_damping(locus, j);
    const double required = std::isnan(oscillatory.second) ? 0.0 : std::max(0.0, -oscillatory.second);
    // A real root has zeta = -1 (unstable) or +1: the overall minimum is the first unstable real
    // point if there is one, else the oscillatory minimum (else the mode is real and stable).
    std::pair<double, double> all = oscillatory;
    for (std::size_t k = 0; k < v.size(); ++k) {
      const auto p = s[k].roots[j].p;
      if (is_real(p) && p.real() > 0) {
        all = {v[k], -1.0};
        break;
      }
    }
    if (std::isnan(all.second)) all = {v.front(), 1.0};
    out.push_back({locus.labels()[j], all.second, all.first, required});
  }
  return out;
}

}  // namespace ccflutter::stability
