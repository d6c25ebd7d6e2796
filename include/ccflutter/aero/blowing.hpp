#pragma once
// Blowing (MODEL.md §5, paper Eqs. 1-2): C_mu M_n^2 = 2 (h/c) F(PR),
// F = M_j^2 = (2/(g-1)) [PR^((g-1)/g) - 1] unchoked (PR < PR* = 1.8929), and the choked
// continuation F = PR (2/(g+1))^((g+1)/(2(g-1))) sqrt((2/(g-1)) [1 - PR^(-(g-1)/g)]).

#include "ccflutter/core/dual.hpp"
#include <vector>

namespace ccflutter::aero {

enum class BlowingSchedule { None, ConstantCmu, ConstantPressureRatio, DuctPressure };
const char* to_string(BlowingSchedule s);

struct Blowing {
  BlowingSchedule schedule = BlowingSchedule::None;
  double cmu = 0.0;                ///< constant_cmu
  double cmu_mach2 = 0.0;          ///< constant_pressure_ratio: C_mu M_n^2
  double pressure_ratio = 1.0;     ///< duct_pressure: P_d / p_inf
  double slot_height_ratio = 0.0;  ///< duct_pressure: h/c
  /// Factor on C_mu along the span: one per element, or stations equally spaced from root to tip
  /// (linear interpolation). Empty: 1 everywhere.
  std::vector<double> spanwise_factor;
};

constexpr double kGammaAir = 1.4;
/// Critical pressure ratio PR* = ((g+1)/2)^(g/(g-1)) = 1.8929.
double critical_pressure_ratio();
/// F(PR) = M_j^2 (unchoked) or its choked continuation; PR >= 1.
double jet_function(double pressure_ratio);
/// C_mu M^2 for a duct pressure ratio and slot height ratio h/c.
double cmu_mach2_from_pressure_ratio(double pressure_ratio, double slot_height_ratio);
/// Inverse of cmu_mach2_from_pressure_ratio (monotone; bracketed root finding).
double pressure_ratio_from_cmu_mach2(double cmu_mach2, double slot_height_ratio);

/// Spanwise factor at element `element` of `elements`: empty -> 1, one value -> that value,
/// `elements` values -> one per element, otherwise stations equally spaced root to tip,
/// interpolated linearly at the midpoint span fraction (e+1/2)/elements.
double spanwise_factor(const Blowing& blowing, int element, int elements);

/// C_mu at normal Mach `mach` (based on q_n) for an element.
double blowing_cmu(const Blowing& blowing, double mach, int element, int elements);
/// The same with the derivative of a Dual Mach number carried along, and `level_rate` =
/// d(level)/dt of the schedule's level (constant_cmu: cmu; constant_pressure_ratio: cmu_mach2; C_mu
/// is proportional to it): a parameter that is the level gets its exact C_mu derivative (ignored
/// by duct_pressure and none).
Dual blowing_cmu(const Blowing& blowing, Dual mach, int element, int elements, double level_rate = 0.0);

}  // namespace ccflutter::aero
