#pragma once
// Unit systems. The physics is unit-consistent and runs in the units of the input
// (US: ft, slug, s, lbf; SI: m, kg, s, N); only the atmosphere needs conversions.

#include <string>

namespace ccflutter {

enum class UnitSystem { US, SI };

namespace units {
constexpr double kFootInMetres = 0.3048;              ///< exact
constexpr double kSlugInKilograms = 14.59390293720636;  ///< 1 lbf s^2/ft
constexpr double kPoundForceInNewtons = 4.4482216152605;  ///< exact
constexpr double kPi = 3.14159265358979323846;
constexpr double kDegree = kPi / 180.0;  ///< one degree [rad]

/// Metres per length unit of the system.
constexpr double length_to_si(UnitSystem u) { return u == UnitSystem::US ? kFootInMetres : 1.0; }
/// Kilograms per mass unit of the system.
constexpr double mass_to_si(UnitSystem u) { return u == UnitSystem::US ? kSlugInKilograms : 1.0; }
/// kg/m^3 per density unit of the system.
constexpr double density_to_si(UnitSystem u) {
  return mass_to_si(u) / (length_to_si(u) * length_to_si(u) * length_to_si(u));
}
/// Pa per pressure unit of the system (lbf/ft^2 or Pa).
constexpr double pressure_to_si(UnitSystem u) {
  return u == UnitSystem::US ? kPoundForceInNewtons / (kFootInMetres * kFootInMetres) : 1.0;
}
}  // namespace units

/// Names of the units of a system, for output attributes.
struct UnitNames {
  std::string length, mass, force, velocity, density, pressure, inertia_per_length;
};
UnitNames unit_names(UnitSystem u);
const char* to_string(UnitSystem u);

}  // namespace ccflutter
