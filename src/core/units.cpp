#include "ccflutter/core/units.hpp"

namespace ccflutter {

UnitNames unit_names(UnitSystem u) {
  if (u == UnitSystem::US) return {"ft", "slug", "lbf", "ft/s", "slug/ft^3", "lbf/ft^2", "slug*ft"};
  return {"m", "kg", "N", "m/s", "kg/m^3", "Pa", "kg*m"};
}

const char* to_string(UnitSystem u) { return u == UnitSystem::US ? "US" : "SI"; }

}  // namespace ccflutter
