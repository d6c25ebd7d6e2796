#include "ccflutter/aero/blowing.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include <fmt/format.h>

#include "ccflutter/core/error.hpp"

namespace ccflutter::aero {

const char* to_string(BlowingSchedule s) {
  switch (s) {
    case BlowingSchedule::None:
      return "none";
    case BlowingSchedule::ConstantCmu:
      return "constant_cmu";
    case BlowingSchedule::ConstantPressureRatio:
      return "constant_pressure_ratio";
    case BlowingSchedule::DuctPressure:
      return "duct_pressure";
  }
  return "unknown";
}

namespace {
constexpr double kG = kGammaAir;
constexpr double kExponent = (kG - 1.0) / kG;  // (g-1)/g = 2/7

void check_slot(double slot_height_ratio) {
  if (!(slot_height_ratio > 0.0) || !std::isfinite(slot_height_ratio)) {
    throw Error(
        fmt::format("blowing: slot_height_ratio h/c must be > 0, got {}", slot_height_ratio));
  }
}
}  // namespace

double critical_pressure_ratio() { return std::pow((kG + 1.0) / 2.0, kG / (kG - 1.0)); }

double jet_function(double pressure_ratio) {
  const double PR = pressure_ratio;
  if (!(PR >= 1.0) || !std::isfinite(PR)) {
    throw Error(fmt::format("blowing: pressure ratio P_d/p_inf must be >= 1, got {}", PR));
  }
  if (PR < critical_pressure_ratio()) {
    // Unchoked: isentropic jet Mach number squared (Eq. 2).
    return 2.0 / (kG - 1.0) * (std::pow(PR, kExponent) - 1.0);
  }
  // Choked slot: mass flow grows with PR at sonic throat, V_j from full expansion (MODEL §5).
  const double throat = std::pow(2.0 / (kG + 1.0), (kG + 1.0) / (2.0 * (kG - 1.0)));
  return PR * throat * std::sqrt(2.0 / (kG - 1.0) * (1.0 - std::pow(PR, -kExponent)));
}

double cmu_mach2_from_pressure_ratio(double pressure_ratio, double slot_height_ratio) {
  check_slot(slot_height_ratio);
  return 2.0 * slot_height_ratio * jet_function(pressure_ratio);  // C_mu M^2 = 2 (h/c) F(PR)
}

double pressure_ratio_from_cmu_mach2(double cmu_mach2, double slot_height_ratio) {
  check_slot(slot_height_ratio);
  if (!(cmu_mach2 >= 0.0) || !std::isfinite(cmu_mach2)) {
    throw Error(fmt::format("blowing: C_mu M^2 must be >= 0, got {}", cmu_mach2));
  }
  auto residual = [&](double pr) {
    return cmu_mach2_from_pressure_ratio(pr, slot_height_ratio) - cmu_mach2;
  };
  // F is increasing from F(1) = 0: bracket by doubling, then bisect to round-off.
  double lo = 1.0, hi = 2.0;
  while (residual(hi) < 0.0) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e12) {
      throw Error(fmt::format("blowing: no pressure ratio gives C_mu M^2 = {} at h/c = {}",
                              cmu_mach2, slot_height_ratio));
    }
  }
  for (int it = 0; it < 200 && hi - lo > 1e-14 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (residual(mid) < 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double spanwise_factor(const Blowing& blowing, int element, int elements) {
  if (elements < 1 || element < 0 || element >= elements) {
    throw Error(fmt::format("blowing: element {} is not in 0..{}", element, elements - 1));
  }
  const std::vector<double>& f = blowing.spanwise_factor;
  if (f.empty()) return 1.0;
  if (f.size() == static_cast<std::size_t>(elements)) return f[element];  // one per element
  if (f.size() == 1) return f[0];
  // Stations equally spaced from root (0) to tip (1), linear between them.
  const double eta = (element + 0.5) / elements;
  const double pos = eta * static_cast<double>(f.size() - 1);
  const std::size_t j = std::min(static_cast<std::size_t>(pos), f.size() - 2);
  const double t = pos - static_cast<double>(j);
  return (1.0 - t) * f[j] + t * f[j + 1];
}

namespace {

/// The level of a schedule with its rate: a Dual seeded with d(level)/dt, or the plain number.
template <class S>
S seeded(double level, double rate) {
  if constexpr (std::is_same_v<S, Dual>) return Dual(level, rate);
  else return level;
}

template <class S>
S cmu_at(const Blowing& blowing, S mach, int element, int elements, double level_rate) {
  auto per_mach2 = [&](S cmu_mach2) -> S {
    if (!(value(mach) > 0.0)) {
      throw Error(fmt::format("blowing: schedule {} needs a normal Mach > 0, got {}",
                              to_string(blowing.schedule), value(mach)));
    }
    return cmu_mach2 / (mach * mach);
  };
  S cmu = 0.0;
  switch (blowing.schedule) {
    case BlowingSchedule::None:
      return 0.0;
    case BlowingSchedule::ConstantCmu:
      cmu = seeded<S>(blowing.cmu, level_rate);
      break;
    case BlowingSchedule::ConstantPressureRatio:
      cmu = per_mach2(seeded<S>(blowing.cmu_mach2, level_rate));
      break;
    case BlowingSchedule::DuctPressure:
      cmu = per_mach2(S(
          cmu_mach2_from_pressure_ratio(blowing.pressure_ratio, blowing.slot_height_ratio)));
      break;
  }
  return cmu * spanwise_factor(blowing, element, elements);
}

}  // namespace

double blowing_cmu(const Blowing& blowing, double mach, int element, int elements) {
  return cmu_at(blowing, mach, element, elements, 0.0);
}

Dual blowing_cmu(const Blowing& blowing, Dual mach, int element, int elements, double level_rate) {
  return cmu_at(blowing, mach, element, elements, level_rate);
}

}  // namespace ccflutter::aero
