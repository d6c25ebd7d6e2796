// The exact derivative of the rational form along its family parameter (roots.hpp
// FormDerivative, AeroelasticModel::modal_system_derivative): dT/dV at fixed p and the root slope
// dp/dV = -y^H T_V z against a sixth-order central difference of whole forms inside one smooth
// piece of the airfoil data, on the baseline aircraft with high blowing (reduced, full, spanwise
// blowing, monotone table, Wagner) and for the density family of the start.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>

#include "ccflutter/stability/root_locus.hpp"
#include "ccflutter/stability/roots.hpp"
#include "ccflutter/stability/sensitivity.hpp"
#include "ccflutter/study/config.hpp"

using namespace ccflutter;
using namespace ccflutter::stability;
using Eigen::MatrixXcd;

namespace test_form_derivative {

namespace {

CaseDefinition baseline_high_blowing(const std::string& overlay = "") {
  study::Value tree = study::load_yaml_file(std::string(CCFLUTTER_SOURCE_DIR) + "/configs/baseline.yaml");
  study::set_path(tree, "wing.blowing",
                  study::parse_yaml("{schedule: constant_pressure_ratio, cmu_mach2: 0.004}", "--set"));
  if (!overlay.empty()) {
    const study::Value extra = study::parse_yaml(overlay, "--set");
    for (const auto& e : extra.entries()) study::set_path(tree, e.key, e.value);
  }
  study::InputCache cache;
  return study::parse_case_config(tree, cache).definition;
}

/// Sixth-order central difference of f at x with step h.
MatrixXcd central6(const std::function<MatrixXcd(double)>& f, double x, double h) {
  return (45.0 * (f(x + h) - f(x - h)) - 9.0 * (f(x + 2 * h) - f(x - 2 * h)) + (f(x + 3 * h) - f(x - 3 * h))) /
         (60.0 * h);
}

/// ||analytic - difference|| / ||difference|| over a few p, T_t from the family's exact derivative.
double worst_form_error(const RootFamily& family, double t, double h) {
  double worst = 0.0;
  const RationalForm exact = family.form_with_derivative(t);
  REQUIRE(exact.derivative);
  for (Complex p : {Complex(0.0, 20.0), Complex(-3.0, 60.0), Complex(-1.0, 150.0), Complex(0.5, 0.0)}) {
    MatrixXcd Tt;
    exact.evaluate_derivative(p, Tt);
    const MatrixXcd fd = central6(
        [&](double x) {
          MatrixXcd T;
          family.form(x).evaluate(p, T);
          return T;
        },
        t, h);
    worst = std::max(worst, (Tt - fd).norm() / fd.norm());
  }
  return worst;
}

}  // namespace

TEST_CASE("dT/dV of the rational form equals a high-order difference of whole forms",
          "[stability][derivative]") {
  struct Variant {
    const char* name;
    std::string overlay;
  };
  for (const Variant& variant :
       {Variant{"reduced", ""}, Variant{"full solver", "{analysis.solver: full}"},
        Variant{"spanwise blowing", "{wing.blowing.spanwise_factor: [1.0, 0.5]}"},
        Variant{"wagner", "{aero.model: wagner}"}}) {
    CaseDefinition c = baseline_high_blowing(variant.overlay);
    const auto structure = std::make_shared<const StructuralCase>(build_structure(c));
    const AeroelasticModel model(c, structure);
    const AirspeedFamily family(model);
    for (double v : {150.0, 392.0, 700.0}) {
      // A step that keeps every lookup of the stencil in one grid cell of the table.
      const double h = smooth_half_width(c, v, 1e-3 * v) / 3.0;
      REQUIRE(h > 1e-6 * v);
      INFO(variant.name << ", V = " << v << ", h = " << h);
      CHECK(worst_form_error(family, v, h) < 1e-7);
    }
  }
}

TEST_CASE("dT/dV with a monotone (PCHIP) airfoil table", "[stability][derivative]") {
  CaseDefinition c = baseline_high_blowing();
  auto table = std::make_shared<aero::AirfoilTable>(*c.airfoil.table);
  table->interpolation = aero::Interpolation::Monotone;
  c.airfoil.table = table;
  const auto structure = std::make_shared<const StructuralCase>(build_structure(c));
  const AeroelasticModel model(c, structure);
  const AirspeedFamily family(model);
  for (double v : {200.0, 600.0}) {
    const double h = smooth_half_width(c, v, 1e-3 * v) / 3.0;
    REQUIRE(h > 1e-6 * v);
    INFO("V = " << v);
    CHECK(worst_form_error(family, v, h) < 1e-7);
  }
}

TEST_CASE("dT/dtheta of the blowing level (forward mode) equals a high-order difference of whole forms",
          "[stability][derivative]") {
  // FlightRate::blowing_level = 1 at fixed airspeed: the exact T_theta of the sensitivities for
  // theta = wing.blowing.cmu_mach2 (constant_pressure_ratio) or wing.blowing.cmu (constant_cmu).
  struct Variant {
    const char* name;
    std::string overlay;
  };
  for (const Variant& variant :
       {Variant{"constant_pressure_ratio", ""}, Variant{"full solver", "{analysis.solver: full}"},
        Variant{"spanwise blowing", "{wing.blowing.spanwise_factor: [1.0, 0.5]}"},
        Variant{"constant_cmu", "{wing.blowing: {schedule: constant_cmu, cmu: 0.0305}}"}}) {
    const CaseDefinition c = baseline_high_blowing(variant.overlay);
    const bool per_mach2 = c.blowing.schedule == aero::BlowingSchedule::ConstantPressureRatio;
    const double level = per_mach2 ? c.blowing.cmu_mach2 : c.blowing.cmu;
    const auto at_level = [&](double x) {
      CaseDefinition d = c;
      (per_mach2 ? d.blowing.cmu_mach2 : d.blowing.cmu) = x;
      return d;
    };
    const auto structure = std::make_shared<const StructuralCase>(build_structure(c));
    const AeroelasticModel model(c, structure);
    const auto neutral = neutral_subspace(model);
    for (double v : {392.0, 700.0}) {
      // The largest step (halving from 5e-3 of the level) whose stencil stays in one table cell.
      double h = 5e-3 * level;
      while (h > 1e-5 * level && (aero_piece(at_level(level - 3 * h), v) != aero_piece(c, v) ||
                                  aero_piece(at_level(level + 3 * h), v) != aero_piece(c, v)))
        h *= 0.5;
      INFO(variant.name << ", V = " << v);
      REQUIRE(h > 1e-5 * level);
      const RationalForm exact = rational_form(model.modal_system_derivative(v, 1.0, {0.0, 0.0, 1.0}, false), neutral, v, 0.0);
      for (Complex p : {Complex(0.0, 20.0), Complex(-3.0, 60.0), Complex(-1.0, 150.0), Complex(0.5, 0.0)}) {
        MatrixXcd Tt;
        exact.evaluate_derivative(p, Tt);
        const MatrixXcd fd = central6(
            [&](double x) {
              const AeroelasticModel m(at_level(x), structure);
              MatrixXcd T;
              rational_form(m.modal_system(v, 1.0, false), neutral_subspace(m), v).evaluate(p, T);
              return T;
            },
            level, h);
        INFO(variant.name << ", V = " << v << ", p = " << p << ", h = " << h / level << " of the level");
        CHECK((Tt - fd).norm() / fd.norm() < 1e-7);
      }
    }
  }
}

TEST_CASE("dT/ds of the density family of the start", "[stability][derivative]") {
  const CaseDefinition c = baseline_high_blowing();
  const auto structure = std::make_shared<const StructuralCase>(build_structure(c));
  const AeroelasticModel model(c, structure);
  const DensityFamily family(model, 392.0);
  for (double s : {0.01, 0.5, 1.0}) {
    INFO("s = " << s);
    CHECK(worst_form_error(family, s, 1e-3 * s) < 1e-7);
  }
}

TEST_CASE("root slope dp/dV from the exact dT/dV equals a difference of converged roots",
          "[stability][derivative]") {
  const CaseDefinition c = baseline_high_blowing();
  const auto structure = std::make_shared<const StructuralCase>(build_structure(c));
  const AeroelasticModel model(c, structure);
  const RootLocus locus(model, {100.0, 700.0});
  const double v = 392.0;
  const double h = smooth_half_width(c, v, 1e-3 * v) / 3.0;
  REQUIRE(h > 1e-6 * v);
  const std::size_t k = locus.interval(v);
  for (int mode = 0; mode < locus.tracked_modes(); ++mode) {
    const auto r = locus.at(k, mode, v, true);
    REQUIRE(r);
    if (r->kind() != RootKind::Oscillatory) continue;
    const auto root_at = [&](double x) {
      const NewtonRoot n = newton_root(locus.form(x), r->p, r->z, {false, 1.0, 20, locus.scale()});
      REQUIRE(n.converged());
      return MatrixXcd::Constant(1, 1, n.p);
    };
    const Complex fd = central6(root_at, v, h)(0, 0);
    INFO("mode " << locus.labels()[mode] << ": dp/dV = " << r->dp << ", difference " << fd);
    CHECK(std::abs(r->dp - fd) <= 1e-7 * std::abs(fd) + 1e-9 * std::abs(r->p) / v);
  }
}

}  // namespace test_form_derivative
