#pragma once
// Forward-mode derivative of one parameter: a number v + d eps with eps^2 = 0, so that any
// formula evaluated on Dual carries its exact first derivative d along (no difference step,
// no cancellation). Usable as an Eigen scalar (NumTraits below). The stability layer evaluates
// the section aerodynamics on Dual to get dT/dV of the rational form (docs/CONTINUATION.md).

#include <cmath>

#include <Eigen/Core>

namespace ccflutter {

struct Dual {
  double v = 0.0;  ///< value
  double d = 0.0;  ///< derivative with respect to the seeded parameter
  constexpr Dual() = default;
  constexpr Dual(double value) : v(value) {}  // NOLINT: a constant (zero derivative)
  constexpr Dual(double value, double slope) : v(value), d(slope) {}
  Dual& operator+=(const Dual& o) {
    v += o.v;
    d += o.d;
    return *this;
  }
  Dual& operator-=(const Dual& o) {
    v -= o.v;
    d -= o.d;
    return *this;
  }
  Dual& operator*=(const Dual& o) {
    d = d * o.v + v * o.d;
    v *= o.v;
    return *this;
  }
  Dual& operator/=(const Dual& o) {
    const double q = v / o.v;
    d = (d - q * o.d) / o.v;
    v = q;
    return *this;
  }
};

inline Dual operator-(const Dual& a) { return {-a.v, -a.d}; }
inline Dual operator+(Dual a, const Dual& b) { return a += b; }
inline Dual operator-(Dual a, const Dual& b) { return a -= b; }
inline Dual operator*(Dual a, const Dual& b) { return a *= b; }
inline Dual operator/(Dual a, const Dual& b) { return a /= b; }
inline bool operator==(const Dual& a, const Dual& b) { return a.v == b.v && a.d == b.d; }
inline bool operator!=(const Dual& a, const Dual& b) { return !(a == b); }
inline Dual sqrt(const Dual& a) {
  const double r = std::sqrt(a.v);
  return {r, 0.5 * a.d / r};
}

/// The value of a number (for checks, messages and table lookups).
inline double value(double x) { return x; }
inline double value(const Dual& x) { return x.v; }

/// Value and derivative parts of a Dual matrix.
template <class Derived>
auto values(const Eigen::MatrixBase<Derived>& m) {
  return m.unaryExpr([](const Dual& x) { return x.v; });
}
template <class Derived>
auto derivatives(const Eigen::MatrixBase<Derived>& m) {
  return m.unaryExpr([](const Dual& x) { return x.d; });
}

}  // namespace ccflutter

namespace Eigen {
template <>
struct NumTraits<ccflutter::Dual> : GenericNumTraits<double> {
  using Real = ccflutter::Dual;
  using NonInteger = ccflutter::Dual;
  using Nested = ccflutter::Dual;
  using Literal = double;
  enum { IsComplex = 0, IsInteger = 0, IsSigned = 1, RequireInitialization = 0, ReadCost = 2, AddCost = 2, MulCost = 4 };
};
}  // namespace Eigen
