// Mode tracking on synthetic loci with known answers: the eigen-path tracker (ModeTracker:
// assignment on MAC and distance) and the continuation (Newton on T(p; t) with its own steps):
// veering, a true crossing, the coalescence of two modes, and a complex pair splitting into two
// real roots and rejoining, where the mode must report its less stable real root.
#include <catch2/catch.hpp>

#include <cmath>

#include "ccflutter/stability/continuation.hpp"
#include "ccflutter/stability/tracking.hpp"

using namespace ccflutter::stability;
using Eigen::MatrixXd;
using Eigen::VectorXcd;

namespace test_tracking {

namespace {

VectorXcd unit_vector(int n, int i) {
  VectorXcd e = VectorXcd::Zero(n);
  e(i) = 1.0;
  return e;
}

Candidate candidate(Complex p, VectorXcd z) {
  Candidate c;
  c.p = p;
  c.z = z.normalized();
  return c;
}

/// Veering: K(t) = [[100 + 10 t, 1], [1, 100 - 10 t]]: frequencies sqrt(100 -+ sqrt(100 t^2 + 1))
/// that approach at t = 0 without crossing while the vectors turn from e1, e2 to e2, e1.
RootSet veering(double t) {
  Eigen::Matrix2d K;
  K << 100 + 10 * t, 1, 1, 100 - 10 * t;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(K);
  RootSet s;
  for (int i = 0; i < 2; ++i)
    s.candidates.push_back(candidate({0.0, std::sqrt(es.eigenvalues()(i))}, es.eigenvectors().col(i).cast<Complex>()));
  s.candidates.push_back(candidate({-30.0, 0.0}, VectorXcd::Ones(2)));  // an aerodynamic lag root
  return s;
}

/// A pair -0.1 +- sqrt(t^2 - 1): complex for |t| < 1, two real roots beyond, vector e1; and an
/// unrelated mode at 20i with vector e2.
RootSet splitting(double t) {
  RootSet s;
  const double d = t * t - 1.0;
  if (d < 0) {
    s.candidates.push_back(candidate({-0.1, std::sqrt(-d)}, unit_vector(2, 0)));
  } else {
    s.candidates.push_back(candidate(-0.1 + std::sqrt(d), unit_vector(2, 0)));
    s.candidates.push_back(candidate(-0.1 - std::sqrt(d), unit_vector(2, 0)));
  }
  s.candidates.push_back(candidate({0.0, 20.0}, unit_vector(2, 1)));
  return s;
}

TrackState initial(const RootSet& roots, std::vector<int> order) {
  TrackState s;
  for (int k : order) {
    s.roots.push_back(TrackedRoot::single(roots.candidates[k].p, roots.candidates[k].z));
    s.confidence.push_back(1.0);
    s.flagged.push_back(0);
  }
  return s;
}

}  // namespace

TEST_CASE("the eigen-path tracker follows veering branches (no swap of frequencies)",
          "[stability][tracking]") {
  const ModeTracker tracker({}, 10.0);
  TrackState s = initial(veering(-1.0), {0, 1});
  s.t = -1.0;
  TrackState before = s;
  for (int k = 1; k <= 40; ++k) {
    const double t = -1.0 + k * 0.05;
    TrackState next = tracker.match(veering(t), t, s, k > 1 ? &before : nullptr);
    before = s;
    s = next;
    CHECK(s.roots[0].p.imag() < s.roots[1].p.imag());  // the lower branch stays lower
  }
  CHECK(mac(s.roots[0].z, unit_vector(2, 1)) > 0.99);  // and its vector turned from e1 to e2
}

TEST_CASE("the eigen-path tracker reports the less stable real root of a split pair and rejoins",
          "[stability][tracking]") {
  const ModeTracker tracker({}, 1.0);
  TrackState s = initial(splitting(0.0), {0, 1});
  s.t = 0.0;
  const auto step = [&](double t) { s = tracker.advance([](double x) { return splitting(x); }, s, nullptr, t); };
  for (double t = 0.1; t <= 1.5001; t += 0.1) {
    step(t);
    const double d = t * t - 1.0;
    INFO("t = " << t << " p = " << s.roots[0].p);
    if (d > 1e-9) {
      REQUIRE(s.roots[0].kind() == RootKind::RealPair);
      CHECK(s.roots[0].p.real() == Approx(-0.1 + std::sqrt(d)));  // the larger real root
      CHECK(s.roots[0].partner.real() == Approx(-0.1 - std::sqrt(d)));
    } else if (d < -1e-9) {
      CHECK(s.roots[0].kind() == RootKind::Oscillatory);
    }
    CHECK(s.roots[1].p == Complex(0.0, 20.0));
  }
  for (double t = 1.4; t >= -0.0001; t -= 0.1) {  // and back: the pair rejoins
    step(t);
    if (t < 0.95) CHECK(s.roots[0].kind() == RootKind::Oscillatory);
  }
  CHECK(s.roots[0].p.imag() == Approx(1.0));
}

// ------------------------------------------------------------------ the continuation

namespace {

MatrixXd coupling() {
  MatrixXd S(2, 2);
  S << 1.0, 0.3, -0.2, 1.1;
  return S;
}

/// S diag(f1, f2) S^-1 with f1 = (p - m)^2 - d(t), f2 = p^2 + 0.2 p + 400: a pair that splits
/// into two real roots where d(t) = 0.04 - 0.1 (t - 1)^2 turns positive and rejoins where it
/// turns negative again (t = 1 -+ sqrt(0.4)).
RationalForm split_family(double t, double m) {
  const double d = 0.04 - 0.1 * (t - 1) * (t - 1);
  const MatrixXd S = coupling(), Si = S.inverse();
  RationalForm f;
  f.M = MatrixXd::Identity(2, 2);
  f.C = S * Eigen::Vector2d(-2 * m, 0.2).asDiagonal() * Si;
  f.K = S * Eigen::Vector2d(m * m - d, 400.0).asDiagonal() * Si;
  return f;
}

TrackState start_from(const RationalForm& form, const std::vector<std::pair<Complex, VectorXcd>>& guesses,
                      double t) {
  TrackState s;
  s.t = t;
  for (const auto& [p, z] : guesses) {
    const NewtonRoot r = newton_root(form, p, z);
    REQUIRE(r.converged());
    s.roots.push_back(TrackedRoot::single(r.p, r.z, r.residual));
    s.confidence.push_back(1.0);
    s.flagged.push_back(0);
  }
  return s;
}

}  // namespace

TEST_CASE("the continuation steps across a split and a rejoin and reports the less stable real root",
          "[stability][tracking][continuation]") {
  for (double m : {-0.5, 0.05}) {
    const FunctionFamily family([m](double t) { return split_family(t, m); });
    ContinuationOptions o;
    o.t_begin = 0.0;
    o.t_end = 2.0;
    o.scale = 1e-3;
    o.max_step = 0.5;
    o.min_step = 1e-9;
    Continuation c(family, o, TrackingOptions{});
    const MatrixXd S = coupling();
    const TrackState start = start_from(
        family.form(0.0),
        {{Complex(m, std::sqrt(0.06)), S.col(0).cast<Complex>()}, {Complex(-0.1, 20.0), S.col(1).cast<Complex>()}},
        0.0);
    const auto knots = c.run(start);
    CHECK(c.counts().eigen_steps == 0);
    CHECK(c.counts().transitions == 2);
    const double t1 = 1 - std::sqrt(0.4), t2 = 1 + std::sqrt(0.4);
    for (const auto& k : knots) {
      const double d = 0.04 - 0.1 * (k.t - 1) * (k.t - 1);
      const TrackedRoot& r = k.roots[0];
      INFO("m = " << m << " t = " << k.t << " p = " << r.p);
      if (d > 0) {
        REQUIRE(r.kind() == RootKind::RealPair);
        CHECK(r.p.real() == Approx(m + std::sqrt(d)).margin(1e-12));  // the less stable one
        CHECK(r.partner.real() == Approx(m - std::sqrt(d)).margin(1e-12));
      } else {
        REQUIRE(r.kind() == RootKind::Oscillatory);
        CHECK(r.p.imag() == Approx(std::sqrt(-d)).epsilon(1e-10));
      }
      CHECK(std::abs(k.roots[1].p - Complex(-0.1, std::sqrt(400 - 0.01))) < 1e-9);
    }
    // The split and the rejoin located to 1e-11 from the knots around them.
    int located = 0;
    for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
      if ((knots[k].roots[0].kind() == RootKind::Oscillatory) ==
          (knots[k + 1].roots[0].kind() == RootKind::Oscillatory))
        continue;
      double center = 0.0;
      const auto at = c.transition(knots[k], knots[k + 1], 0, 1e-12, &center);
      REQUIRE(at);
      CHECK(std::min(std::abs(*at - t1), std::abs(*at - t2)) < 1e-10);
      CHECK(center == Approx(m).margin(1e-9));
      ++located;
    }
    CHECK(located == 2);
    // Between knots: the reported root at any t is the larger real root where real.
    for (double t : {0.5, 1.0, 1.55, 1.9}) {
      std::size_t k = 0;
      while (k + 2 < knots.size() && knots[k + 1].t < t) ++k;
      const auto s = c.evaluate(knots[k], knots[k + 1], t, -1, true);
      REQUIRE(s);
      const double d = 0.04 - 0.1 * (t - 1) * (t - 1);
      if (d > 0) CHECK(s->roots[0].p.real() == Approx(m + std::sqrt(d)).margin(1e-12));
      else CHECK(s->roots[0].p.imag() == Approx(std::sqrt(-d)).epsilon(1e-10));
    }
  }
}

TEST_CASE("the continuation follows veering branches and the coalescence of two modes",
          "[stability][tracking][continuation]") {
  SECTION("veering: the lower branch stays lower and its vector turns") {
    const FunctionFamily family([](double t) {
      RationalForm f;
      f.M = MatrixXd::Identity(2, 2);
      f.C = 0.01 * MatrixXd::Identity(2, 2);
      f.K.resize(2, 2);
      f.K << 100 + 10 * t, 1, 1, 100 - 10 * t;
      return f;
    });
    ContinuationOptions o;
    o.t_begin = -1.0;
    o.t_end = 1.0;
    o.scale = 1e-2;
    Continuation c(family, o, TrackingOptions{});
    const auto knots = c.run(start_from(family.form(-1.0),
                                        {{Complex(0, std::sqrt(90.0)), unit_vector(2, 0)},
                                         {Complex(0, std::sqrt(110.0)), unit_vector(2, 1)}},
                                        -1.0));
    for (const auto& k : knots) CHECK(k.roots[0].p.imag() < k.roots[1].p.imag());
    CHECK(mac(knots.back().roots[0].z, unit_vector(2, 1)) > 0.99);
    CHECK(c.counts().eigen_steps == 0);
  }
  SECTION("coalescence: two modes meet in frequency, one goes unstable, neither is lost") {
    // K = [[100, 20 t], [-20 t, 121]]: eigenvalues of K complex for t > 0.525 (flutter).
    const FunctionFamily family([](double t) {
      RationalForm f;
      f.M = MatrixXd::Identity(2, 2);
      f.C = Eigen::Vector2d(0.05, 0.08).asDiagonal();  // no exact double root
      f.K.resize(2, 2);
      f.K << 100, 20 * t, -20 * t, 121;
      return f;
    });
    ContinuationOptions o;
    o.t_begin = 0.0;
    o.t_end = 1.0;
    o.scale = 1e-2;
    Continuation c(family, o, TrackingOptions{});
    const auto knots = c.run(start_from(family.form(0.0),
                                        {{Complex(-0.025, 10.0), unit_vector(2, 0)},
                                         {Complex(-0.04, 11.0), unit_vector(2, 1)}},
                                        0.0));
    for (const auto& k : knots) CHECK(std::abs(k.roots[0].p - k.roots[1].p) > 1e-3);
    const auto& last = knots.back().roots;
    CHECK(std::max(last[0].p.real(), last[1].p.real()) > 0.0);  // one mode is unstable
    // Each tracked root is a root of T at t = 1: the reference from the linearisation.
    const auto all = all_roots(family.form(1.0));
    for (const auto& r : last) {
      double nearest = 1e300;
      for (const auto& cand : all.candidates) nearest = std::min(nearest, std::abs(cand.p - r.p));
      CHECK(nearest < 1e-9);
    }
  }
}

}  // namespace test_tracking
