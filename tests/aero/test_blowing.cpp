// Blowing (MODEL.md §5): jet function, pressure ratio <-> C_mu M^2, schedules, spanwise factor.

#include <catch2/catch.hpp>

#include <cmath>

#include "ccflutter/aero/blowing.hpp"
#include "ccflutter/core/error.hpp"

using namespace ccflutter;
using namespace ccflutter::aero;

TEST_CASE("C_mu M^2 and pressure ratio correspond at h/c = 0.0015 in both directions", "[aero]") {
  // Reference pressure ratios at the paper's slot (h/c = 0.0015), 4 decimals.
  const double slot = 0.0015;
  const double cmu_mach2[] = {0.001, 0.002, 0.004, 0.006};
  const double pressure_ratio[] = {1.2534, 1.5497, 2.2602, 2.9840};
  for (int n = 0; n < 4; ++n) {
    INFO("C_mu M^2 = " << cmu_mach2[n]);
    CHECK(pressure_ratio_from_cmu_mach2(cmu_mach2[n], slot) ==
          Approx(pressure_ratio[n]).epsilon(0).margin(1e-4));
    // Forward: within what a 1e-4 error of the printed PR can change C_mu M^2.
    const double pr = pressure_ratio[n];
    const double slope = (cmu_mach2_from_pressure_ratio(pr + 1e-6, slot) -
                          cmu_mach2_from_pressure_ratio(pr - 1e-6, slot)) /
                         2e-6;
    CHECK(cmu_mach2_from_pressure_ratio(pr, slot) ==
          Approx(cmu_mach2[n]).epsilon(0).margin(1e-4 * slope));
  }
  // The paper's high blowing is choked.
  CHECK(pressure_ratio_from_cmu_mach2(0.004, slot) > critical_pressure_ratio());
}

TEST_CASE("Pressure ratio inversion round-trips to 1e-12", "[aero]") {
  for (const double pr : {1.0, 1.001, 1.3, 1.8929, 2.5, 6.0, 40.0}) {
    for (const double slot : {0.0005, 0.0015, 0.004}) {
      const double cm2 = cmu_mach2_from_pressure_ratio(pr, slot);
      INFO("PR = " << pr << ", h/c = " << slot);
      CHECK(pressure_ratio_from_cmu_mach2(cm2, slot) == Approx(pr).epsilon(1e-12));
    }
  }
}

TEST_CASE("Jet function is continuous at the critical pressure ratio, where M_j = 1", "[aero]") {
  const double pr_star = critical_pressure_ratio();
  CHECK(pr_star == Approx(1.8929).epsilon(0).margin(5e-5));
  CHECK(jet_function(pr_star) == Approx(1.0).epsilon(1e-12));
  const double below = jet_function(pr_star * (1.0 - 1e-10));
  const double above = jet_function(pr_star * (1.0 + 1e-10));
  CHECK(std::abs(above - below) < 1e-8);
  CHECK(jet_function(1.0) == 0.0);
  // Unchoked branch is the isentropic M_j^2 of Eq. 2.
  CHECK(jet_function(1.5) == Approx(5.0 * (std::pow(1.5, 2.0 / 7.0) - 1.0)).epsilon(1e-14));
  // Monotone increasing across PR*.
  double last = 0.0;
  for (double pr = 1.05; pr < 4.0; pr += 0.05) {
    CHECK(jet_function(pr) > last);
    last = jet_function(pr);
  }
  CHECK_THROWS_AS(jet_function(0.9), Error);
  CHECK_THROWS_AS(cmu_mach2_from_pressure_ratio(2.0, 0.0), Error);
}

TEST_CASE("Spanwise factor: empty, per element, stations, constant", "[aero]") {
  Blowing b;
  CHECK(spanwise_factor(b, 3, 10) == 1.0);
  b.spanwise_factor = {1.0, 0.9, 0.8, 0.7};  // 4 elements: one each
  CHECK(spanwise_factor(b, 2, 4) == 0.8);
  // 3 elements, 4 stations at span fractions 0, 1/3, 2/3, 1: element 1 midpoint 0.5.
  CHECK(spanwise_factor(b, 1, 3) == Approx(0.85).epsilon(1e-14));
  CHECK(spanwise_factor(b, 0, 3) == Approx(1.0 - 0.1 * 0.5).epsilon(1e-14));
  b.spanwise_factor = {1.0, 0.0};  // root to tip linear, 5 elements
  CHECK(spanwise_factor(b, 4, 5) == Approx(0.1).epsilon(1e-14));
  b.spanwise_factor = {0.6};
  CHECK(spanwise_factor(b, 7, 8) == 0.6);
  CHECK_THROWS_AS(spanwise_factor(b, 8, 8), Error);
}

TEST_CASE("Blowing schedules give C_mu at the normal Mach", "[aero]") {
  Blowing b;
  CHECK(blowing_cmu(b, 0.3, 0, 1) == 0.0);
  b.schedule = BlowingSchedule::ConstantCmu;
  b.cmu = 0.05;
  CHECK(blowing_cmu(b, 0.3, 0, 1) == 0.05);
  b.schedule = BlowingSchedule::ConstantPressureRatio;
  b.cmu_mach2 = 0.004;
  CHECK(blowing_cmu(b, 0.3, 0, 1) == Approx(0.004 / 0.09).epsilon(1e-14));
  b.spanwise_factor = {1.0, 0.5};
  CHECK(blowing_cmu(b, 0.3, 1, 2) == Approx(0.5 * 0.004 / 0.09).epsilon(1e-14));
  b.spanwise_factor.clear();
  b.schedule = BlowingSchedule::DuctPressure;
  b.pressure_ratio = 2.2602;
  b.slot_height_ratio = 0.0015;
  CHECK(blowing_cmu(b, 0.3, 0, 1) == Approx(0.004 / 0.09).epsilon(1e-4));
  CHECK_THROWS_AS(blowing_cmu(b, 0.0, 0, 1), Error);
  CHECK(std::string(to_string(BlowingSchedule::ConstantPressureRatio)) ==
        "constant_pressure_ratio");
}
