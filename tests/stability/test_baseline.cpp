// The baseline aircraft of MODEL.md §6: root loci, tracking quality and the paper's main claims
// that the stability layer alone decides (PAPER_RESULTS.md R2, R4).
#include <catch2/catch.hpp>

#include <cmath>

#include "ccflutter/stability/analysis.hpp"
#include "ccflutter/stability/root_locus.hpp"
#include "ccflutter/study/config.hpp"

using namespace ccflutter;
using stability::CrossingKind;

namespace {

const char* kHighBlowing = "wing.blowing={schedule: constant_pressure_ratio, cmu_mach2: 0.004}";

stability::CaseDefinition baseline(const std::vector<std::string>& sets = {}) {
  study::Value tree = study::load_yaml_file(std::string(CCFLUTTER_SOURCE_DIR) + "/configs/baseline.yaml");
  for (const auto& s : sets) {
    const auto eq = s.find('=');
    study::set_path(tree, s.substr(0, eq), study::parse_yaml(s.substr(eq + 1), "--set"));
  }
  study::InputCache cache;
  return study::parse_case_config(tree, cache).definition;
}

std::vector<const stability::Crossing*> crossings(const stability::CaseResult& r,
                                                  const std::string& mode, CrossingKind kind) {
  std::vector<const stability::Crossing*> out;
  for (const auto& c : r.crossings)
    if (c.mode == mode && c.kind == kind) out.push_back(&c);
  return out;
}

int column(const stability::CaseResult& r, const std::string& label) {
  for (std::size_t j = 0; j < r.mode_label.size(); ++j)
    if (r.mode_label[j] == label) return static_cast<int>(j);
  FAIL("no mode " << label);
  return -1;
}

}  // namespace

TEST_CASE("baseline cantilever, high blowing: 1B CC flutter from the start, recovering near 500 ft/s",
          "[stability][paper]") {
  const auto blown = stability::analyse_case(baseline({"model=cantilever", kHighBlowing}));
  REQUIRE(blown.status == stability::CaseStatus::Ok);
  const auto onset = crossings(blown, "1B", CrossingKind::FlutterOnset);
  const auto recovery = crossings(blown, "1B", CrossingKind::FlutterRecovery);
  REQUIRE(onset.size() == 1);
  CHECK(onset[0]->at_sweep_start);
  REQUIRE(recovery.size() == 1);
  INFO("1B recovers at " << recovery[0]->velocity << " ft/s");
  CHECK(recovery[0]->velocity > 450.0);
  CHECK(recovery[0]->velocity < 550.0);

  // 1T is unaffected by blowing (R2): damping within 0.01 of the unblown case everywhere.
  const auto unblown = stability::analyse_case(baseline({"model=cantilever"}));
  REQUIRE(unblown.status == stability::CaseStatus::Ok);
  const int a = column(blown, "1T"), b = column(unblown, "1T");
  const double worst = (blown.damping.col(a) - unblown.damping.col(b)).cwiseAbs().maxCoeff();
  INFO("largest 1T damping difference " << worst);
  CHECK(worst < 0.01);
}

TEST_CASE("baseline aircraft, high blowing: short period statically unstable, recovering near 400 ft/s",
          "[stability][paper]") {
  const auto r = stability::analyse_case(baseline({kHighBlowing}));
  REQUIRE(r.status == stability::CaseStatus::Ok);
  const auto onset = crossings(r, "SP", CrossingKind::DivergenceOnset);
  const auto recovery = crossings(r, "SP", CrossingKind::DivergenceRecovery);
  REQUIRE(onset.size() == 1);
  CHECK(onset[0]->at_sweep_start);
  REQUIRE(recovery.size() == 1);
  INFO("SP restabilises at " << recovery[0]->velocity << " ft/s");
  CHECK(recovery[0]->velocity > 350.0);
  CHECK(recovery[0]->velocity < 450.0);
  const int sp = column(r, "SP");
  CHECK(r.eigenvalue(0, sp).imag() == 0.0);  // a real positive root at the start
  CHECK(r.eigenvalue(0, sp).real() > 0.0);
  const auto bending = crossings(r, "1B", CrossingKind::FlutterRecovery);
  REQUIRE(bending.size() == 1);
  CHECK(bending[0]->velocity > 450.0);
  CHECK(bending[0]->velocity < 550.0);
}

TEST_CASE("96-point sweeps of the baseline configs keep every label (no swaps)", "[stability]") {
  for (const auto& sets : std::vector<std::vector<std::string>>{
           {"model=cantilever"}, {"model=cantilever", kHighBlowing}, {}, {kHighBlowing}}) {
    auto c = baseline(sets);
    c.flight.velocities.clear();
    for (int k = 0; k < 96; ++k) c.flight.velocities.push_back(60.0 + k * 940.0 / 95.0);
    const auto r = stability::analyse_case(c);
    REQUIRE(r.status == stability::CaseStatus::Ok);
    for (std::size_t j = 0; j < r.mode_label.size(); ++j) {
      if (r.mode_label[j] == "SP") continue;  // rigid: frequency starts at 0
      for (int k = 1; k < r.frequency.rows(); ++k) {
        const double f0 = std::abs(r.frequency(k - 1, j)), f1 = std::abs(r.frequency(k, j));
        INFO(r.mode_label[j] << " at " << r.velocity[k] << ": " << f0 << " -> " << f1);
        CHECK(std::abs(f1 - f0) <= 0.05 * std::max(f0, f1));
      }
    }
  }
}

TEST_CASE("every reported root has an eigen residual below 1e-10", "[stability]") {
  for (const auto& sets : std::vector<std::vector<std::string>>{
           {"model=cantilever", kHighBlowing}, {kHighBlowing}, {"wing.sweep=45", kHighBlowing}}) {
    auto c = baseline(sets);
    c.flight.velocities = {80, 200, 400, 600, 800, 1000};
    const auto structure = std::make_shared<const stability::StructuralCase>(stability::build_structure(c));
    const stability::AeroelasticModel model(c, structure);
    const stability::RootLocus locus(model, c.flight.velocities);
    for (const auto& s : locus.states())
      for (const auto& root : s.roots) {
        INFO("V = " << s.t << " p = " << root.p);
        CHECK(root.residual < 1e-10);
      }
  }
}

TEST_CASE("reduced and full solvers give the same structural roots to 1e-9", "[stability]") {
  const std::vector<std::vector<std::string>> cases = {
      {"model=cantilever", "wing.elements=6"},
      {"wing.elements=6", kHighBlowing},
      {"wing.elements=6", "wing.sweep=-30", kHighBlowing},
      {"wing.elements=6", "aero.model=wagner"},
      {"wing.elements=6", "aero.model=quasi_steady", "model=cantilever"},
      {"wing.elements=6", "aero.model=wagner", "wing.sweep=30", "wing.root_offset=0"}};
  for (const auto& sets : cases) {
    auto reduced = baseline(sets);
    reduced.flight.velocities = {100, 300, 500, 700};
    auto full = reduced;
    full.solver = stability::SolverKind::Full;
    const auto a = stability::analyse_case(reduced), b = stability::analyse_case(full);
    REQUIRE(a.status == stability::CaseStatus::Ok);
    REQUIRE(b.status == stability::CaseStatus::Ok);
    REQUIRE(a.mode_label == b.mode_label);
    for (int k = 0; k < a.eigenvalue.rows(); ++k)
      for (int j = 0; j < a.eigenvalue.cols(); ++j) {
        INFO(a.mode_label[j] << " at " << a.velocity[k] << ": " << a.eigenvalue(k, j) << " vs "
                             << b.eigenvalue(k, j));
        CHECK(std::abs(a.eigenvalue(k, j) - b.eigenvalue(k, j)) <= 1e-9 * std::abs(b.eigenvalue(k, j)));
      }
  }
}

TEST_CASE("a huge fuselage reproduces the cantilever crossings within 0.1 %", "[stability][validation]") {
  // VALIDATION.md V4: fuselage mass and pitch inertia x 1e8.
  const auto cantilever = stability::analyse_case(baseline({"model=cantilever", kHighBlowing}));
  const auto heavy = stability::analyse_case(
      baseline({kHighBlowing, "fuselage.mass=4.277e+10", "fuselage.pitch_inertia=3.4237e+12"}));
  REQUIRE(cantilever.status == stability::CaseStatus::Ok);
  REQUIRE(heavy.status == stability::CaseStatus::Ok);
  int compared = 0;
  for (const auto& c : cantilever.crossings) {
    const stability::Crossing* match = nullptr;
    for (const auto& h : heavy.crossings)
      if (h.mode == c.mode && h.kind == c.kind && std::abs(h.velocity - c.velocity) < 0.01 * c.velocity)
        match = &h;
    INFO(c.mode << " " << stability::to_string(c.kind) << " at " << c.velocity);
    REQUIRE(match != nullptr);
    CHECK(match->velocity == Approx(c.velocity).epsilon(1e-3));
    ++compared;
  }
  CHECK(compared >= 3);
}

TEST_CASE("a split short period reports its less stable real root", "[stability]") {
  // Wing at the CG, no tail, high blowing, half fuselage mass: the short period starts as two
  // real roots (one positive); the tracked SP must be the positive one, matching its
  // divergence-type crossing, until it restabilises.
  auto c = baseline({kHighBlowing, "tail=null", "wing.root_offset=0", "fuselage.mass=213.85"});
  const auto r = stability::analyse_case(c);
  REQUIRE(r.status == stability::CaseStatus::Ok);
  const int sp = column(r, "SP");
  CHECK(r.eigenvalue(0, sp).imag() == 0.0);
  CHECK(r.eigenvalue(0, sp).real() > 0.0);
  const auto onset = crossings(r, "SP", CrossingKind::DivergenceOnset);
  REQUIRE(!onset.empty());
  CHECK(onset[0]->at_sweep_start);
  for (const auto& m : r.min_damping)
    if (m.mode == "SP") CHECK(m.damping == -1.0);
  // Until the recovery, every SP point is the unstable real root.
  const auto recovery = crossings(r, "SP", CrossingKind::DivergenceRecovery);
  const double until = recovery.empty() ? r.velocity.back() : recovery[0]->velocity;
  for (int k = 0; k < static_cast<int>(r.velocity.size()) && r.velocity[k] < until; ++k) {
    INFO("V = " << r.velocity[k] << ": " << r.eigenvalue(k, sp));
    CHECK(r.eigenvalue(k, sp).real() > 0.0);
  }
}
