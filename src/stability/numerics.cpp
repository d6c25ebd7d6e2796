#include "ccflutter/stability/numerics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ccflutter::stability {

const char* to_string(Convergence c) {
  switch (c) {
    case Convergence::Converged: return "converged";
    case Convergence::MaxIterations: return "iteration limit reached";
    case Convergence::NotFinite: return "non-finite numbers";
    case Convergence::NoBracket: return "no sign change in the bracket";
    case Convergence::Failed: return "function not evaluable in the bracket";
  }
  return "?";
}

bool is_real_root(std::complex<double> p, double floor) {
  return std::abs(p.imag()) <= kRealRootTolerance * std::max(std::abs(p), floor);
}

namespace {

bool sign_below(double f) { return f < 0.0; }

/// Linear interpolation of the zero between two samples of opposite sign, kept inside them.
double interpolated_zero(const Sample& lo, const Sample& hi) {
  const double x = lo.x - lo.f * (hi.x - lo.x) / (hi.f - lo.f);
  return std::isfinite(x) ? std::clamp(x, lo.x, hi.x) : 0.5 * (lo.x + hi.x);
}

}  // namespace

ScalarZero find_zero(const ScalarFunction& f, Sample a, Sample b, double xtol, int max_evaluations) {
  ScalarZero out;
  if (a.x > b.x) std::swap(a, b);
  out.x = a.x;
  out.at = a;
  if (!std::isfinite(a.f) || !std::isfinite(b.f)) {
    out.status = Convergence::NotFinite;
    return out;
  }
  if (sign_below(a.f) == sign_below(b.f)) {
    out.status = Convergence::NoBracket;
    return out;
  }
  // A zero end value on the "not below" side is the sign change itself.
  if (a.f == 0.0) return out;
  if (b.f == 0.0) {
    out.x = b.x;
    out.at = b;
    return out;
  }
  Sample lo = a, hi = b;
  double flo = lo.f, fhi = hi.f;  // Illinois-weighted end values
  int retained = 0;               // -1: lo was replaced last, +1: hi was
  double width = hi.x - lo.x;
  int since_halving = 0;
  while (hi.x - lo.x > xtol) {
    if (out.evaluations >= max_evaluations) {
      out.status = Convergence::MaxIterations;
      break;
    }
    const double mid = 0.5 * (lo.x + hi.x);
    double x = std::numeric_limits<double>::quiet_NaN();
    const Sample& best = std::abs(lo.f) < std::abs(hi.f) ? lo : hi;
    if (std::isfinite(best.df) && best.df != 0.0) x = best.x - best.f / best.df;
    if (!(x > lo.x && x < hi.x)) x = lo.x - flo * (hi.x - lo.x) / (fhi - flo);
    if (!(x > lo.x && x < hi.x) || since_halving >= 2) x = mid;
    Sample s = f(x);
    ++out.evaluations;
    if ((!s.ok || !std::isfinite(s.f)) && x != mid) {  // try the midpoint once
      x = mid;
      s = f(x);
      ++out.evaluations;
    }
    if (!s.ok || !std::isfinite(s.f)) {
      out.status = s.ok ? Convergence::NotFinite : Convergence::Failed;
      break;
    }
    s.x = x;
    if (s.f == 0.0) {
      out.x = x;
      out.at = s;
      return out;
    }
    if (sign_below(s.f) == sign_below(lo.f)) {
      lo = s;
      flo = s.f;
      if (retained == -1) fhi *= 0.5;
      retained = -1;
    } else {
      hi = s;
      fhi = s.f;
      if (retained == 1) flo *= 0.5;
      retained = 1;
    }
    if (hi.x - lo.x <= 0.5 * width) {
      width = hi.x - lo.x;
      since_halving = 0;
    } else {
      ++since_halving;
    }
  }
  out.x = interpolated_zero(lo, hi);
  out.at = std::abs(lo.f) < std::abs(hi.f) ? lo : hi;
  return out;
}

double Hermite::value(double x) const {
  const double h = x1 - x0, t = (x - x0) / h, t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * f0 + (t3 - 2 * t2 + t) * h * d0 + (-2 * t3 + 3 * t2) * f1 +
         (t3 - t2) * h * d1;
}

double Hermite::slope(double x) const {
  const double h = x1 - x0, t = (x - x0) / h, t2 = t * t;
  return (6 * t2 - 6 * t) / h * f0 + (3 * t2 - 4 * t + 1) * d0 + (-6 * t2 + 6 * t) / h * f1 +
         (3 * t2 - 2 * t) * d1;
}

std::vector<double> Hermite::stationary_points() const {
  // slope = a t^2 + b t + c on t in (0, 1).
  const double h = x1 - x0;
  const double a = 6 * (f0 - f1) / h + 3 * (d0 + d1);
  const double b = 6 * (f1 - f0) / h - 4 * d0 - 2 * d1;
  const double c = d0;
  std::vector<double> t;
  const double scale = std::abs(a) + std::abs(b) + std::abs(c);
  if (!(scale > 0) || !std::isfinite(scale)) return {};
  if (std::abs(a) <= 1e-12 * scale) {
    if (b != 0) t.push_back(-c / b);
  } else {
    const double disc = b * b - 4 * a * c;
    if (disc >= 0) {
      // Citardauq form for the smaller root: no cancellation.
      const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
      t.push_back(q / a);
      if (q != 0) t.push_back(c / q);
    }
  }
  std::vector<double> x;
  for (double ti : t)
    if (ti > 0 && ti < 1) x.push_back(x0 + ti * h);
  std::sort(x.begin(), x.end());
  x.erase(std::unique(x.begin(), x.end()), x.end());
  return x;
}

std::complex<double> hermite(double t0, std::complex<double> f0, std::complex<double> d0, double t1,
                             std::complex<double> f1, std::complex<double> d1, double t) {
  if (t1 == t0) return f0 + d0 * (t - t0);
  const Hermite re{t0, t1, f0.real(), f1.real(), d0.real(), d1.real()};
  const Hermite im{t0, t1, f0.imag(), f1.imag(), d0.imag(), d1.imag()};
  return {re.value(t), im.value(t)};
}

std::complex<double> hermite_slope(double t0, std::complex<double> f0, std::complex<double> d0,
                                   double t1, std::complex<double> f1, std::complex<double> d1,
                                   double t) {
  if (t1 == t0) return d0;
  const Hermite re{t0, t1, f0.real(), f1.real(), d0.real(), d1.real()};
  const Hermite im{t0, t1, f0.imag(), f1.imag(), d0.imag(), d1.imag()};
  return {re.slope(t), im.slope(t)};
}

}  // namespace ccflutter::stability
