#pragma once
// Small robust numerical helpers of the stability layer: the one test of whether a root is real,
// convergence statuses, bracketed scalar root finding (safeguarded Newton / Illinois with
// bisection) and cubic Hermite models on an interval. Every loop here has an iteration bound and
// every routine returns a status instead of looping or throwing on non-finite numbers.

#include <complex>
#include <functional>
#include <vector>

namespace ccflutter::stability {

/// Outcome of an iterative routine (reaches the case notes, or fails the case).
enum class Convergence {
  Converged,      ///< to the requested tolerance
  MaxIterations,  ///< the iteration bound was reached first
  NotFinite,      ///< a non-finite number appeared (overflow, NaN input)
  NoBracket,      ///< the end values do not enclose a zero
  Failed,         ///< the function could not be evaluated inside the bracket
};
const char* to_string(Convergence c);

/// Relative size of the imaginary part below which a root is real: |Im p| <= this * |p|.
/// Real roots from the real Newton iteration and 1x1 Schur blocks have Im p == 0 exactly; an
/// eigen solver that splits a near-defective real pair returns imaginary parts of order
/// sqrt(eps) |p|, which are not an oscillation.
constexpr double kRealRootTolerance = 1e-9;

/// Whether p is a real root: |Im p| <= kRealRootTolerance * max(|p|, floor) (`floor` [rad/s]
/// guards roots at zero).
bool is_real_root(std::complex<double> p, double floor = 0.0);

/// A sample of a scalar function of one variable: value and derivative (NaN when unknown).
struct Sample {
  double x = 0.0;
  double f = 0.0;
  double df = 0.0;
  bool ok = true;  ///< false: the function could not be evaluated at x
};

using ScalarFunction = std::function<Sample(double x)>;

struct ScalarZero {
  double x = 0.0;   ///< the zero (or the best estimate when not converged)
  Sample at;        ///< the sample nearest the zero (on the side where f has the sign of f(b))
  Convergence status = Convergence::Converged;
  int evaluations = 0;
};

/// A point where f changes sign on [a, b] (a < b), given that f(a) < 0 <= f(b) or
/// f(b) < 0 <= f(a) ("below" is f < 0, so a zero end value counts as not below). A bracket is
/// kept around one sign change; each step takes the Newton point when the derivative is known
/// and the point lies inside the bracket, else the Illinois (modified regula falsi) point, and
/// bisects when the bracket has not halved in two steps. Stops when the bracket is narrower than
/// `xtol` (absolute) or f == 0 at a point; at most `max_evaluations` evaluations. Converges to the
/// jump of a discontinuous f. Status NoBracket when the end values do not change sign.
ScalarZero find_zero(const ScalarFunction& f, Sample a, Sample b, double xtol,
                     int max_evaluations = 200);

/// Cubic Hermite model on [x0, x1] from values and derivatives at both ends.
struct Hermite {
  double x0, x1, f0, f1, d0, d1;
  double value(double x) const;
  double slope(double x) const;
  /// Stationary points of the model strictly inside (x0, x1), increasing.
  std::vector<double> stationary_points() const;
};

/// Extrapolation or interpolation of a complex quantity from two knots with derivatives (cubic
/// Hermite in each of the real and imaginary parts); from one knot when t1 == t0 (linear).
std::complex<double> hermite(double t0, std::complex<double> f0, std::complex<double> d0, double t1,
                             std::complex<double> f1, std::complex<double> d1, double t);
std::complex<double> hermite_slope(double t0, std::complex<double> f0, std::complex<double> d0,
                                   double t1, std::complex<double> f1, std::complex<double> d1,
                                   double t);

}  // namespace ccflutter::stability
