#pragma once
// International Standard Atmosphere, 0 to 20 km geopotential altitude
// (troposphere lapse -6.5 K/km to 11 km, isothermal lower stratosphere to 20 km).

#include "ccflutter/core/units.hpp"

namespace ccflutter {

/// Ambient state in the units of the requested system.
struct AtmosphereState {
  double temperature;     ///< [K]
  double pressure;        ///< [lbf/ft^2 or Pa]
  double density;         ///< [slug/ft^3 or kg/m^3]
  double speed_of_sound;  ///< [ft/s or m/s]
};

constexpr double kIsaMaxAltitudeMetres = 20000.0;

/// ISA at geopotential altitude `altitude` [ft or m]; throws Error outside 0-20 km.
AtmosphereState isa(double altitude, UnitSystem units);

}  // namespace ccflutter
