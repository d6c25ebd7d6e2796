// Brent's root finder in reverse communication (study/adaptive.hpp).
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "ccflutter/study/adaptive.hpp"

namespace ccflutter::study {

BrentSolver::BrentSolver(double a, double fa, double b, double fb, double relative_tolerance,
                         double absolute_tolerance)
    : a_(a), b_(b), c_(b), fa_(fa), fb_(fb), fc_(fb), relative_(relative_tolerance),
      absolute_(absolute_tolerance) {
  if ((fa > 0 && fb > 0) || (fa < 0 && fb < 0) || std::isnan(fa) || std::isnan(fb))
    throw Error("BrentSolver: f(a) and f(b) must have opposite signs");
  advance();
}

void BrentSolver::tell(double fx) {
  if (converged_) throw Error("BrentSolver: told a value after convergence");
  if (std::isnan(fx)) throw Error("BrentSolver: f is NaN");
  fb_ = fx;
  ++evaluations_;
  advance();
}

void BrentSolver::advance() {
  constexpr double eps = std::numeric_limits<double>::epsilon();
  // b is the latest point and its value fb is known; keep [b, c] a bracket.
  if ((fb_ > 0 && fc_ > 0) || (fb_ < 0 && fc_ < 0)) {
    c_ = a_;
    fc_ = fa_;
    e_ = d_ = b_ - a_;
  }
  if (std::abs(fc_) < std::abs(fb_)) {  // b the better end
    a_ = b_;
    b_ = c_;
    c_ = a_;
    fa_ = fb_;
    fb_ = fc_;
    fc_ = fa_;
  }
  const double tol = std::max(absolute_, relative_ * std::abs(b_));  // full width to reach
  const double tol1 = 2 * eps * std::abs(b_) + 0.5 * tol;
  const double xm = 0.5 * (c_ - b_);
  if (std::abs(xm) <= tol1 || fb_ == 0) {
    converged_ = true;
    return;
  }
  const bool finite = std::isfinite(fa_) && std::isfinite(fb_) && std::isfinite(fc_);
  if (finite && std::abs(e_) >= tol1 && std::abs(fa_) > std::abs(fb_)) {
    const double s = fb_ / fa_;
    double p, q;
    if (a_ == c_) {  // secant
      p = 2 * xm * s;
      q = 1 - s;
    } else {  // inverse quadratic interpolation
      const double qq = fa_ / fc_, r = fb_ / fc_;
      p = s * (2 * xm * qq * (qq - r) - (b_ - a_) * (r - 1));
      q = (qq - 1) * (r - 1) * (s - 1);
    }
    if (p > 0) q = -q;
    p = std::abs(p);
    const double min1 = 3 * xm * q - std::abs(tol1 * q), min2 = std::abs(e_ * q);
    if (2 * p < std::min(min1, min2)) {  // accept the interpolation
      e_ = d_;
      d_ = p / q;
    } else {  // bisection
      d_ = xm;
      e_ = d_;
    }
  } else {  // bounds decreasing too slowly, or a non-finite value: bisection
    d_ = xm;
    e_ = d_;
  }
  a_ = b_;
  fa_ = fb_;
  // The new point, rounded to 12 significant digits so that case ids and configs stay readable;
  // the step is at least tol1 >= 5e-11 |b| (tolerance >= 1e-10), far beyond the rounding.
  const double x = b_ + (std::abs(d_) > tol1 ? d_ : std::copysign(tol1, xm));
  b_ = std::stod(fmt::format("{:.12g}", x));
}

}  // namespace ccflutter::study
