// Structural model and in-vacuo modes against VALIDATION.md V1, V3 and V4.
#include <catch2/catch.hpp>

#include <cmath>

#include "ccflutter/structure/modes.hpp"
#include "ccflutter/structure/structural_model.hpp"

using namespace ccflutter::structure;

namespace {

// A uniform wing with round numbers (consistent units; EI/(m L^4) = 1).
WingProperties uniform_wing(int elements) {
  WingProperties w;
  w.semispan = 1.0;
  w.chord = 0.1;
  w.mass_per_length = 1.0;
  w.inertia_per_length = 0.01;
  w.EI = 1.0;
  w.GJ = 1000.0;  // torsion well above the first bending modes
  w.elements = elements;
  return w;
}

double bending_lambda(const WingProperties& w, double omega) {
  return std::sqrt(omega / std::sqrt(w.EI / (w.mass_per_length * std::pow(w.semispan, 4))));
}

const ModeInfo& nth(const ModalBasis& b, const std::string& label) {
  for (const auto& m : b.modes)
    if (m.label == label) return m;
  FAIL("mode " << label << " not found");
  return b.modes.front();
}

}  // namespace

TEST_CASE("cantilever bending frequencies match the analytic values within 0.01 % at 16 elements",
          "[structure]") {
  const auto w = uniform_wing(16);
  const auto basis = compute_modes(build_wing_model(w, Support::Cantilever), 4);
  const double lambdas[3] = {1.875104, 4.694091, 7.854757};
  for (int i = 0; i < 3; ++i) {
    const auto& m = nth(basis, std::to_string(i + 1) + "B");
    const double exact = lambdas[i] * lambdas[i];
    INFO("mode " << m.label);
    CHECK(std::abs(m.frequency - exact) / exact < 1e-4);
  }
}

TEST_CASE("first bending lambda^2 error is +0.0033 % at 4 elements", "[structure]") {
  const auto w = uniform_wing(4);
  const auto basis = compute_modes(build_wing_model(w, Support::Cantilever), 1);
  const double exact = 1.875104 * 1.875104;
  const double error = basis.modes[0].frequency / exact - 1.0;
  CHECK(error > 0.0);
  CHECK(error == Approx(3.3e-5).margin(0.5e-5));
}

TEST_CASE("first torsion frequency converges as h^2 with error pi^2/(96 N^2)", "[structure]") {
  WingProperties w = uniform_wing(4);
  w.EI = 100.0;  // first bending 35 rad/s, well above the first torsion mode (1.57)
  w.GJ = 1.0;
  w.inertia_per_length = 1.0;
  const double exact = 0.5 * M_PI * std::sqrt(w.GJ / (w.inertia_per_length * w.semispan * w.semispan));
  double previous = 0.0;
  for (int n : {4, 8, 16}) {
    w.elements = n;
    const auto basis = compute_modes(build_wing_model(w, Support::Cantilever), 1);
    REQUIRE(basis.modes[0].label == "1T");
    const double error = basis.modes[0].frequency / exact - 1.0;
    const double predicted = M_PI * M_PI / (96.0 * n * n);
    INFO("N = " << n << " error " << error << " predicted " << predicted);
    CHECK(std::abs(error - predicted) < 0.1 * predicted);
    if (previous > 0) CHECK(previous / error == Approx(4.0).epsilon(0.02));  // O(h^2)
    previous = error;
  }
}

TEST_CASE("cantilever with a tip mass matches the frequency equation roots", "[structure]") {
  for (auto [ratio, lambda] : {std::pair{0.2, 1.61640}, std::pair{1.0, 1.24792}}) {
    WingProperties w = uniform_wing(32);
    w.point_masses.push_back({w.semispan, ratio * w.mass_per_length * w.semispan, 0.0, 0.0});
    const auto basis = compute_modes(build_wing_model(w, Support::Cantilever), 1);
    INFO("r = " << ratio);
    CHECK(bending_lambda(w, basis.modes[0].frequency) == Approx(lambda).epsilon(1e-5));
  }
}

TEST_CASE("a massless fuselage gives the guided-root (symmetric free-free) values", "[structure]") {
  // Unswept root at the CG: w' = 0 at the root, w free: the symmetric modes of a free-free beam
  // of length 2L, lambda_2L = 4.73004 (and 10.9956), i.e. 2.36502 and 5.49780 on L.
  const auto w = uniform_wing(24);
  const FuselageProperties none{0.0, 0.0};
  const auto basis = compute_modes(build_wing_model(w, Support::Aircraft, &none), 2);
  CHECK(bending_lambda(w, nth(basis, "1B").frequency) == Approx(2.36502).epsilon(1e-5));
  CHECK(bending_lambda(w, nth(basis, "2B").frequency) == Approx(5.49780).epsilon(1e-5));
  CHECK(2.0 * bending_lambda(w, nth(basis, "1B").frequency) == Approx(4.73004).epsilon(1e-5));
}

TEST_CASE("an aircraft has exactly two zero-frequency modes", "[structure]") {
  WingProperties w = uniform_wing(10);
  w.sweep = 30.0 * M_PI / 180.0;
  w.root_offset = 0.1;
  w.cg_offset = 0.2;
  const FuselageProperties f{5.0, 2.0};
  const auto model = build_wing_model(w, Support::Aircraft, &f);
  // Shift-invert resolves the smallest eigenvalues to the accuracy of the shift (a dense solve
  // only to eps * w_max^2, i.e. |w| ~ 1e-4 here).
  const auto all = compute_modes(model, 3, EigenMethod::ShiftInvert);
  const double first_elastic = all.modes[2].frequency;
  // The pencil has exactly two eigenvalues at zero: the Rayleigh quotients of the exact rigid
  // motions vanish and the third eigenvalue is the first elastic one, far from zero.
  for (const Eigen::VectorXd& v : {model.rigid_plunge, model.rigid_pitch}) {
    const double w2 = v.dot(model.stiffness * v) / v.dot(model.mass * v);
    CHECK(std::sqrt(std::abs(w2)) < 1e-6 * first_elastic);
  }
  CHECK(first_elastic > 0.1);
  // The exact rigid motions carry no strain energy.
  CHECK((model.stiffness * model.rigid_plunge).norm() < 1e-9);
  CHECK((model.stiffness * model.rigid_pitch).norm() < 1e-9);
  const auto basis = compute_modes(model, 3);
  REQUIRE(basis.modes[0].label == "PL");
  REQUIRE(basis.modes[1].label == "PT");
  // Retained modes are mass-orthonormal and the plunge column is pure plunge.
  const Eigen::MatrixXd g = basis.shapes.transpose() * model.mass * basis.shapes;
  CHECK((g - Eigen::MatrixXd::Identity(5, 5)).norm() < 1e-10);
  const Eigen::VectorXd pl = basis.shapes.col(0) / basis.shapes(0, 0);
  CHECK((pl - model.rigid_plunge).norm() < 1e-12);
}

TEST_CASE("elastic frequencies tend to the cantilever values as the fuselage grows", "[structure]") {
  WingProperties w = uniform_wing(12);
  w.sweep = 20.0 * M_PI / 180.0;
  w.root_offset = 0.2;
  w.GJ = 30.0;
  w.cg_offset = 0.1;
  const auto cantilever = compute_modes(build_wing_model(w, Support::Cantilever), 3);
  const FuselageProperties huge{1e8, 1e8};
  const auto aircraft = compute_modes(build_wing_model(w, Support::Aircraft, &huge), 3);
  for (int i = 0; i < 3; ++i) {
    INFO(cantilever.modes[i].label);
    CHECK(aircraft.modes[i + 2].label == cantilever.modes[i].label);
    CHECK(aircraft.modes[i + 2].frequency ==
          Approx(cantilever.modes[i].frequency).epsilon(1e-4));
  }
}

TEST_CASE("Goland wing coupled frequencies are 7.664, 15.253, 38.835 Hz", "[structure][validation]") {
  // VALIDATION.md V3 (Goland 1945), SI.
  WingProperties w;
  w.semispan = 6.096;
  w.chord = 1.8288;
  w.elastic_axis = -0.34;
  w.cg_offset = 0.2;
  w.mass_per_length = 35.71;
  w.inertia_per_length = 8.64;
  w.EI = 9.77e6;
  w.GJ = 0.99e6;
  w.elements = 20;
  const auto basis = compute_modes(build_wing_model(w, Support::Cantilever), 3);
  const double reference[3] = {7.664, 15.253, 38.835};
  for (int i = 0; i < 3; ++i) {
    const double hz = basis.modes[i].frequency / (2 * M_PI);
    INFO("mode " << i << " " << basis.modes[i].label << " " << hz << " Hz");
    CHECK(std::abs(hz - reference[i]) / reference[i] < 3e-3);
  }
  // Coupled: the third is torsion-dominant by strain energy (MODEL §1).
  CHECK(basis.modes[0].label == "1B");
  CHECK(basis.modes[1].label == "1T");
}

TEST_CASE("dense and Spectra shift-invert solves agree", "[structure]") {
  WingProperties w = uniform_wing(60);
  w.sweep = 0.3;
  w.cg_offset = 0.3;
  w.GJ = 20.0;
  const FuselageProperties f{3.0, 1.0};
  const auto model = build_wing_model(w, Support::Aircraft, &f);
  const auto dense = compute_modes(model, 4, EigenMethod::Dense);
  const auto sparse = compute_modes(model, 4, EigenMethod::ShiftInvert);
  for (int i = 0; i < 6; ++i) {
    CHECK(sparse.modes[i].label == dense.modes[i].label);
    // the dense solve is accurate to eps w_max^2 / w^2, about 1e-9 relative at 60 elements
    CHECK(sparse.modes[i].frequency == Approx(dense.modes[i].frequency).epsilon(1e-7).margin(1e-9));
    const double mac = std::abs(sparse.shapes.col(i).dot(model.mass * dense.shapes.col(i)));
    CHECK(mac == Approx(1.0).epsilon(1e-8));
  }
}

TEST_CASE("a unit fuselage pitch gives every strip alpha = 1/cos(sweep)", "[structure]") {
  for (double deg : {-45.0, 0.0, 30.0, 45.0}) {
    WingProperties w = uniform_wing(8);
    w.sweep = deg * M_PI / 180.0;
    w.root_offset = 0.3;
    const FuselageProperties f{5.0, 2.0};
    const auto model = build_wing_model(w, Support::Aircraft, &f);
    const Eigen::VectorXd full = model.to_full * model.rigid_pitch;
    for (const auto& s : model.strips) {
      Eigen::VectorXd q(s.dofs.size());
      for (int i = 0; i < s.dofs.size(); ++i) q(i) = full(s.dofs(i));
      const Eigen::Vector3d r = s.shape * q;  // w, w', phi
      const double alpha = r(2) - r(1) * std::tan(w.sweep);  // MODEL §2, Eq. 11 sweep term
      CHECK(alpha == Approx(1.0 / std::cos(w.sweep)).epsilon(1e-12));
      // the strip's plunge follows the rigid rotation about O: w = -x theta0
      CHECK(r(0) == Approx(-(w.root_offset + s.station * std::sin(w.sweep))).epsilon(1e-12));
    }
  }
}
