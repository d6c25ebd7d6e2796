// The robust numerical helpers of the stability layer (stability/numerics.hpp): the realness
// test, the bracketed zero finder and the cubic Hermite models.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "ccflutter/stability/numerics.hpp"

using namespace ccflutter::stability;

namespace test_numerics {

namespace {

ScalarFunction with_slope(std::function<double(double)> f, std::function<double(double)> df) {
  return [f, df](double x) { return Sample{x, f(x), df ? df(x) : std::nan(""), true}; };
}

}  // namespace

TEST_CASE("a root is real when its imaginary part is below 1e-9 of its size", "[stability][numerics]") {
  CHECK(is_real_root({2.0, 0.0}));
  CHECK(is_real_root({2.0, 1e-10}));
  CHECK_FALSE(is_real_root({2.0, 1e-7}));
  CHECK_FALSE(is_real_root({0.0, 1e-300}));               // purely imaginary, however small
  CHECK(is_real_root({0.0, 1e-12}, 1.0));                   // the floor guards roots at zero
  CHECK_FALSE(is_real_root({0.0, 1e-6}, 1.0));
}

TEST_CASE("find_zero converges fast with a slope and to 1e-12 without one", "[stability][numerics]") {
  const auto f = [](double x) { return std::exp(x) - 2.0; };
  const auto df = [](double x) { return std::exp(x); };
  const ScalarFunction newton = with_slope(f, df), secant = with_slope(f, nullptr);
  const ScalarZero a = find_zero(newton, newton(0.0), newton(2.0), 1e-13);
  CHECK(a.status == Convergence::Converged);
  CHECK(a.x == Approx(std::log(2.0)).epsilon(1e-12));
  CHECK(a.evaluations <= 8);
  const ScalarZero b = find_zero(secant, secant(0.0), secant(2.0), 1e-13);
  CHECK(b.status == Convergence::Converged);
  CHECK(b.x == Approx(std::log(2.0)).epsilon(1e-12));
  CHECK(b.evaluations <= 20);
}

TEST_CASE("find_zero finds the jump of a discontinuous function and reports its status",
          "[stability][numerics]") {
  const ScalarFunction step = [](double x) { return Sample{x, x < 0.3 ? -1.0 : 2.0, 0.0, true}; };
  const ScalarZero z = find_zero(step, step(0.0), step(1.0), 1e-10);
  CHECK(z.status == Convergence::Converged);
  CHECK(z.x == Approx(0.3).margin(1e-9));

  const ScalarFunction positive = with_slope([](double x) { return 1.0 + x * x; }, nullptr);
  CHECK(find_zero(positive, positive(-1.0), positive(1.0), 1e-10).status == Convergence::NoBracket);

  const ScalarFunction cubic = with_slope([](double x) { return x * x * x - 0.2; }, nullptr);
  CHECK(find_zero(cubic, cubic(0.0), cubic(1.0), 1e-15, 2).status == Convergence::MaxIterations);
  const ScalarFunction linear = with_slope([](double x) { return x - 0.5; }, nullptr);

  const ScalarFunction broken = [](double x) { return Sample{x, 0, 0, false}; };
  CHECK(find_zero(broken, linear(0.0), linear(1.0), 1e-10).status == Convergence::Failed);

  Sample inf = linear(1.0);
  inf.f = std::numeric_limits<double>::infinity();
  CHECK(find_zero(linear, linear(0.0), inf, 1e-10).status == Convergence::NotFinite);
}

TEST_CASE("find_zero at an end: a zero end value is the sign change itself", "[stability][numerics]") {
  const ScalarFunction f = with_slope([](double x) { return x; }, [](double) { return 1.0; });
  // f(0) = 0 is "not below", f(-1) < 0: the change is at 0.
  const ScalarZero z = find_zero(f, f(-1.0), f(0.0), 1e-12);
  CHECK(z.x == 0.0);
  CHECK(z.evaluations == 0);
  const ScalarFunction g = with_slope([](double x) { return -x; }, [](double) { return -1.0; });
  const ScalarZero w = find_zero(g, g(0.0), g(1.0), 1e-12);  // g(0) = 0 not below, g(1) < 0
  CHECK(w.x == 0.0);
}

TEST_CASE("the cubic Hermite model is exact on cubics and finds their stationary points",
          "[stability][numerics]") {
  // f = (x - 1)(x - 2)(x - 4) on [0, 5]: stationary points 1.4514 and 3.2153.
  const auto f = [](double x) { return (x - 1) * (x - 2) * (x - 4); };
  const auto df = [](double x) { return 3 * x * x - 14 * x + 14; };
  const Hermite h{0.0, 5.0, f(0), f(5), df(0), df(5)};
  for (double x : {0.3, 1.7, 2.9, 4.6}) {
    CHECK(h.value(x) == Approx(f(x)).margin(1e-12));
    CHECK(h.slope(x) == Approx(df(x)).margin(1e-12));
  }
  const auto st = h.stationary_points();
  REQUIRE(st.size() == 2);
  CHECK(st[0] == Approx((14 - std::sqrt(28.0)) / 6).epsilon(1e-12));
  CHECK(st[1] == Approx((14 + std::sqrt(28.0)) / 6).epsilon(1e-12));
  // A monotone model has none.
  CHECK(Hermite{0, 1, 0, 1, 1, 1}.stationary_points().empty());
  // Complex extrapolation from two knots.
  const std::complex<double> p = hermite(0.0, {1, 2}, {1, 0}, 1.0, {2, 2}, {1, 0}, 2.0);
  CHECK(p.real() == Approx(3.0));
  CHECK(p.imag() == Approx(2.0));
}

}  // namespace test_numerics
