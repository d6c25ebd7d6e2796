#pragma once
// Quasi-steady horizontal tail (MODEL.md §2): alpha_t = theta0 - (w0_dot - y_t theta0_dot)/V,
// lift L_t = q S_t a_t alpha_t with half the tail area; it adds L_t to the w0 force and
// -y_t L_t to the theta0 moment. Freestream dynamic pressure (unswept tail), no downwash.

#include <Eigen/Dense>

#include "ccflutter/core/dual.hpp"

namespace ccflutter::aero {

struct TailProperties {
  double area;        ///< whole horizontal tail [ft^2 or m^2]
  double arm;         ///< y_t, aft of the aircraft CG [ft or m]
  double lift_slope;  ///< a_t [per rad]
};

/// Generalised loads of the half tail on [w0, theta0]:
/// Q = stiffness [w0, theta0] + damping [w0_dot, theta0_dot].
template <class S>
struct TailLoadsT {
  Eigen::Matrix<S, 2, 2> stiffness;
  Eigen::Matrix<S, 2, 2> damping;
};
using TailLoads = TailLoadsT<double>;

TailLoads tail_loads(const TailProperties& tail, double velocity, double density);
/// The same with the derivatives of a Dual airspeed and density carried along.
TailLoadsT<Dual> tail_loads(const TailProperties& tail, Dual velocity, Dual density);

}  // namespace ccflutter::aero
