// Airfoil tables (MODEL.md §2, §6): the shipped representative CC table, lookup and its
// interpolation, extrapolation policy, and validation of malformed tables.

#include <catch2/catch.hpp>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "ccflutter/aero/airfoil_table.hpp"
#include "ccflutter/core/error.hpp"

using namespace ccflutter;
using namespace ccflutter::aero;

namespace {

const std::string kTablePath =
    std::string(CCFLUTTER_SOURCE_DIR) + "/configs/airfoils/cc17_representative.yaml";

std::vector<double> flatten(const YAML::Node& rows) {
  std::vector<double> out;
  for (const auto& row : rows) {
    for (const auto& v : row) out.push_back(v.as<double>());
  }
  return out;
}

/// Minimal reader of the table file format of DESIGN.md §4 (the study layer owns the real one).
AirfoilTable load_shipped_table() {
  const YAML::Node doc = YAML::LoadFile(kTablePath);
  AirfoilTable t;
  t.name = doc["airfoil_table"].as<std::string>();
  t.description = doc["description"].as<std::string>();
  t.source = doc["source"].as<std::string>();
  t.alpha = {doc["alpha"].as<double>()};
  t.mach = doc["mach"].as<std::vector<double>>();
  t.cmu = doc["cmu"].as<std::vector<double>>();
  t.lift_slope = flatten(doc["lift_slope"]);
  t.moment_slope = flatten(doc["moment_slope"]);
  t.extrapolation = doc["extrapolation"].as<std::string>() == "clamp" ? Extrapolation::Clamp
                                                                      : Extrapolation::Error;
  t.interpolation = doc["interpolation"].as<std::string>() == "monotone" ? Interpolation::Monotone
                                                                         : Interpolation::Bilinear;
  return t;
}

/// MODEL §6 formula the table was made from (independent re-implementation).
struct Formula {
  double lift_slope, moment_slope;
};
Formula cc17(double mach, double cmu) {
  const double cmu_t = 0.022 + 0.04 * std::max(mach - 0.4, 0.0);
  const double x3 = std::pow(cmu / cmu_t, 3.0);
  const double drop = 14.0 * x3 / (1.0 + x3);
  return {5.7296 - drop, 0.25 * drop};
}

/// A small table with one alpha on given grids, cells from f(mach, cmu).
template <class F>
AirfoilTable synthetic(std::vector<double> mach, std::vector<double> cmu, F f) {
  AirfoilTable t;
  t.name = "synthetic";
  t.alpha = {4.0};
  t.mach = std::move(mach);
  t.cmu = std::move(cmu);
  for (double m : t.mach) {
    for (double c : t.cmu) {
      t.lift_slope.push_back(f(m, c));
      t.moment_slope.push_back(-0.5 * f(m, c));
    }
  }
  return t;
}

/// The high-blowing line of the paper, C_mu M^2 = 0.004 (constant pressure ratio).
double high_blowing_lift_slope(const AirfoilTable& t, double mach) {
  return lookup(t, mach, 0.004 / (mach * mach), 4.0).lift_slope;
}

}  // namespace

TEST_CASE("Shipped CC17 table is valid and says its data are assumed", "[aero]") {
  const AirfoilTable t = load_shipped_table();
  CHECK(t.problems().empty());
  CHECK(t.name == "cc17_representative");
  CHECK_THAT(t.description, Catch::Contains("representative") && Catch::Contains("MODEL"));
  CHECK(t.mach.front() == Approx(0.03));
  CHECK(t.mach.back() == Approx(0.95));
  CHECK(t.cmu.front() == 0.0);
  CHECK(t.cmu.back() == Approx(2.0));
  CHECK(t.cmu.size() >= 150);
  // Covers the high-blowing line down to M = 0.05 (C_mu = 1.6).
  CHECK(t.cmu.back() >= 0.004 / (0.05 * 0.05));
}

TEST_CASE("Shipped CC17 table equals the MODEL formula at its nodes to 1e-6", "[aero]") {
  const AirfoilTable t = load_shipped_table();
  const std::size_t nc = t.cmu.size();
  std::size_t checked = 0;
  for (std::size_t i = 0; i < t.mach.size(); ++i) {
    for (std::size_t j = 0; j < nc; ++j) {
      const Formula f = cc17(t.mach[i], t.cmu[j]);
      const double ls = t.lift_slope[i * nc + j], ms = t.moment_slope[i * nc + j];
      if (std::abs(ls - f.lift_slope) > 1e-6 * std::abs(f.lift_slope) + 1e-12 ||
          std::abs(ms - f.moment_slope) > 1e-6 * std::abs(f.moment_slope) + 1e-12) {
        FAIL_CHECK("node M = " << t.mach[i] << ", C_mu = " << t.cmu[j] << ": table " << ls << ", "
                               << ms << " vs formula " << f.lift_slope << ", " << f.moment_slope);
      }
      ++checked;
    }
  }
  CHECK(checked == t.lift_slope.size());
}

TEST_CASE("High-blowing lift slope is -6.76 at M = 0.3 and crosses zero at M = 0.438", "[aero]") {
  const AirfoilTable t = load_shipped_table();
  CHECK(high_blowing_lift_slope(t, 0.3) == Approx(-6.76).epsilon(0).margin(0.1));
  // Bisection for the zero crossing of the interpolated slope.
  double lo = 0.35, hi = 0.5;
  REQUIRE(high_blowing_lift_slope(t, lo) < 0.0);
  REQUIRE(high_blowing_lift_slope(t, hi) > 0.0);
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (high_blowing_lift_slope(t, mid) < 0.0 ? lo : hi) = mid;
  }
  CHECK(0.5 * (lo + hi) == Approx(0.438).epsilon(0).margin(0.005));
  // Positive above M = 0.5 and negative at low Mach (paper Fig. 3 statements).
  for (double m = 0.5; m <= 0.95; m += 0.05) CHECK(high_blowing_lift_slope(t, m) > 0.0);
  for (double m = 0.05; m <= 0.4; m += 0.05) CHECK(high_blowing_lift_slope(t, m) < 0.0);
  // Unblown slope constant with Mach.
  CHECK(lookup(t, 0.1, 0.0, 4.0).lift_slope == Approx(5.7296).epsilon(1e-9));
  CHECK(lookup(t, 0.9, 0.0, 4.0).lift_slope == Approx(5.7296).epsilon(1e-9));
}

TEST_CASE("Lookup outside the grid throws naming the value and range, or clamps", "[aero]") {
  AirfoilTable t = load_shipped_table();
  try {
    lookup(t, 0.97, 0.01, 4.0);
    FAIL("no exception outside the Mach grid");
  } catch (const Error& e) {
    const std::string what = e.what();
    CHECK_THAT(what, Catch::Contains("0.97") && Catch::Contains("[0.03, 0.95]") &&
                         Catch::Contains("Mach"));
  }
  CHECK_THROWS_WITH(lookup(t, 0.3, 2.5, 4.0), Catch::Contains("2.5") && Catch::Contains("C_mu"));
  CHECK_THROWS_WITH(lookup(t, 0.3, -0.1, 4.0), Catch::Contains("-0.1"));
  const AirfoilPoint inside = lookup(t, 0.3, 0.01, 4.0);
  CHECK_FALSE(inside.clamped);

  t.extrapolation = Extrapolation::Clamp;
  const AirfoilPoint clamped = lookup(t, 0.97, 0.01, 4.0);
  CHECK(clamped.clamped);
  const AirfoilPoint edge = lookup(t, 0.95, 0.01, 4.0);
  CHECK_FALSE(edge.clamped);
  CHECK(clamped.lift_slope == edge.lift_slope);
  CHECK(clamped.moment_slope == edge.moment_slope);
  CHECK(lookup(t, 0.05, 3.0, 4.0).clamped);
}

TEST_CASE("A one-alpha table only answers at its alpha, several alphas interpolate linearly",
          "[aero]") {
  AirfoilTable t = synthetic({0.1, 0.5}, {0.0, 0.1}, [](double m, double c) { return m + c; });
  CHECK_NOTHROW(lookup(t, 0.2, 0.05, 4.0 + 1e-11));
  CHECK_THROWS_WITH(lookup(t, 0.2, 0.05, 5.0), Catch::Contains("holds data at alpha = 4 deg only"));
  t.extrapolation = Extrapolation::Clamp;  // still an error: alpha is not clamped
  CHECK_THROWS_AS(lookup(t, 0.2, 0.05, 5.0), Error);

  // Second slice at alpha = 8 with cells + 2.
  AirfoilTable two = synthetic({0.1, 0.5}, {0.0, 0.1}, [](double m, double c) { return m + c; });
  two.alpha = {4.0, 8.0};
  const std::size_t n = two.lift_slope.size();
  for (std::size_t i = 0; i < n; ++i) {
    two.lift_slope.push_back(two.lift_slope[i] + 2.0);
    two.moment_slope.push_back(two.moment_slope[i] - 1.0);
  }
  REQUIRE(two.problems().empty());
  const AirfoilPoint p = lookup(two, 0.2, 0.05, 5.0);
  CHECK(p.lift_slope == Approx(0.25 + 0.5).epsilon(1e-14));
  CHECK(p.moment_slope == Approx(-0.125 - 0.25).epsilon(1e-14));
  CHECK_THROWS_WITH(lookup(two, 0.2, 0.05, 9.0), Catch::Contains("alpha"));
}

TEST_CASE("Monotone interpolation reproduces a bilinear function exactly", "[aero]") {
  auto f = [](double m, double c) { return 1.5 - 2.0 * m + 3.0 * c + 4.0 * m * c; };
  AirfoilTable t =
      synthetic({0.05, 0.1, 0.2, 0.35, 0.6, 0.9}, {0.0, 0.003, 0.01, 0.02, 0.05, 0.2, 1.0}, f);
  t.interpolation = Interpolation::Monotone;
  for (double m : {0.05, 0.07, 0.15, 0.3, 0.5, 0.75, 0.9}) {
    for (double c : {0.0, 0.001, 0.007, 0.04, 0.1, 0.6, 1.0}) {
      const AirfoilPoint p = lookup(t, m, c, 4.0);
      INFO("M = " << m << ", C_mu = " << c);
      CHECK(p.lift_slope == Approx(f(m, c)).epsilon(1e-12).margin(1e-13));
      CHECK(p.moment_slope == Approx(-0.5 * f(m, c)).epsilon(1e-12).margin(1e-13));
    }
  }
}

TEST_CASE("Monotone interpolation does not overshoot the data and is smoother than bilinear",
          "[aero]") {
  // A sharp step in C_mu (the shape of the CC slope drop) and a kink in Mach.
  auto f = [](double m, double c) {
    return (c < 0.02 ? 5.7 : (c < 0.03 ? 0.0 : -6.0)) + (m < 0.4 ? 0.0 : 10.0 * (m - 0.4));
  };
  AirfoilTable t =
      synthetic({0.1, 0.2, 0.3, 0.4, 0.5, 0.6}, {0.0, 0.005, 0.01, 0.02, 0.03, 0.04, 0.08}, f);
  t.interpolation = Interpolation::Monotone;
  for (double m = 0.1; m <= 0.6; m += 0.0125) {
    for (double c = 0.0; c <= 0.08; c += 0.0005) {
      // Cell corners around (m, c).
      std::size_t i = 0, j = 0;
      while (i + 2 < t.mach.size() && t.mach[i + 1] <= m) ++i;
      while (j + 2 < t.cmu.size() && t.cmu[j + 1] <= c) ++j;
      double lo = 1e300, hi = -1e300;
      for (std::size_t a : {i, i + 1}) {
        for (std::size_t b : {j, j + 1}) {
          const double v = f(t.mach[a], t.cmu[b]);
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
      }
      const double v = lookup(t, m, c, 4.0).lift_slope;
      INFO("M = " << m << ", C_mu = " << c);
      CHECK(v >= lo - 1e-12);
      CHECK(v <= hi + 1e-12);
    }
  }
  // Monotone data with secants of very different size on a coarse, uneven grid (the CC slope
  // drop): the interpolant stays monotone in C_mu and within each cell's corner values.
  AirfoilTable cc = synthetic({0.1, 0.3, 0.5, 0.7}, {0.0, 0.01, 0.02, 0.03, 0.05, 0.1, 0.5, 2.0},
                              [](double m, double c) { return cc17(m, c).lift_slope; });
  cc.interpolation = Interpolation::Monotone;
  for (double m : {0.1, 0.2, 0.3, 0.45, 0.7}) {
    double last = 1e300;
    for (double c = 0.0; c <= 2.0; c += 0.0025) {
      const double v = lookup(cc, m, c, 4.0).lift_slope;
      INFO("M = " << m << ", C_mu = " << c);
      CHECK(v <= last + 1e-12);
      CHECK(v >= cc17(0.1, 2.0).lift_slope - 1e-12);  // the lowest data value
      CHECK(v <= 5.7296 + 1e-12);
      last = v;
    }
  }
  // A local maximum in the data is not exceeded (zero slope at the extremum node).
  AirfoilTable peak = synthetic({0.1, 0.2}, {0.0, 0.01, 0.015, 0.05, 0.06}, [](double, double c) {
    return c == 0.015 ? 1.0 : 0.1 * (c > 0.02);
  });
  peak.interpolation = Interpolation::Monotone;
  for (double c = 0.0; c <= 0.06; c += 0.0002) {
    INFO("C_mu = " << c);
    CHECK(lookup(peak, 0.15, c, 4.0).lift_slope <= 1.0 + 1e-12);
    CHECK(lookup(peak, 0.15, c, 4.0).lift_slope >= -1e-12);
  }
  // Not bilinear: inside a cell with curved neighbours the values differ.
  AirfoilTable bilinear = t;
  bilinear.interpolation = Interpolation::Bilinear;
  CHECK(std::abs(lookup(t, 0.25, 0.0075, 4.0).lift_slope -
                 lookup(bilinear, 0.25, 0.0075, 4.0).lift_slope) < 1e-12);  // flat region
  CHECK(std::abs(lookup(t, 0.45, 0.035, 4.0).lift_slope -
                 lookup(bilinear, 0.45, 0.035, 4.0).lift_slope) > 1e-6);
}

TEST_CASE("Table problems name non-monotone grids, size mismatches, NaN cells, empty grids",
          "[aero]") {
  auto good = [] {
    return synthetic({0.1, 0.2, 0.3}, {0.0, 0.1}, [](double m, double c) { return m - c; });
  };
  REQUIRE(good().problems().empty());

  AirfoilTable t = good();
  t.mach = {0.1, 0.3, 0.2};
  auto p = t.problems();
  REQUIRE(p.size() == 1);
  CHECK_THAT(p[0], Catch::Contains("mach grid is not strictly increasing"));

  t = good();
  t.cmu = {0.0, 0.0};
  REQUIRE(t.problems().size() == 1);
  CHECK_THAT(t.problems()[0], Catch::Contains("cmu"));

  t = good();
  t.lift_slope.pop_back();
  p = t.problems();
  REQUIRE(p.size() == 1);
  CHECK_THAT(p[0], Catch::Contains("lift_slope holds 5 values") && Catch::Contains("6"));
  CHECK_THROWS_WITH(lookup(t, 0.2, 0.05, 4.0), Catch::Contains("not usable"));

  t = good();
  t.moment_slope[3] = std::nan("");
  p = t.problems();
  REQUIRE(p.size() == 1);
  CHECK_THAT(p[0], Catch::Contains("moment_slope has 1 non-finite") && Catch::Contains("mach 0.2"));

  t = good();
  t.alpha.clear();
  p = t.problems();
  REQUIRE(!p.empty());
  CHECK_THAT(p[0], Catch::Contains("alpha grid is empty"));
  CHECK_THROWS_AS(lookup(t, 0.2, 0.05, 4.0), Error);
}

TEST_CASE("Airfoil answers constant slopes or from its table, aero centre from the slopes",
          "[aero]") {
  Airfoil constant;
  constant.lift_slope = 6.0;
  constant.moment_slope = 0.3;
  const AirfoilPoint p = constant.at(0.7, 0.1, 12.0);
  CHECK(p.lift_slope == 6.0);
  CHECK(p.moment_slope == 0.3);
  CHECK(aero_center(p) == Approx(0.2).epsilon(1e-14));
  CHECK(std::isnan(aero_center(AirfoilPoint{0.0, 0.4})));

  Airfoil tabled;
  tabled.table = std::make_shared<const AirfoilTable>(load_shipped_table());
  const AirfoilPoint q = tabled.at(0.3, 0.004 / 0.09, 4.0);
  // The blowing lift acts at the half chord: lift_slope (1/2 - x_ac) = 1.4324 everywhere.
  CHECK(q.lift_slope * (0.5 - aero_center(q)) == Approx(1.4324).epsilon(1e-6));
}
