// Sensitivities (SENSITIVITIES.md, stability/sensitivity.hpp): the pieces on problems with known
// answers, and every derivative kind against central finite differences of whole analyses (the
// modes recomputed) on the baseline aircraft with high blowing and on the Goland wing.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

#include <unistd.h>

#include <fmt/format.h>

#include "ccflutter/stability/analysis.hpp"
#include "ccflutter/stability/crossings.hpp"
#include "ccflutter/stability/sensitivity.hpp"
#include "ccflutter/stability/tracking.hpp"
#include "ccflutter/study/config.hpp"
#include "ccflutter/study/study.hpp"

using namespace ccflutter;
using stability::Sensitivity;

namespace {

using Complex = std::complex<double>;

/// A modal system with T(p) = p^2 I + K (no damping, no aerodynamic states).
stability::ModalSystem undamped(const Eigen::MatrixXd& K) {
  stability::ModalSystem s;
  const auto n = K.rows();
  s.M = Eigen::MatrixXd::Identity(n, n);
  s.C = Eigen::MatrixXd::Zero(n, n);
  s.K = K;
  s.F = Eigen::MatrixXd::Zero(n, 0);
  s.A = Eigen::MatrixXd::Zero(0, 0);
  s.G1 = Eigen::MatrixXd::Zero(0, n);
  s.G2 = Eigen::MatrixXd::Zero(0, n);
  return s;
}

/// A modal system with one aerodynamic lag state per mode: T(p) = p^2 M + p C + K - F diag(1/(p - l)) (G1 + p G2).
stability::ModalSystem lagged(double theta) {
  stability::ModalSystem s;
  s.M = (Eigen::MatrixXd(2, 2) << 1.0, 0.1, 0.1, 2.0).finished();
  s.C = (Eigen::MatrixXd(2, 2) << 0.3, -0.2, 0.4, 0.1).finished();
  s.K = (Eigen::MatrixXd(2, 2) << 4.0 + theta, 1.0, -2.0 * theta, 9.0).finished();
  s.F = (Eigen::MatrixXd(2, 2) << 0.5, 0.1, -0.3, 0.7).finished();
  s.A = (Eigen::MatrixXd(2, 2) << -1.5, 0.0, 0.0, -4.0).finished();
  s.G1 = (Eigen::MatrixXd(2, 2) << 1.0, theta, 0.2, -0.5).finished();
  s.G2 = (Eigen::MatrixXd(2, 2) << 0.1, 0.0, 0.3 * theta, 0.2).finished();
  return s;
}

/// All roots of a lagged system from its first-order state matrix (for the reference).
std::vector<Complex> state_roots(const stability::ModalSystem& s) {
  const Eigen::MatrixXd A = stability::AeroelasticModel::state_matrix(s);
  Eigen::EigenSolver<Eigen::MatrixXd> es(A);
  std::vector<Complex> out;
  for (int k = 0; k < A.rows(); ++k) out.push_back(es.eigenvalues()(k));
  return out;
}

Complex nearest(const std::vector<Complex>& roots, Complex p) {
  Complex best = roots.front();
  for (const auto& r : roots)
    if (std::abs(r - p) < std::abs(best - p)) best = r;
  return best;
}

}  // namespace

stability::RationalForm form_of(const stability::ModalSystem& s) {
  return stability::rational_form(s, std::nullopt, 0.0);
}

stability::RootPoint root_near(const stability::ModalSystem& s, Complex guess) {
  return stability::solve_root(form_of(s), guess, Eigen::VectorXcd::Ones(s.M.rows()), 1.0);
}

TEST_CASE("solve_root finds the roots of the state matrix with left and right vectors", "[sensitivity]") {
  const auto s = lagged(0.3);
  const auto form = form_of(s);
  for (const Complex r : state_roots(s)) {
    if (r.imag() < 0) continue;
    const auto root = root_near(s, r + Complex(1e-3, 1e-3));
    REQUIRE(root.converged);
    CHECK(std::abs(root.p - r) < 1e-10 * std::abs(r));
    const Eigen::MatrixXcd T = stability::form_at(form, root.p);
    CHECK((T * root.z).norm() < 1e-12 * T.norm());
    CHECK((root.y.adjoint() * T).norm() < 1e-12 * T.norm() * root.y.norm());
  }
}

TEST_CASE("the eigenvalue derivative -(y^H T_theta z)/(y^H T_p z) equals the root's motion", "[sensitivity]") {
  const double theta = 0.3, h = 1e-6;
  int checked = 0;
  for (const Complex r : state_roots(lagged(theta))) {
    if (r.imag() < 0) continue;
    const auto root = root_near(lagged(theta), r);
    REQUIRE(root.converged);
    const Eigen::MatrixXcd D = (stability::form_at(form_of(lagged(theta + h)), root.p) -
                                stability::form_at(form_of(lagged(theta - h)), root.p)) / (2 * h);
    const Complex analytic = stability::eigenvalue_derivative(root, D);
    // Reference: the eigenvalues of the state matrices at theta +- H, matched by distance.
    const double H = 1e-4;
    const Complex fd = (nearest(state_roots(lagged(theta + H)), r) -
                        nearest(state_roots(lagged(theta - H)), r)) / (2 * H);
    INFO("root " << r << " analytic " << analytic << " fd " << fd);
    CHECK(std::abs(analytic - fd) < 1e-6 * std::abs(fd));
    // The damping derivative follows from dp.
    const double dz = stability::damping_derivative(root.p, analytic);
    const double zfd = (stability::damping_ratio(nearest(state_roots(lagged(theta + H)), r)) -
                        stability::damping_ratio(nearest(state_roots(lagged(theta - H)), r))) / (2 * H);
    CHECK(std::abs(dz - zfd) < 1e-6 * std::abs(zfd) + 1e-12);
    ++checked;
  }
  CHECK(checked >= 2);
}

TEST_CASE("repeated roots are recognised, never differentiated", "[sensitivity]") {
  // K = [[1, a], [-a, 4]]: eigenvalues of K are 2.5 +- sqrt(2.25 - a^2); at a = 1.5 they meet in a
  // Jordan block and p = i sqrt(2.5) is a defective double root (frequency coalescence).
  const auto K = [](double a) { return (Eigen::MatrixXd(2, 2) << 1.0, a, -a, 4.0).finished(); };
  const Complex p0(0.0, std::sqrt(2.5));
  const auto jordan = root_near(undamped(K(1.5)), p0 + Complex(0, 1e-3));
  CHECK((jordan.repeated || (jordan.converged && jordan.separation < stability::kRepeatedRootSeparation)));
  // Nearly coalescing (a just below 1.5): simple in exact arithmetic, but its derivative is of
  // order 1 / sqrt(2.25 - a^2): reported as repeated below the separation threshold.
  const auto near = root_near(undamped(K(1.5 - 1e-14)), p0 + Complex(0, 1e-3));
  CHECK((near.repeated || near.separation < stability::kRepeatedRootSeparation));
  // Well apart (a = 0.5): a simple root with a separation of order 1.
  const auto simple = root_near(undamped(K(0.5)), Complex(0, 1.1));
  REQUIRE(simple.converged);
  CHECK(!simple.repeated);
  CHECK(simple.separation > 0.1);
}

namespace {

const char* kHighBlowingMap = "{schedule: constant_pressure_ratio, cmu_mach2: 0.004}";

study::Value config_tree(const std::string& name) {
  study::Value tree = study::load_yaml_file(std::string(CCFLUTTER_SOURCE_DIR) + "/configs/" + name + ".yaml");
  if (name == "baseline") study::set_path(tree, "wing.blowing", study::parse_yaml(kHighBlowingMap, "test"));
  return tree;
}

study::InputCache& cache() {
  static study::InputCache c;
  return c;
}

stability::CaseDefinition definition(study::Value tree, const std::vector<std::string>& keys) {
  study::Value list = study::Value::sequence();
  for (const auto& k : keys) list.push_back(study::Value::scalar(k));
  study::set_path(tree, "analysis.sensitivities", list);
  return study::parse_case_config(tree, cache()).definition;
}

/// The whole analysis with `key` set to `x`, asked for the sensitivities to `key` only: its rows
/// hold the events as refined for differentiation (quantity_value), the reference's values.
stability::CaseResult analyse_at(study::Value tree, const std::string& key, double x) {
  study::set_path(tree, key, study::Value::number(x));
  const auto r = stability::analyse_case(definition(tree, {key}));
  REQUIRE(r.status == stability::CaseStatus::Ok);
  return r;
}

/// The rows of one parameter, in event order.
std::vector<Sensitivity> rows_of(const stability::CaseResult& r, const std::string& key) {
  std::vector<Sensitivity> out;
  for (const auto& s : r.sensitivities)
    if (s.parameter == key) out.push_back(s);
  return out;
}

struct Agreement {
  std::string key, quantity, mode;
  double analytic, reference, relative, normalised, step, y, theta;
  std::string status;
};

/// Every ok row of `key` against the fourth-order central difference of the refined events of
/// whole analyses at theta +- H, +- 2H (modes recomputed); H relative `relative_step`, or a
/// quarter of it, and so on, for a crossing whose stencil crosses a grid line of the airfoil data
/// (there the event has no derivative).
std::vector<Agreement> compare_with_whole_analyses(const std::string& config, const std::string& key,
                                                   const stability::CaseResult& analytic,
                                                   double relative_step) {
  const study::Value tree = config_tree(config);
  const double theta = *study::find_path(tree, key)->as_number();
  const auto base = study::parse_case_config(tree, cache()).definition;
  const auto rows = rows_of(analytic, key);
  std::vector<Agreement> out;
  std::vector<bool> done(rows.size(), false);
  for (std::size_t i = 0; i < rows.size(); ++i) done[i] = rows[i].status != "ok";
  double H = relative_step * (theta != 0 ? std::abs(theta) : 1.0);
  for (int attempt = 0; attempt < 4; ++attempt, H /= 4) {
    std::vector<std::vector<Sensitivity>> at;
    std::vector<stability::CaseDefinition> defs;
    for (const double o : {-2 * H, -H, H, 2 * H}) {
      at.push_back(rows_of(analyse_at(tree, key, theta + o), key));
      study::Value t = tree;
      study::set_path(t, key, study::Value::number(theta + o));
      defs.push_back(study::parse_case_config(t, cache()).definition);
      REQUIRE(at.back().size() == rows.size());
    }
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto& r = rows[i];
      for (const auto& a : at) REQUIRE((a[i].quantity == r.quantity && a[i].mode == r.mode));
      if (r.status != "ok" || done[i]) continue;
      // An event crossing a table grid line between the stencil points has no derivative there
      // (a corner minimum sits on one and moves with it: no check).
      const bool corner = stability::smooth_half_width(base, r.event_velocity, 1e-6 * r.event_velocity) == 0.0;
      bool straddles = false;
      if (!corner)
        for (std::size_t k = 0; k < 4; ++k)
          straddles = straddles || stability::aero_piece(defs[k], at[k][i].event_velocity) !=
                                       stability::aero_piece(base, r.event_velocity);
      if (straddles) continue;
      done[i] = true;
      const double y[4] = {at[0][i].quantity_value, at[1][i].quantity_value,
                           at[2][i].quantity_value, at[3][i].quantity_value};
      const double reference = (8 * (y[2] - y[1]) - (y[3] - y[0])) / (12 * H);
      const double rel = std::abs(r.derivative - reference) / std::max(std::abs(reference), 1e-300);
      out.push_back({key, r.quantity, r.mode, r.derivative, reference, rel, r.normalised, H,
                     r.quantity_value, theta, r.status});
    }
    if (std::all_of(done.begin(), done.end(), [](bool b) { return b; })) break;
  }
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (rows[i].status == "ok" && !done[i])
      FAIL("every finite-difference stencil of " << key << " -> " << rows[i].quantity << " ("
                                                 << rows[i].mode << ") crosses a table grid line");
  return out;
}

void report(const std::vector<Agreement>& all) {
  if (!std::getenv("CCFLUTTER_SENSITIVITY_REPORT")) return;
  for (const auto& a : all)
    fmt::print("{:<24} {:<28} {:<3} analytic {:>14.8g} fd {:>14.8g} rel {:9.2e} normalised {:10.4g} H {:.3g}\n",
               a.key, a.quantity, a.mode, a.analytic, a.reference, a.relative, a.normalised, a.step);
}

/// Relative 1e-5 where the derivative matters (|theta/y dy/dtheta| >= 1e-4, theta taken as 1
/// where it is 0); below that the reference itself is at its noise floor: the events of whole
/// analyses are refined to kCrossingTolerance (1e-10) relative, so the 4th-order difference
/// (1, -8, 8, -1)/(12 H) of four of them is uncertain by up to 1.5 kCrossingTolerance |y| / H
/// (with H = 1e-2 theta: 1.5e-8 of |y / theta|). Checked here to that resolution, or to 1e-9 of
/// |y / theta| where that is larger; every such row of the baseline with a nonzero derivative is
/// held to 1e-5 by a test of its own with a reference that resolves it (the sweep's at H = 0.1
/// deg, cmu_mach2's 1T rows on the continued table, the SP divergence recovery's to EI and pitch
/// inertia by least squares of polished crossings).
///
/// The location of an interior minimum, -zeta_Vtheta / zeta_VV, is a ratio of two second
/// derivatives of a damping curve that is flat there (analytic second derivatives of the root;
/// `ill_conditioned`, no number, where its curvature cannot be formed to 1e-5): every location
/// row it prints is held to the same 1e-5.
void check_agreement(const std::vector<Agreement>& all) {
  for (const auto& a : all) {
    INFO(a.key << " -> " << a.quantity << " (" << a.mode << "): analytic " << a.analytic
                << ", finite difference " << a.reference << " (H " << a.step << "), relative "
                << a.relative);
    const double scale = std::abs(a.y) / (a.theta != 0 ? std::abs(a.theta) : 1.0);
    if (std::abs(a.analytic) >= 1e-4 * scale) {
      CHECK(a.relative <= 1e-5);
    } else {
      const double resolution = 1.5 * stability::kCrossingTolerance * std::abs(a.y) / a.step;
      CHECK(std::abs(a.analytic - a.reference) <= std::max(1e-9 * scale, resolution));
    }
  }
}

}  // namespace

TEST_CASE("baseline aircraft, high blowing: every derivative equals finite differences of whole analyses", "[sensitivity][whole]") {
  const std::vector<std::string> keys = {"wing.EI", "wing.GJ", "fuselage.pitch_inertia",
                                         "wing.root_offset", "wing.sweep", "wing.blowing.cmu_mach2"};
  const auto r = stability::analyse_case(definition(config_tree("baseline"), keys));
  REQUIRE(r.status == stability::CaseStatus::Ok);
  std::vector<Agreement> all;
  for (const auto& k : keys) {
    const auto a = compare_with_whole_analyses("baseline", k, r, 1e-2);
    all.insert(all.end(), a.begin(), a.end());
  }
  report(all);
  check_agreement(all);
  // The worked example (docs/SENSITIVITIES.md) has every 1B row it quotes.
  for (const auto& s : r.sensitivities)
    if (s.mode == "1B" && (s.quantity == "flutter_recovery" || s.quantity == "least_damping" ||
                           s.quantity == "required_structural_damping")) {
      INFO(s.parameter << " -> " << s.quantity);
      CHECK(s.status == "ok");
    }
  // The flat interior 1T minimum (docs/SENSITIVITIES.md, "Locations of interior minima"): its
  // location has a number for every parameter (the analytic second derivatives of the root), and
  // check_agreement held those of EI, GJ, pitch inertia and root offset to 1e-5 relative.
  int located = 0;
  for (const auto& s : r.sensitivities) {
    INFO(s.parameter << " -> " << s.quantity << " (" << s.mode << ")");
    CHECK(s.status != "ill_conditioned");
    if (s.quantity == "least_damping_velocity" && s.mode == "1T") {
      CHECK(s.status == "ok");
      ++located;
    }
  }
  CHECK(located == static_cast<int>(keys.size()));
  // The sweep's rows (normalised NaN at sweep 0, and the 1T rows below the 1e-4 of check_agreement
  // per degree) against whole analyses with the step at which their reference is stable
  // (H = 0.1 deg, where the 1T minimum moves by 1e-6 of itself; at 0.01 deg the reference of the
  // 1T least damping is still 5e-6 off its value at 0.03-0.6 deg): 1e-5 for every row with a
  // derivative (the minima on C_mu grid lines do not move with the sweep at 0: exactly 0).
  const auto sweep = compare_with_whole_analyses("baseline", "wing.sweep", r, 0.1);
  report(sweep);
  int sweep_rows = 0;
  for (const auto& a : sweep) {
    if (a.analytic == 0.0) continue;
    INFO("wing.sweep -> " << a.quantity << " (" << a.mode << "): analytic " << a.analytic << ", whole analyses "
                          << a.reference << " (H " << a.step << " deg)");
    CHECK(a.relative <= 1e-5);
    ++sweep_rows;
  }
  CHECK(sweep_rows >= 8);
  // Every derivative kind is checked: crossings, least damping and where, required damping.
  for (const char* q : {"flutter_recovery", "flutter_onset", "divergence_recovery", "least_damping",
                        "least_damping_velocity", "required_structural_damping"})
    CHECK(std::any_of(all.begin(), all.end(), [&](const Agreement& a) { return a.quantity == q; }));
}

namespace {

/// The airfoil table with the C_mu cell [cmu_i, cmu_i+1] that holds `cmu` continued linearly over
/// `extra` grid intervals on either side, at every alpha and Mach: the grid columns inside the
/// wider cell are dropped and its two edge columns set to the narrow cell's linear function of
/// C_mu. Bilinear lookups inside the narrow cell are the same function (to rounding), so a case
/// whose event lies there has the same event and derivatives as with the original table, but
/// stays smooth over a range of the parameter that the original grid line would cut short.
std::shared_ptr<const aero::AirfoilTable> continued_table(const aero::AirfoilTable& t, double cmu, int extra) {
  REQUIRE(t.interpolation == aero::Interpolation::Bilinear);  // (PCHIP would use the neighbours)
  const auto& g = t.cmu;
  const auto above = std::upper_bound(g.begin(), g.end(), cmu);
  REQUIRE((above != g.begin() && above != g.end()));
  const long i = (above - g.begin()) - 1;
  const long lo = std::max(0L, i - extra), hi = std::min(static_cast<long>(g.size()) - 1, i + 1 + extra);
  auto out = std::make_shared<aero::AirfoilTable>(t);
  out->cmu.assign(g.begin(), g.begin() + lo + 1);
  out->cmu.insert(out->cmu.end(), g.begin() + hi, g.end());
  const std::size_t n = g.size(), rows = t.lift_slope.size() / n;
  const auto continue_rows = [&](const std::vector<double>& f) {
    std::vector<double> c;
    for (std::size_t r = 0; r < rows; ++r) {
      const double* row = f.data() + r * n;
      const auto linear = [&](double x) { return row[i] + (x - g[i]) / (g[i + 1] - g[i]) * (row[i + 1] - row[i]); };
      c.insert(c.end(), row, row + lo);
      c.push_back(linear(g[lo]));
      c.push_back(linear(g[hi]));
      c.insert(c.end(), row + hi + 1, row + n);
    }
    return c;
  };
  out->lift_slope = continue_rows(t.lift_slope);
  out->moment_slope = continue_rows(t.moment_slope);
  REQUIRE(out->problems().empty());
  return out;
}

/// The case of `tree` with `key` at x, its sensitivities to `key`, on `table` (its stencil too).
stability::CaseResult analyse_on_table(study::Value tree, const std::string& key, double x,
                                       const std::shared_ptr<const aero::AirfoilTable>& table) {
  study::set_path(tree, key, study::Value::number(x));
  auto d = definition(tree, {key});
  d.airfoil.table = table;
  for (auto& p : d.sensitivities)
    for (auto& point : p.stencil)
      if (point.definition) {
        auto moved = std::make_shared<stability::CaseDefinition>(*point.definition);
        moved->airfoil.table = table;
        point.definition = moved;
      }
  const auto r = stability::analyse_case(d);
  REQUIRE(r.status == stability::CaseStatus::Ok);
  return r;
}

const Sensitivity& row_of(const stability::CaseResult& r, const std::string& quantity, const std::string& mode) {
  for (const auto& s : r.sensitivities)
    if (s.quantity == quantity && s.mode == mode) return s;
  FAIL("no row " << quantity << " (" << mode << ")");
  return r.sensitivities.front();
}

}  // namespace

// The flat 1T minimum of the high-blowing baseline sits 0.02 ft/s below the C_mu = 0.925 grid
// line, which the blowing level moves by 0.5 V* dtheta/theta: whole analyses of the original
// table can step cmu_mach2 by at most 1.9e-4 theta, where the change of the location (normalised
// derivative -1.5e-6) is at the rounding of the location itself. The reference here is whole
// analyses on the table continued linearly across that line (continued_table): the same function
// around the minimum, so the same location and derivatives at theta, and smooth for -21 % to +40 %
// of theta.
TEST_CASE("baseline 1T minimum: its derivatives in cmu_mach2 against whole analyses on the continued table", "[sensitivity][whole]") {
  const std::string key = "wing.blowing.cmu_mach2";
  const auto tree = config_tree("baseline");
  const double theta = *study::find_path(tree, key)->as_number();
  const auto original = stability::analyse_case(definition(tree, {key}));
  REQUIRE(original.status == stability::CaseStatus::Ok);
  const Sensitivity& where = row_of(original, "least_damping_velocity", "1T");
  const Sensitivity& least = row_of(original, "least_damping", "1T");
  REQUIRE(where.status == "ok");
  REQUIRE(least.status == "ok");
  const auto base = definition(tree, {key});
  const double mach = where.quantity_value * std::cos(base.wing.sweep) / base.flight.speed_of_sound;
  const double cmu = theta / (mach * mach);  // C_mu* = 0.9255 (C_mu = cmu_mach2 / M^2)
  const auto table = continued_table(*base.airfoil.table, cmu, 8);
  INFO("V* " << where.quantity_value << " Mach " << mach << " C_mu* " << cmu);
  REQUIRE(table->cmu.size() + 16 == base.airfoil.table->cmu.size());
  // The continued cell around C_mu* (0.725-1.3): C_mu moves with theta at fixed airspeed, so theta
  // may move by this much relative before the minimum leaves it.
  const auto cell = std::upper_bound(table->cmu.begin(), table->cmu.end(), cmu);
  const double room = std::min(cmu / *(cell - 1) - 1, *cell / cmu - 1);
  REQUIRE(room > 0.2);

  // At theta the continued table gives the same minimum and the same derivatives (to rounding).
  const auto same = analyse_on_table(tree, key, theta, table);
  const Sensitivity& where0 = row_of(same, "least_damping_velocity", "1T");
  const Sensitivity& least0 = row_of(same, "least_damping", "1T");
  CHECK(where0.quantity_value == Approx(where.quantity_value).epsilon(1e-12));
  CHECK(least0.quantity_value == Approx(least.quantity_value).epsilon(1e-12));
  CHECK(where0.derivative == Approx(where.derivative).epsilon(1e-8));
  CHECK(least0.derivative == Approx(least.derivative).epsilon(1e-8));

  // Fourth-order central differences of whole analyses, the modes recomputed and the minimum
  // refined in each, at three steps (the stencil's C_mu* stays inside the continued cell). A whole
  // analysis refines the location to ~1e-13 relative (7e-12 ft/s), which moves the difference by
  // up to 1.5 e / H: 2.7e-7 ft/s, 1e-5 of this tiny derivative (normalised -1.5e-6), at
  // H = 1e-2 theta, hence steps of 2e-2 to 8e-2 theta (5e-6 to 1.3e-6 of it): the three agree to
  // 3e-6, and the engine agrees with each to 1e-5.
  std::vector<double> steps = {2e-2, 4e-2, 8e-2}, location_fd, value_fd;
  for (const double rel : steps) {
    REQUIRE(2 * rel < room);
    const double H = rel * theta;
    double v[4], z[4];
    int k = 0;
    for (const double o : {-2 * H, -H, H, 2 * H}) {
      const auto r = analyse_on_table(tree, key, theta + o, table);
      // ok: the minimum refined by the engine (not the analysis' coarser event).
      REQUIRE(row_of(r, "least_damping_velocity", "1T").status == "ok");
      REQUIRE(row_of(r, "least_damping", "1T").status == "ok");
      v[k] = row_of(r, "least_damping_velocity", "1T").quantity_value;
      z[k++] = row_of(r, "least_damping", "1T").quantity_value;
    }
    location_fd.push_back((8 * (v[2] - v[1]) - (v[3] - v[0])) / (12 * H));
    value_fd.push_back((8 * (z[2] - z[1]) - (z[3] - z[0])) / (12 * H));
    if (std::getenv("CCFLUTTER_SENSITIVITY_REPORT"))
      fmt::print("cmu_mach2 -> 1T at H {:.3g} theta: location {:.10g} (engine {:.10g}, rel {:.2e}), least damping {:.10g} "
                 "(engine {:.10g}, rel {:.2e})\n",
                 rel, location_fd.back(), where.derivative, std::abs(where.derivative / location_fd.back() - 1),
                 value_fd.back(), least.derivative, std::abs(least.derivative / value_fd.back() - 1));
  }
  for (std::size_t i = 0; i < steps.size(); ++i) {
    INFO("H " << steps[i] << " theta: location engine " << where.derivative << ", whole analyses " << location_fd[i]
              << "; least damping engine " << least.derivative << ", whole analyses " << value_fd[i]);
    CHECK(std::abs(location_fd[i] - location_fd[1]) <= 3e-6 * std::abs(location_fd[1]));
    CHECK(std::abs(value_fd[i] - value_fd[1]) <= 3e-6 * std::abs(value_fd[1]));
    CHECK(std::abs(where.derivative - location_fd[i]) <= 1e-5 * std::abs(location_fd[i]));
    CHECK(std::abs(least.derivative - value_fd[i]) <= 1e-5 * std::abs(value_fd[i]));
  }
}

TEST_CASE("Goland wing: derivatives to EI and GJ equal finite differences of whole analyses", "[sensitivity][whole]") {
  const std::vector<std::string> keys = {"wing.EI", "wing.GJ"};
  const auto r = stability::analyse_case(definition(config_tree("goland"), keys));
  REQUIRE(r.status == stability::CaseStatus::Ok);
  std::vector<Agreement> all;
  for (const auto& k : keys) {
    const auto a = compare_with_whole_analyses("goland", k, r, 1e-3);
    all.insert(all.end(), a.begin(), a.end());
  }
  report(all);
  check_agreement(all);
  CHECK(std::any_of(all.begin(), all.end(), [](const Agreement& a) { return a.quantity == "flutter_onset"; }));
  CHECK(std::any_of(all.begin(), all.end(), [](const Agreement& a) { return a.quantity == "required_structural_damping"; }));
}

TEST_CASE("analysis.sensitivities: bad entries are located input errors", "[sensitivity]") {
  const auto problems = [](const std::string& list) {
    study::Value tree = config_tree("goland");
    study::set_path(tree, "analysis.sensitivities", study::parse_yaml(list, "test.yaml"));
    std::string out;
    try {
      (void)study::parse_case_config(tree, cache());
    } catch (const InputError& e) {
      for (const auto& d : e.diagnostics()) out += d.key_path + ": " + d.message + "\n";
    }
    return out;
  };
  using Catch::Matchers::Contains;
  CHECK_THAT(problems("[wing.EI, wing.EI]"), Contains("analysis.sensitivities[1]") && Contains("listed twice"));
  CHECK_THAT(problems("[wing.elements]"), Contains("not a continuous physical parameter"));
  CHECK_THAT(problems("[tail.area]"), Contains("not set in this case"));
  CHECK_THAT(problems("wing.EI"), Contains("must be a list"));
  CHECK_THAT(problems("[aero.model]"), Contains("not a number"));
  CHECK(problems("[wing.EI, wing.GJ]").empty());
}

TEST_CASE("a parameter at a bound gets a forward stencil", "[sensitivity]") {
  study::Value tree = config_tree("goland");
  study::set_path(tree, "wing.structural_damping", study::Value::number(0.0));
  const auto c = definition(tree, {"wing.structural_damping"});
  REQUIRE(c.sensitivities.size() == 1);
  const auto& p = c.sensitivities.front();
  CHECK(p.stencil.size() == 3);  // theta, theta + h, theta + 2h: theta - h < 0 is not a valid config
  CHECK(p.step > 0);
  // The flutter speed moves with zeta_s (g = zeta + zeta_s): more damping, later flutter.
  const auto r = stability::analyse_case(c);
  REQUIRE(r.status == stability::CaseStatus::Ok);
  bool onset = false;
  for (const auto& s : r.sensitivities)
    if (s.quantity == "flutter_onset" && s.status == "ok") {
      onset = true;
      CHECK(s.derivative > 0);
    }
  CHECK(onset);
}

// Which side limits the location of the flat 1T minimum (docs/SENSITIVITIES.md): the reference
// of whole analyses against its step H (stable to ~1e-5 over a decade of H), printed next to the
// engine's value. A diagnostic, not run by default: build/test_stability "[.location_steps]".
TEST_CASE("location of the baseline 1T minimum: the reference against its step", "[.location_steps]") {
  const auto tree = config_tree("baseline");
  for (const std::string key : {"wing.EI", "wing.GJ", "fuselage.pitch_inertia", "wing.root_offset", "wing.sweep",
                                 "wing.blowing.cmu_mach2"}) {
    const double theta = *study::find_path(tree, key)->as_number();
    const auto rows = rows_of(analyse_at(tree, key, theta), key);
    std::size_t i = 0;
    while (i < rows.size() && !(rows[i].quantity == "least_damping_velocity" && rows[i].mode == "1T")) ++i;
    REQUIRE(i < rows.size());
    fmt::print("{}: engine {:.10g} ({}) at {:.15g}\n", key, rows[i].derivative, rows[i].status, rows[i].quantity_value);
    const bool blowing = key == "wing.blowing.cmu_mach2";  // moves the C_mu grid line: small steps
    for (const double rel : blowing ? std::vector<double>{1e-5, 3e-5, 1e-4} : std::vector<double>{1e-3, 3e-3, 1e-2, 3e-2}) {
      const double H = rel * (theta != 0 ? std::abs(theta) : 10.0);
      double y[4];
      int k = 0;
      for (const double o : {-2 * H, -H, H, 2 * H}) y[k++] = rows_of(analyse_at(tree, key, theta + o), key)[i].quantity_value;
      fmt::print("  H {:.3g}: 4th-order difference {:.10g}\n", H, (8 * (y[2] - y[1]) - (y[3] - y[0])) / (12 * H));
    }
    if (!blowing) continue;
    // The blowing level moves the C_mu grid line 0.014 ft/s from the minimum by 0.5 V dtheta/theta,
    // so the step stays below 1.9e-4 theta, and V* itself is resolved to ~3e-13 ft/s: the slope of
    // a least-squares line through 21 analyses on theta +- 1.5e-4 theta averages that noise.
    const double H = 1.5e-4 * theta;
    double sxy = 0, sxx = 0, mean = 0;
    std::vector<double> ys;
    for (int j = -10; j <= 10; ++j) ys.push_back(rows_of(analyse_at(tree, key, theta + H * j / 10), key)[i].quantity_value);
    for (const double yj : ys) mean += yj / 21;
    for (int j = -10; j <= 10; ++j) {
      sxy += (H * j / 10) * (ys[static_cast<std::size_t>(j + 10)] - mean);
      sxx += (H * j / 10) * (H * j / 10);
    }
    fmt::print("  least squares over +-{:.3g} (21 analyses): {:.10g}\n", H, sxy / sxx);
    std::size_t v = 0;
    while (v < rows.size() && !(rows[v].quantity == "least_damping" && rows[v].mode == "1T")) ++v;
    fmt::print("  1T least damping: engine {:.10g}\n", rows[v].derivative);
    for (const double rel : {1e-6, 1e-5, 1e-4, 1.5e-4}) {
      const double h = rel * theta;
      double z[4];
      int k = 0;
      for (const double o : {-2 * h, -h, h, 2 * h}) z[k++] = rows_of(analyse_at(tree, key, theta + o), key)[v].quantity_value;
      fmt::print("  H {:.3g}: 4th-order difference {:.10g}\n", h, (8 * (z[2] - z[1]) - (z[3] - z[0])) / (12 * h));
    }
  }
}

// ---- the statuses of rows without a number, each reached by a whole case (SENSITIVITIES.md)

namespace {

/// The Hodges & Pierce typical section of tests/data (VALIDATION.md V2) with overrides.
study::Value section_tree(const std::vector<std::pair<std::string, std::string>>& overrides) {
  study::Value tree =
      study::load_yaml_file(std::string(CCFLUTTER_SOURCE_DIR) + "/tests/data/configs/hodges_pierce.yaml");
  for (const auto& [key, yaml] : overrides) study::set_path(tree, key, study::parse_yaml(yaml, "test"));
  return tree;
}

const Sensitivity* find_row(const stability::CaseResult& r, const std::string& parameter,
                            const std::string& quantity, const std::string& mode) {
  for (const auto& s : r.sensitivities)
    if (s.parameter == parameter && s.quantity == quantity && s.mode == mode) return &s;
  return nullptr;
}

}  // namespace

TEST_CASE("status table_grid_line: a minimum on a Mach grid line of the airfoil table", "[sensitivity]") {
  // A tiny table whose first Mach grid line, 0.05, is the first airspeed's Mach (50 / 1000): the
  // plunge mode's damping rises with airspeed, so its least damping is there, and a change of the
  // speed of sound moves the stencil's Mach to either side of the line, where the two one-sided
  // derivatives differ. The pitch mode's least damping sits at the last airspeed, on the line
  // Mach 0.3, likewise. Omega_h, which leaves the Mach number alone, has derivatives.
  const std::string table = (std::filesystem::temp_directory_path() /
                             fmt::format("ccflutter_sensitivity_grid_{}.yaml", ::getpid())).string();
  std::ofstream(table) << "airfoil_table: tiny\nalpha: 0\nextrapolation: error\ninterpolation: bilinear\n"
                          "mach: [0.05, 0.1, 0.2, 0.3]\ncmu: [0.0, 0.01]\n"
                          "lift_slope: [[6.2832, 6.0], [6.3, 6.0], [6.5, 6.0], [6.9, 6.0]]\n"
                          "moment_slope: [[0.0, 0.1], [0.0, 0.1], [0.0, 0.1], [0.0, 0.1]]\n";
  const auto tree = section_tree({{"flight.speed_of_sound", "1000"},
                                  {"flight.velocity", "{start: 50, stop: 300, num: 26}"},
                                  {"aero.model", "leishman"},
                                  {"section.airfoil", "{file: " + table + "}"}});
  const auto r = stability::analyse_case(definition(tree, {"flight.speed_of_sound", "section.omega_h"}));
  std::filesystem::remove(table);
  REQUIRE(r.status == stability::CaseStatus::Ok);
  for (const char* mode : {"1B", "1T"}) {
    INFO(mode);
    const auto* on_line = find_row(r, "flight.speed_of_sound", "least_damping", mode);
    REQUIRE(on_line);
    CHECK(on_line->status == "table_grid_line");
    CHECK(std::isnan(on_line->derivative));
    CHECK(std::isnan(on_line->normalised));
    // Its location stays at the end of the sweep whatever the data there: 0, not a grid-line NaN.
    const auto* where = find_row(r, "flight.speed_of_sound", "least_damping_velocity", mode);
    REQUIRE(where);
    CHECK(where->status == "sweep_end");
    CHECK(where->derivative == 0.0);
    const auto* off_line = find_row(r, "section.omega_h", "least_damping", mode);
    REQUIRE(off_line);
    CHECK(off_line->status == "ok");
    CHECK(std::isfinite(off_line->derivative));
  }
}

TEST_CASE("status failed: the modes of the perturbed structure cannot be formed", "[sensitivity]") {
  // omega_h = omega_theta with the CG on the elastic axis: the section's two structural modes
  // have one frequency, K - omega^2 M = 0, and Nelson's bordered system for the change of a mode
  // is singular: the perturbed cases of omega_h (and of the density, which sets the section's
  // mass through mass_ratio) cannot be built. Every row of those parameters is `failed`, NaN;
  // the analysis itself is fine.
  const auto tree = section_tree({{"section.cg_offset", "0.0"}, {"section.omega_h", "100"}});
  const auto r = stability::analyse_case(definition(tree, {"section.omega_h", "flight.density"}));
  REQUIRE(r.status == stability::CaseStatus::Ok);
  REQUIRE(!r.sensitivities.empty());
  for (const auto& s : r.sensitivities) {
    INFO(s.parameter << " -> " << s.quantity << " (" << s.mode << ")");
    CHECK(s.status == "failed");
    CHECK(std::isnan(s.derivative));
    CHECK(std::isnan(s.normalised));
  }
}

TEST_CASE("status tangency: a damping threshold that touches the minimum of a mode", "[sensitivity]") {
  // A symmetric section (CG on the elastic axis, omega_h = omega_theta) with quasi-steady
  // aerodynamics: its pitch mode has a shallow negative minimum of damping at a low airspeed.
  // With the threshold zeta_s 1e-14 short of -zeta*, g = zeta + zeta_s dips below zero on
  // V* +- 4e-5 m/s only (an airspeed of the sweep is put at V* so that the analysis sees the
  // dip): the onset and recovery found there are where the curve touches the threshold,
  // |zeta_V| V ~ 3e-9 < 1e-8, and have no crossing derivative.
  auto tree = section_tree({{"section.cg_offset", "0.0"}, {"section.omega_h", "100"},
                            {"aero.model", "quasi_steady"},
                            {"flight.velocity", "{start: 1, stop: 20, num: 20}"},
                            {"section.structural_damping", "0.0"}});
  const std::string key = "section.structural_damping";
  const auto first = stability::analyse_case(definition(tree, {key}));
  REQUIRE(first.status == stability::CaseStatus::Ok);
  const auto* least = find_row(first, key, "least_damping", "1T");
  REQUIRE(least);
  REQUIRE(least->status == "ok");
  const double v_star = least->event_velocity, zeta_star = least->quantity_value;
  REQUIRE(zeta_star < 0);
  std::vector<double> velocity;
  for (int v = 1; v <= 20; ++v) velocity.push_back(v);
  velocity.insert(std::upper_bound(velocity.begin(), velocity.end(), v_star), v_star);
  study::Value list = study::Value::sequence();
  for (const double v : velocity) list.push_back(study::Value::number(v));
  study::set_path(tree, "flight.velocity", list);
  study::set_path(tree, key, study::Value::number(-zeta_star - 1e-14));
  const auto r = stability::analyse_case(definition(tree, {key}));
  REQUIRE(r.status == stability::CaseStatus::Ok);
  int touching = 0;
  for (const auto& s : r.sensitivities)
    if (s.mode == "1T" && (s.quantity == "flutter_onset" || s.quantity == "flutter_recovery")) {
      INFO(s.quantity << " at " << s.event_velocity);
      CHECK(std::abs(s.event_velocity - v_star) < 1e-3);
      CHECK(s.status == "tangency");
      CHECK(std::isnan(s.derivative));
      CHECK(std::isnan(s.normalised));
      ++touching;
    }
  CHECK(touching == 2);
}

TEST_CASE("status not_located: a corner minimum whose one-sided slopes cannot be formed", "[sensitivity]") {
  // The lift slope of a table falls from 2 pi to 1 up to Mach 0.2 and rises after: the plunge
  // mode's damping has a corner minimum on that grid line (200 m/s at a = 1000 m/s). The engine
  // confirms a corner from the one-sided secants over 1e-6 of V on either side, each inside one
  // piece of the data. A second grid line 0.5e-6 of V above the first leaves no such piece after
  // the corner: the minimum is `not_located`. With the single line it is `ok`.
  const auto run = [](const std::string& mach, const std::string& lift, const std::string& moment) {
    // One file per table (the input cache keys tables by path).
    const std::string table = (std::filesystem::temp_directory_path() /
                               fmt::format("ccflutter_sensitivity_corner_{}_{}.yaml", ::getpid(), mach.size())).string();
    std::ofstream(table) << "airfoil_table: corner\nalpha: 0\nextrapolation: error\n"
                            "interpolation: bilinear\nmach: " << mach << "\ncmu: [0.0, 0.01]\n"
                            "lift_slope: " << lift << "\nmoment_slope: " << moment << "\n";
    const auto tree = section_tree({{"flight.speed_of_sound", "1000"},
                                    {"flight.velocity", "{start: 150, stop: 300, num: 16}"},
                                    {"aero.model", "leishman"},
                                    {"section.airfoil", "{file: " + table + "}"}});
    auto r = stability::analyse_case(definition(tree, {"section.omega_h"}));
    std::filesystem::remove(table);
    return r;
  };
  const auto one = run("[0.04, 0.2, 0.35]", "[[6.2832, 6.2832], [1.0, 1.0], [6.2832, 6.2832]]",
                       "[[0.0, 0.0], [0.0, 0.0], [0.0, 0.0]]");
  REQUIRE(one.status == stability::CaseStatus::Ok);
  const auto* corner = find_row(one, "section.omega_h", "least_damping", "1B");
  REQUIRE(corner);
  CHECK(corner->event_velocity == Approx(200.0).epsilon(1e-9));
  CHECK(corner->status == "ok");
  CHECK(std::isfinite(corner->derivative));

  const auto two = run("[0.04, 0.2, 0.2000001, 0.35]",
                       "[[6.2832, 6.2832], [1.0, 1.0], [1.0, 1.0], [6.2832, 6.2832]]",
                       "[[0.0, 0.0], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0]]");
  REQUIRE(two.status == stability::CaseStatus::Ok);
  for (const char* q : {"least_damping", "least_damping_velocity"}) {
    INFO(q);
    const auto* s = find_row(two, "section.omega_h", q, "1B");
    REQUIRE(s);
    CHECK(s->event_velocity == Approx(200.0).epsilon(1e-9));
    CHECK(s->status == "not_located");
    CHECK(std::isnan(s->derivative));
    CHECK(std::isnan(s->normalised));
  }
}

TEST_CASE("a pair that splits on the positive real axis: its required damping is pinned at 1 on any grid",
          "[sensitivity]") {
  // Quasi-steady aerodynamics with the elastic axis at a = 0.25 (between mid-chord and the
  // three-quarter chord): the pitch damping moment pi rho b^3 U (1/2 - a) 2a theta' is
  // destabilising, and the aerodynamic stiffness brings the pitch frequency to zero towards
  // divergence. With omega_h = 300 rad/s (3 omega_theta) the plunge mode stays away and with
  // mass_ratio 1 the negative damping is large: the 1T pair meets the real axis at p = 3.05 rad/s,
  // V_s = 39.9636 m/s, and splits into two unstable real roots. Its least damping is then a real
  // root (zeta = -1, `real_root`), and its required structural damping is 1, the limit of zeta
  // at the split: pinned there, derivative 0 (`real_root`). The same rows come out on a grid with
  // an airspeed put at the split itself (bisected to adjacent doubles on the discriminant of the
  // pair, solve_pair, on its complex side), where the root is a defective double root to rounding
  // (separation 1 / (|y| ||T_p||) 2e-8 to 4e-7): refined from there the row was `repeated_root`,
  // and from the grid point 35 m/s (12 % below V_s) `not_located`: a status that changed with
  // the grid.
  const std::vector<std::string> keys{"section.omega_h", "section.omega_theta"};
  auto tree = section_tree({{"aero.model", "quasi_steady"}, {"section.elastic_axis", "0.25"},
                            {"section.omega_h", "300"}, {"section.mass_ratio", "1"},
                            {"flight.velocity", "{start: 5, stop: 60, num: 12}"}});
  const auto plain = stability::analyse_case(definition(tree, keys));
  REQUIRE(plain.status == stability::CaseStatus::Ok);
  REQUIRE(plain.mode_label.size() == 2);
  const auto pitch = std::find(plain.mode_label.begin(), plain.mode_label.end(), "1T") - plain.mode_label.begin();
  REQUIRE(pitch < 2);
  const auto& split = plain.min_damping[static_cast<std::size_t>(pitch)];
  REQUIRE(split.mode == "1T");
  REQUIRE(split.damping == -1.0);
  REQUIRE(split.required_structural_damping == 1.0);
  REQUIRE(split.velocity == Approx(39.9636).epsilon(1e-5));

  // The split to adjacent doubles: the pair's discriminant < 0 (complex) at `a`, > 0 at `b`.
  const auto d = definition(tree, keys);
  const auto structure = std::make_shared<const stability::StructuralCase>(stability::build_structure(d));
  const stability::AeroelasticModel model(d, structure);
  const auto discriminant = [&](double v) {
    const auto form = stability::rational_form(model.modal_system(v, 1.0, false), std::nullopt, v);
    const auto pair = stability::solve_pair(form, 3.0, 1.0, 10.0);
    REQUIRE(pair.converged());
    return pair.discriminant;
  };
  double a = split.velocity * (1 - 1e-6), b = split.velocity * (1 + 1e-6);
  REQUIRE(discriminant(a) < 0);
  REQUIRE(discriminant(b) > 0);
  for (double m = 0.5 * (a + b); m > a && m < b; m = 0.5 * (a + b)) (discriminant(m) < 0 ? a : b) = m;

  std::vector<double> velocity = plain.velocity;
  velocity.insert(std::upper_bound(velocity.begin(), velocity.end(), a), a);
  study::Value list = study::Value::sequence();
  for (const double v : velocity) list.push_back(study::Value::number(v));
  study::set_path(tree, "flight.velocity", list);
  const auto r = stability::analyse_case(definition(tree, keys));
  REQUIRE(r.status == stability::CaseStatus::Ok);
  const auto at = static_cast<Eigen::Index>(std::find(r.velocity.begin(), r.velocity.end(), a) - r.velocity.begin());
  REQUIRE(at < static_cast<Eigen::Index>(r.velocity.size()));
  REQUIRE(r.eigenvalue(at, pitch).imag() != 0.0);  // still the oscillatory pair: the least oscillatory point

  for (const auto* c : {&plain, &r})
    for (const auto& key : keys) {
      INFO(key << (c == &r ? ", with the airspeed at the split" : ""));
      const auto* required = find_row(*c, key, "required_structural_damping", "1T");
      REQUIRE(required);
      CHECK(required->status == "real_root");
      CHECK(required->derivative == 0.0);
      CHECK(required->quantity_value == 1.0);
      for (const char* q : {"least_damping", "least_damping_velocity"}) {
        const auto* s = find_row(*c, key, q, "1T");
        REQUIRE(s);
        CHECK(s->status == "real_root");
      }
      const auto* plunge = find_row(*c, key, "least_damping", "1B");
      REQUIRE(plunge);
      CHECK(plunge->status == "ok");
      CHECK(std::isfinite(plunge->derivative));
    }
  // Every row is the same on both grids.
  REQUIRE(r.sensitivities.size() == plain.sensitivities.size());
  for (std::size_t i = 0; i < r.sensitivities.size(); ++i) {
    const auto &s = r.sensitivities[i], &base = plain.sensitivities[i];
    INFO(s.parameter << " -> " << s.quantity << " (" << s.mode << "): " << s.status << ", without " << base.status);
    REQUIRE((s.parameter == base.parameter && s.quantity == base.quantity && s.mode == base.mode));
    CHECK(s.status == base.status);
    if (std::isnan(base.derivative))
      CHECK(std::isnan(s.derivative));
    else
      CHECK(s.derivative == Approx(base.derivative).epsilon(1e-12).margin(1e-300));
  }
}

// The SP divergence recovery's derivatives to EI and pitch inertia (normalised 7.5e-6 and 8e-6,
// below check_agreement's 1e-4: held there to the absolute floor only). A central difference of
// whole analyses cannot resolve them: the crossings are refined to 1e-10, and even polished to
// rounding (a secant on det T~(0) of the perturbed model, modes recomputed) they carry ~1e-5 of
// this derivative as noise at H = 1e-2 theta, while V_d(theta) is curved enough that 4th- and
// 6th-order differences drift by 1e-3 at H = 0.1 theta (build/test_stability "[.divergence_steps]").
// The reference is the slope at theta of least-squares polynomials (degree 6 and 8) through 41
// polished crossings on theta +- 6 %, which agree with each other to 8e-6.
namespace {

struct DivergenceReference {
  double engine, degree6, degree8;
};

DivergenceReference sp_divergence_reference(const study::Value& tree, const std::string& key, bool report_steps) {
  const double theta = *study::find_path(tree, key)->as_number();
  const auto polished = [&](double x) {
    study::Value t = tree;
    study::set_path(t, key, study::Value::number(x));
    const auto d = study::parse_case_config(t, cache()).definition;
    const double v = row_of(stability::analyse_case(definition(t, {key})), "divergence_recovery", "SP").quantity_value;
    const auto structure = std::make_shared<const stability::StructuralCase>(stability::build_structure(d));
    const stability::AeroelasticModel model(d, structure);
    const auto neutral = stability::neutral_subspace(model);
    const auto det = [&](double u) {
      const auto f = stability::rational_form(model.modal_system(u, 1.0, false), neutral, u);
      return stability::form_at(f, 0.0).real().determinant();
    };
    double a = v, b = v * (1 + 1e-9), ga = det(a), gb = det(b);
    for (int it = 0; it < 30 && std::abs(b - a) > 1e-16 * v && gb != ga; ++it) {
      const double c = b - gb * (b - a) / (gb - ga);
      a = b;
      ga = gb;
      b = c;
      gb = det(b);
    }
    REQUIRE(std::abs(b - v) <= 1e-9 * v);  // the analysis' crossing, polished
    return b;
  };
  DivergenceReference r{};
  const auto result = stability::analyse_case(definition(tree, {key}));
  const auto& row = row_of(result, "divergence_recovery", "SP");
  REQUIRE(row.status == "ok");
  r.engine = row.derivative;
  if (report_steps)
    for (const double rel : {1e-2, 3e-2, 0.1}) {
      const double H = rel * std::abs(theta);
      double y[6];
      int k = 0;
      for (const double o : {-3 * H, -2 * H, -H, H, 2 * H, 3 * H}) y[k++] = polished(theta + o);
      fmt::print("{} -> SP divergence recovery, H {} theta: 4th-order difference {:.10g}, 6th-order {:.10g}\n", key,
                 rel, (8 * (y[3] - y[2]) - (y[4] - y[1])) / (12 * H),
                 (45 * (y[3] - y[2]) - 9 * (y[4] - y[1]) + (y[5] - y[0])) / (60 * H));
    }
  constexpr double range = 0.06;
  constexpr int points = 41;
  std::vector<double> xs, ys;
  for (int j = 0; j < points; ++j) {
    xs.push_back(range * (2.0 * j / (points - 1) - 1.0));  // x = theta' / theta - 1 in [-range, range]
    ys.push_back(polished(theta * (1 + xs.back())));
  }
  for (const int degree : {6, 8}) {
    Eigen::MatrixXd A(points, degree + 1);
    Eigen::VectorXd b(points);
    for (int i = 0; i < points; ++i) {
      for (int d = 0; d <= degree; ++d) A(i, d) = std::pow(xs[static_cast<std::size_t>(i)] / range, d);
      b(i) = ys[static_cast<std::size_t>(i)] - ys[points / 2];
    }
    const double slope = A.colPivHouseholderQr().solve(b)(1) / (range * theta);
    (degree == 6 ? r.degree6 : r.degree8) = slope;
  }
  return r;
}

}  // namespace

TEST_CASE("baseline SP divergence recovery: derivatives to EI and pitch inertia against polished whole analyses",
          "[sensitivity][whole]") {
  const auto tree = config_tree("baseline");
  for (const std::string key : {"wing.EI", "fuselage.pitch_inertia"}) {
    const auto r = sp_divergence_reference(tree, key, false);
    if (std::getenv("CCFLUTTER_SENSITIVITY_REPORT"))
      fmt::print("{} -> SP divergence recovery: engine {:.10g}, least squares degree 6 {:.10g} (rel {:.2e}), degree 8 "
                 "{:.10g} (rel {:.2e})\n",
                 key, r.engine, r.degree6, std::abs(r.engine / r.degree6 - 1), r.degree8, std::abs(r.engine / r.degree8 - 1));
    INFO(key << ": engine " << r.engine << ", least squares of degree 6 " << r.degree6 << ", of degree 8 " << r.degree8);
    CHECK(std::abs(r.degree6 - r.degree8) <= 1e-5 * std::abs(r.degree6));
    CHECK(std::abs(r.engine - r.degree6) <= 1e-5 * std::abs(r.degree6));
    CHECK(std::abs(r.engine - r.degree8) <= 1e-5 * std::abs(r.degree8));
  }
}

// The differences of polished crossings against their step (why the test above fits instead). A
// diagnostic, not run by default: build/test_stability "[.divergence_steps]".
TEST_CASE("SP divergence recovery: differences of polished whole analyses against their step", "[.divergence_steps]") {
  const auto tree = config_tree("baseline");
  for (const std::string key : {"wing.EI", "fuselage.pitch_inertia"}) {
    const auto r = sp_divergence_reference(tree, key, true);
    fmt::print("{}: engine {:.10g}, least squares (degree 6, 8) {:.10g}, {:.10g}\n", key, r.engine, r.degree6, r.degree8);
  }
}
