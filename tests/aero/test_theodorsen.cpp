// Theodorsen's function against tabulated values (MODEL.md §3; e.g. Bisplinghoff, Ashley &
// Halfman, Table 5-1).

#include <catch2/catch.hpp>

#include "ccflutter/aero/theodorsen.hpp"
#include "ccflutter/core/error.hpp"

using ccflutter::aero::theodorsen;

TEST_CASE("Theodorsen C(k) matches tabulated values at k = 0.1 and 1.0", "[aero]") {
  const auto c01 = theodorsen(0.1);
  CHECK(c01.real() == Approx(0.83192).epsilon(0).margin(1e-5));
  CHECK(c01.imag() == Approx(-0.17230).epsilon(0).margin(1e-5));
  const auto c1 = theodorsen(1.0);
  CHECK(c1.real() == Approx(0.53943).epsilon(0).margin(1e-5));
  CHECK(c1.imag() == Approx(-0.10027).epsilon(0).margin(1e-5));
}

TEST_CASE("Theodorsen C(k) tends to 1 as k -> 0 and to 1/2 as k -> infinity", "[aero]") {
  const auto low = theodorsen(1e-6);
  CHECK(low.real() == Approx(1.0).margin(1e-4));
  CHECK(low.imag() == Approx(0.0).margin(1e-4));
  const auto high = theodorsen(200.0);
  CHECK(high.real() == Approx(0.5).margin(1e-3));
  CHECK(high.imag() == Approx(0.0).margin(1e-2));
  CHECK_THROWS_AS(theodorsen(0.0), ccflutter::Error);
  CHECK_THROWS_AS(theodorsen(-1.0), ccflutter::Error);
}
