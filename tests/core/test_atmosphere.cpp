#include <catch2/catch.hpp>

#include "ccflutter/core/atmosphere.hpp"
#include "ccflutter/core/error.hpp"

using namespace ccflutter;

// ISA table values (ICAO Doc 7488 / U.S. Standard Atmosphere 1976), geopotential altitude.
TEST_CASE("ISA matches table values at sea level, 11 km and 20 km", "[core]") {
  const auto sl = isa(0.0, UnitSystem::SI);
  CHECK(sl.temperature == Approx(288.15).epsilon(1e-9));
  CHECK(sl.pressure == Approx(101325.0).epsilon(1e-9));
  CHECK(sl.density == Approx(1.2250).epsilon(1e-4));
  CHECK(sl.speed_of_sound == Approx(340.294).epsilon(1e-5));

  const auto t = isa(11000.0, UnitSystem::SI);
  CHECK(t.temperature == Approx(216.65).epsilon(1e-9));
  CHECK(t.pressure == Approx(22632.1).epsilon(1e-5));
  CHECK(t.density == Approx(0.36392).epsilon(1e-4));
  CHECK(t.speed_of_sound == Approx(295.070).epsilon(1e-5));

  const auto s = isa(20000.0, UnitSystem::SI);
  CHECK(s.temperature == Approx(216.65).epsilon(1e-9));
  CHECK(s.pressure == Approx(5474.89).epsilon(1e-5));
  CHECK(s.density == Approx(0.088035).epsilon(1e-4));

  const auto mid = isa(5000.0, UnitSystem::SI);
  CHECK(mid.temperature == Approx(255.65).epsilon(1e-9));
  CHECK(mid.pressure == Approx(54019.9).epsilon(1e-5));
  CHECK(mid.density == Approx(0.73612).epsilon(1e-4));
}

TEST_CASE("ISA in US units matches the MODEL.md sea-level values", "[core]") {
  const auto sl = isa(0.0, UnitSystem::US);
  CHECK(sl.density == Approx(0.0023769).epsilon(2e-5));
  CHECK(sl.speed_of_sound == Approx(1116.45).epsilon(1e-5));
  CHECK(sl.pressure == Approx(2116.22).epsilon(1e-5));
  const auto ft = isa(36089.24, UnitSystem::US);  // 11 km
  CHECK(ft.temperature == Approx(216.65).epsilon(1e-6));
}

TEST_CASE("ISA rejects altitudes outside 0-20 km", "[core]") {
  CHECK_THROWS_AS(isa(-10.0, UnitSystem::SI), Error);
  CHECK_THROWS_AS(isa(20001.0, UnitSystem::SI), Error);
  CHECK_THROWS_WITH(isa(70000.0, UnitSystem::US), Catch::Contains("outside the ISA range"));
}
