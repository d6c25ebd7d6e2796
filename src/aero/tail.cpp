#include "ccflutter/aero/tail.hpp"

#include <cmath>

#include <fmt/format.h>

#include "ccflutter/core/error.hpp"

namespace ccflutter::aero {

namespace {

template <class S>
TailLoadsT<S> loads(const TailProperties& tail, S velocity, S density) {
  if (!(value(velocity) > 0.0) || !std::isfinite(value(velocity))) {
    throw Error(fmt::format("tail aerodynamics: velocity must be > 0, got {}", value(velocity)));
  }
  if (!(tail.area >= 0.0)) {
    throw Error(fmt::format("tail aerodynamics: area must be >= 0, got {}", tail.area));
  }
  // MODEL §2: alpha_t = theta0 - (w0' - y_t theta0')/V, L_t = q (S_t/2) a_t alpha_t with the
  // freestream q = rho V^2 / 2 (unswept tail); generalised forces [L_t, -y_t L_t] on [w0, theta0].
  const S q = 0.5 * density * velocity * velocity;
  const S lift_per_alpha = q * 0.5 * tail.area * tail.lift_slope;  // dL_t/dalpha_t
  const double y_t = tail.arm;
  Eigen::Matrix<S, 2, 1> load_direction(1.0, -y_t);  // [w0 force, theta0 moment] per unit L_t
  Eigen::Matrix<S, 1, 2> alpha_from_displacement(0.0, 1.0);
  Eigen::Matrix<S, 1, 2> alpha_from_velocity(-1.0 / velocity, y_t / velocity);
  TailLoadsT<S> out;
  out.stiffness = lift_per_alpha * load_direction * alpha_from_displacement;
  out.damping = lift_per_alpha * load_direction * alpha_from_velocity;
  return out;
}

}  // namespace

TailLoads tail_loads(const TailProperties& tail, double velocity, double density) {
  return loads(tail, velocity, density);
}

TailLoadsT<Dual> tail_loads(const TailProperties& tail, Dual velocity, Dual density) {
  return loads(tail, velocity, density);
}

}  // namespace ccflutter::aero
