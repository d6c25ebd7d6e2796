#include "ccflutter/core/atmosphere.hpp"

#include <cmath>

#include <fmt/format.h>

#include "ccflutter/core/error.hpp"

namespace ccflutter {

namespace {
constexpr double kT0 = 288.15;           // sea-level temperature [K]
constexpr double kP0 = 101325.0;         // sea-level pressure [Pa]
constexpr double kLapse = 0.0065;        // troposphere lapse rate [K/m]
constexpr double kTropopause = 11000.0;  // [m]
constexpr double kGasConstant = 287.05287;  // specific gas constant of air [J/(kg K)]
constexpr double kG0 = 9.80665;          // [m/s^2]
constexpr double kGamma = 1.4;
}  // namespace

AtmosphereState isa(double altitude, UnitSystem units) {
  const double h = altitude * units::length_to_si(units);  // [m]
  if (!(h >= -1e-9 && h <= kIsaMaxAltitudeMetres + 1e-9)) {
    throw Error(fmt::format("altitude {} {} is outside the ISA range 0-20 km", altitude,
                            unit_names(units).length));
  }
  const double exponent = kG0 / (kGasConstant * kLapse);
  double t, p;
  if (h <= kTropopause) {
    t = kT0 - kLapse * h;
    p = kP0 * std::pow(t / kT0, exponent);
  } else {
    t = kT0 - kLapse * kTropopause;
    const double p11 = kP0 * std::pow(t / kT0, exponent);
    p = p11 * std::exp(-kG0 * (h - kTropopause) / (kGasConstant * t));
  }
  const double rho = p / (kGasConstant * t);
  const double a = std::sqrt(kGamma * kGasConstant * t);
  return {t, p / units::pressure_to_si(units), rho / units::density_to_si(units),
          a / units::length_to_si(units)};
}

}  // namespace ccflutter
