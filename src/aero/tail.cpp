#include "ccflutter/aero/tail.hpp"

#include <cmath>

#include <fmt/format.h>

#include "ccflutter/core/error.hpp"

namespace ccflutter::aero {

TailLoads tail_loads(const TailProperties& tail, double velocity, double density) {
  if (!(velocity > 0.0) || !std::isfinite(velocity)) {
    throw Error(fmt::format("tail aerodynamics: velocity must be > 0, got {}", velocity));
  }
  if (!(tail.area >= 0.0)) {
    throw Error(fmt::format("tail aerodynamics: area must be >= 0, got {}", tail.area));
  }
  // MODEL §2: alpha_t = theta0 - (w0' - y_t theta0')/V, L_t = q (S_t/2) a_t alpha_t with the
  // freestream q = rho V^2 / 2 (unswept tail); generalised forces [L_t, -y_t L_t] on [w0, theta0].
  const double q = 0.5 * density * velocity * velocity;
  const double lift_per_alpha = q * 0.5 * tail.area * tail.lift_slope;  // dL_t/dalpha_t
  const double y_t = tail.arm;
  Eigen::Vector2d load_direction(1.0, -y_t);  // [w0 force, theta0 moment] per unit L_t
  Eigen::RowVector2d alpha_from_displacement(0.0, 1.0);
  Eigen::RowVector2d alpha_from_velocity(-1.0 / velocity, y_t / velocity);
  TailLoads loads;
  loads.stiffness = lift_per_alpha * load_direction * alpha_from_displacement;
  loads.damping = lift_per_alpha * load_direction * alpha_from_velocity;
  return loads;
}

}  // namespace ccflutter::aero
