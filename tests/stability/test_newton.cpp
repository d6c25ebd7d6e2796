// Newton on the rational eigenproblem T(p) z = 0 (stability/roots.hpp) on forms with known roots:
// quadratic convergence, failure statuses, left vectors and root slopes, the pair solver at a
// double root, and the exactness of the neutral-pair deflation of the aircraft.
#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>

#include "ccflutter/stability/root_locus.hpp"
#include "ccflutter/stability/roots.hpp"
#include "ccflutter/study/config.hpp"

using namespace ccflutter;
using namespace ccflutter::stability;
using Eigen::MatrixXd;
using Eigen::VectorXcd;

namespace test_newton {

namespace {

/// A fixed coupling S: the forms S diag(f1, f2) S^-1 have the roots of the scalar f1, f2 and
/// vectors S e_i, with nothing diagonal left for Newton to exploit.
MatrixXd coupling() {
  MatrixXd S(2, 2);
  S << 1.0, 0.4, -0.3, 1.2;
  return S;
}

RationalForm coupled(const MatrixXd& M, const MatrixXd& C, const MatrixXd& K, std::vector<double> poles,
                     std::vector<MatrixXd> Q) {
  const MatrixXd S = coupling(), Si = S.inverse();
  RationalForm f;
  f.M = S * M * Si;
  f.C = S * C * Si;
  f.K = S * K * Si;
  f.poles = std::move(poles);
  for (auto& q : Q) f.Q.push_back(S * q * Si);
  return f;
}

/// f1 = p^2 + 0.4 p + (25 + t) - 2/(p + 3), f2 = p^2 + 0.1 p + 100 - 5/(p + 3).
RationalForm two_modes(double t = 0.0) {
  return coupled(MatrixXd::Identity(2, 2), Eigen::Vector2d(0.4, 0.1).asDiagonal(),
                 Eigen::Vector2d(25.0 + t, 100.0).asDiagonal(), {-3.0},
                 {MatrixXd(Eigen::Vector2d(2.0, 5.0).asDiagonal())});
}

/// Roots of (p^2 + c p + k)(p + 3) - q = 0 in the upper half plane, by the companion matrix.
std::vector<Complex> cubic_roots(double c, double k, double q) {
  // p^3 + (c + 3) p^2 + (3c + k) p + (3k - q)
  Eigen::Matrix3d companion = Eigen::Matrix3d::Zero();
  companion(0, 0) = -(c + 3);
  companion(0, 1) = -(3 * c + k);
  companion(0, 2) = -(3 * k - q);
  companion(1, 0) = companion(2, 1) = 1.0;
  std::vector<Complex> out;
  const Eigen::EigenSolver<Eigen::Matrix3d> es(companion);
  for (Complex p : es.eigenvalues())
    if (p.imag() > 0) out.push_back(p);
  return out;
}

VectorXcd column(int i) { return coupling().col(i).cast<Complex>(); }

}  // namespace

TEST_CASE("Newton on T(p) converges quadratically to a known root", "[stability][newton]") {
  const RationalForm form = two_modes();
  const auto roots = cubic_roots(0.4, 25.0, 2.0);
  REQUIRE(roots.size() == 1);
  const Complex exact = roots[0];
  const Complex start = exact + Complex(0.2, -0.15);
  std::vector<double> errors;
  for (int k = 1; k <= 6; ++k) {
    const NewtonRoot r = newton_root(form, start, column(0) + 0.1 * column(1), {false, 10.0, k, 1.0});
    errors.push_back(std::abs(r.p - exact));
  }
  INFO("errors " << errors[0] << " " << errors[1] << " " << errors[2] << " " << errors[3]);
  CHECK(errors[0] < 0.25 * std::abs(start - exact));
  for (std::size_t k = 0; k + 1 < errors.size() && errors[k] > 1e-10; ++k)
    CHECK(errors[k + 1] <= 2.0 * errors[k] * errors[k]);  // e_k+1 <= C e_k^2
  const NewtonRoot r = newton_root(form, start, column(0), {false, 10.0, 12, 1.0});
  REQUIRE(r.converged());
  CHECK(std::abs(r.p - exact) <= 1e-12 * std::abs(exact));
  CHECK(r.residual < 1e-14);
  CHECK(r.residual == Approx(rational_residual(form, r.p, r.z)).margin(1e-16));
  CHECK(r.iterations <= 6);
}

TEST_CASE("Newton reports failure: singular start, iteration limit, moving away, zero vector",
          "[stability][newton]") {
  // T(p) = diag(p^2 + 4, p^2 + 9) from p = 0: T'(0) z = 0, so the bordered Jacobian
  // [T, T' z; z^H, 0] is singular and Newton cannot move p.
  RationalForm uncoupled;
  uncoupled.M = MatrixXd::Identity(2, 2);
  uncoupled.C = MatrixXd::Zero(2, 2);
  uncoupled.K = Eigen::Vector2d(4.0, 9.0).asDiagonal();
  const NewtonRoot singular = newton_root(uncoupled, 0.0, Eigen::Vector2cd(1, 0));
  CHECK_FALSE(singular.converged());
  CHECK(singular.status == Convergence::NotFinite);
  CHECK(singular.z.size() == 2);  // the vector is always there
  // A start on a pole of T(p).
  CHECK(newton_root(two_modes(), Complex(-3.0, 0.0), column(0)).status == Convergence::NotFinite);

  const RationalForm form = two_modes();
  const Complex far = cubic_roots(0.4, 25.0, 2.0)[0] + Complex(1.5, 1.0);
  CHECK(newton_root(form, far, column(0), {false, 100.0, 1, 1.0}).status == Convergence::MaxIterations);
  CHECK(newton_root(form, far, column(0), {false, 1e-3, 12, 1.0}).status == Convergence::Failed);
  CHECK(newton_root(form, far, VectorXcd::Zero(2)).status == Convergence::NotFinite);
}

TEST_CASE("Newton accepts a root on its residual: an exact start needs no step", "[stability][newton]") {
  const RationalForm form = two_modes();
  const NewtonRoot r = newton_root(form, cubic_roots(0.4, 25.0, 2.0)[0], column(0));
  REQUIRE(r.converged());
  const NewtonRoot again = newton_root(form, r.p, r.z);
  CHECK(again.converged());
  CHECK(again.iterations == 0);
}

TEST_CASE("real Newton keeps p real and the left vector gives the analytic root slope", "[stability][newton]") {
  const RationalForm form = two_modes();
  // The real root of f1: (p^2 + 0.4 p + 25)(p + 3) = 2 near p = -3.
  const NewtonRoot real = newton_root(form, -2.9, column(0), {true, 1.0, 12, 1.0});
  REQUIRE(real.converged());
  CHECK(real.p.imag() == 0.0);
  const double p = real.p.real();
  CHECK(std::abs((p * p + 0.4 * p + 25) * (p + 3) - 2) < 1e-10);

  const Complex exact = cubic_roots(0.4, 25.0, 2.0)[0];
  const NewtonRoot r = newton_root(form, exact, column(0));
  REQUIRE(r.converged());
  Eigen::MatrixXcd T, dT;
  form.evaluate(r.p, T, dT);
  CHECK((T.adjoint() * r.y).norm() < 1e-10 * T.norm() * r.y.norm());
  CHECK(std::abs(r.y.dot(dT * r.z) - 1.0) < 1e-12);
  // d p / d t of f1 with K11 = 25 + t: -1 / f1'(p), f1' = 2 p + 0.4 + 2 / (p + 3)^2.
  const double delta = 1e-7;
  const Complex slope = root_derivative(form, two_modes(delta), delta, r);
  const Complex analytic = -1.0 / (2.0 * r.p + 0.4 + 2.0 / ((r.p + 3.0) * (r.p + 3.0)));
  CHECK(std::abs(slope - analytic) < 1e-6 * std::abs(analytic));
}

TEST_CASE("Newton without the left vector finds the same root, the exact slope needs the left vector",
          "[stability][newton]") {
  // T(p; t) = two_modes(t): the exact derivative along t is dK/dt = S e_1 e_1^T S^-1.
  RationalForm form = two_modes();
  const MatrixXd S = coupling();
  FormDerivative d;
  d.M = d.C = MatrixXd::Zero(2, 2);
  d.K = S.col(0) * S.inverse().row(0);
  d.poles = {0.0};
  d.Q = {MatrixXd::Zero(2, 2)};
  form.derivative = d;
  const Complex exact = cubic_roots(0.4, 25.0, 2.0)[0];
  const Complex start = exact + Complex(0.05, -0.02);
  const NewtonRoot with = newton_root(form, start, column(0), {false, 10.0, 12, 1.0});
  const NewtonRoot without = newton_root(form, start, column(0), {false, 10.0, 12, 1.0, false});
  REQUIRE(with.converged());
  REQUIRE(without.converged());
  CHECK(without.p == with.p);
  CHECK(without.iterations == with.iterations);
  CHECK(without.residual == with.residual);
  CHECK((without.z - with.z).norm() == 0.0);
  CHECK(without.y.size() == 0);
  // The slope from the exact derivative: -1 / f1'(p), as the difference quotient above.
  const Complex analytic = -1.0 / (2.0 * with.p + 0.4 + 2.0 / ((with.p + 3.0) * (with.p + 3.0)));
  CHECK(std::abs(root_derivative(form, with) - analytic) < 1e-12 * std::abs(analytic));
  CHECK_THROWS_AS(root_derivative(form, without), std::logic_error);
}

TEST_CASE("the pair solver finds both roots near a double real root", "[stability][newton]") {
  // f1 = (p - 1)^2 - d (a pair at 1 +- sqrt(d)), f2 = p^2 + 50 far away.
  const auto pair_form = [](double d) {
    return coupled(MatrixXd::Identity(2, 2), Eigen::Vector2d(-2.0, 0.0).asDiagonal(),
                   Eigen::Vector2d(1.0 - d, 50.0).asDiagonal(), {}, {});
  };
  for (double d : {0.04, -0.04, 1e-6, -1e-6}) {
    INFO("d = " << d);
    const RootPair pair = solve_pair(pair_form(d), 0.7, 1e-3, 1.0);
    REQUIRE(pair.converged());
    REQUIRE(pair.polished);
    CHECK(pair.center == Approx(1.0).epsilon(1e-12));
    CHECK(pair.discriminant == Approx(d).epsilon(1e-9));
    if (d > 0) {
      CHECK(pair.roots[0].p.real() == Approx(1.0 + std::sqrt(d)).epsilon(1e-12));
      CHECK(pair.roots[1].p.real() == Approx(1.0 - std::sqrt(d)).epsilon(1e-12));
    } else {
      CHECK(pair.roots[0].p.imag() == Approx(std::sqrt(-d)).epsilon(1e-9));
    }
  }
  // Within rounding of the double root: the quadratic model, not polished.
  const RootPair tight = solve_pair(pair_form(1e-22), 0.9, 1e-3, 1.0);
  REQUIRE(tight.converged());
  CHECK_FALSE(tight.polished);
  CHECK(tight.center == Approx(1.0).epsilon(1e-9));
  CHECK(std::abs(tight.discriminant) < 1e-14);
  // Not allowed to move to the stationary point: the solver says so.
  const RootPair none = solve_pair(two_modes(), 50.0, 1e-3, 1e-6);
  CHECK_FALSE(none.converged());
}

TEST_CASE("the deflated aircraft form has every root of T(p) but the neutral pair",
          "[stability][newton]") {
  study::Value tree = study::load_yaml_file(std::string(CCFLUTTER_SOURCE_DIR) + "/configs/baseline.yaml");
  study::set_path(tree, "wing.blowing",
                  study::parse_yaml("{schedule: constant_pressure_ratio, cmu_mach2: 0.004}", "--set"));
  study::InputCache cache;
  const auto c = study::parse_case_config(tree, cache).definition;
  const auto structure = std::make_shared<const StructuralCase>(build_structure(c));
  const AeroelasticModel model(c, structure);
  const auto neutral = neutral_subspace(model);
  REQUIRE(neutral);
  for (double v : {100.0, 392.0, 700.0}) {
    const ModalSystem system = model.modal_system(v);
    const RationalForm full = rational_form(system, std::nullopt, v);
    const RationalForm deflated = rational_form(system, neutral, v);
    // det T(p) = p^2 det T~(p) / det[U, P, e_2, ...].
    Eigen::MatrixXd Z = Eigen::MatrixXd::Identity(full.modes(), full.modes());
    Z.col(0) = neutral->plunge;
    Z.col(1) = neutral->pitch;
    for (Complex p : {Complex(0.3, 2.0), Complex(-1.0, 15.0), Complex(2.0, 0.0)}) {
      Eigen::MatrixXcd T, Td;
      full.evaluate(p, T);
      deflated.evaluate(p, Td);
      const Complex lhs = T.determinant(), rhs = p * p * Td.determinant() / Z.determinant();
      INFO("V = " << v << " p = " << p);
      CHECK(std::abs(lhs - rhs) <= 1e-9 * std::abs(lhs));
    }
    // sign det T~(0) = (-1)^(number of positive real roots).
    int positive = 0;
    for (const auto& cand : solve_roots(system, v, neutral).candidates)
      positive += cand.is_real() && cand.p.real() > 0;
    CHECK(zero_crossing_sign(deflated) == (positive % 2 == 1));
  }
}

}  // namespace test_newton
