// Flutter and divergence against the published benchmarks of VALIDATION.md (V2, V3, V4).
#include <catch2/catch.hpp>

#include <cmath>

#include "ccflutter/stability/analysis.hpp"
#include "ccflutter/study/config.hpp"

using namespace ccflutter;
using stability::CrossingKind;

namespace {

study::CaseConfig load(const std::string& rel, const std::vector<std::string>& sets = {}) {
  study::Value tree = study::load_yaml_file(std::string(CCFLUTTER_SOURCE_DIR) + "/" + rel);
  for (const auto& s : sets) {
    const auto eq = s.find('=');
    study::set_path(tree, s.substr(0, eq), study::parse_yaml(s.substr(eq + 1), "--set"));
  }
  study::InputCache cache;
  return study::parse_case_config(tree, cache);
}

const stability::Crossing* first(const stability::CaseResult& r, CrossingKind kind,
                                 const std::string& mode = "") {
  for (const auto& c : r.crossings)
    if (c.kind == kind && (mode.empty() || c.mode == mode)) return &c;
  return nullptr;
}

void dump(const stability::CaseResult& r) {
  for (const auto& c : r.crossings)
    UNSCOPED_INFO(c.mode << " " << stability::to_string(c.kind) << " V=" << c.velocity
                         << " w=" << c.frequency);
  for (const auto& n : r.notes) UNSCOPED_INFO("note: " << n);
  UNSCOPED_INFO("status " << stability::to_string(r.status) << " " << r.message);
}

}  // namespace

TEST_CASE("Hodges-Pierce section: flutter 2.170 b w_theta at 0.644 w_theta, divergence 2.828",
          "[stability][validation]") {
  // VALIDATION.md V2 (R.T. Jones 2-lag state space): b = 1, omega_theta = 100.
  const auto cfg = load("tests/data/configs/hodges_pierce.yaml");
  const auto r = stability::analyse_case(cfg.definition);
  dump(r);
  REQUIRE(r.status == stability::CaseStatus::Ok);
  const auto* flutter = first(r, CrossingKind::FlutterOnset);
  REQUIRE(flutter != nullptr);
  CHECK(flutter->velocity / 100.0 == Approx(2.170).epsilon(0.01));
  CHECK(flutter->frequency / 100.0 == Approx(0.644).epsilon(0.015));
  const auto* divergence = first(r, CrossingKind::DivergenceOnset);
  REQUIRE(divergence != nullptr);
  CHECK(divergence->velocity / 100.0 == Approx(2.828).epsilon(0.01));
}

TEST_CASE("Goland wing flutters at 137.3 m/s and 70 rad/s, the US copy agrees to 1e-6",
          "[stability][validation]") {
  // VALIDATION.md V3: Jones 2-lag strip theory 137.6 m/s / 69.4 rad/s, exact C(k) 137.26 / 70.07.
  const auto si = stability::analyse_case(load("configs/goland.yaml").definition);
  dump(si);
  REQUIRE(si.status == stability::CaseStatus::Ok);
  const auto* f = first(si, CrossingKind::FlutterOnset);
  REQUIRE(f != nullptr);
  CHECK(f->velocity == Approx(137.3).epsilon(0.01));
  CHECK(f->frequency == Approx(70.0).epsilon(0.02));

  const auto us = stability::analyse_case(load("configs/goland_us.yaml").definition);
  const auto* g = first(us, CrossingKind::FlutterOnset);
  REQUIRE(g != nullptr);
  CHECK(g->mode == f->mode);
  CHECK(g->velocity * 0.3048 == Approx(f->velocity).epsilon(1e-6));
  CHECK(g->frequency == Approx(f->frequency).epsilon(1e-6));
  REQUIRE(us.natural_frequency.size() == si.natural_frequency.size());
  for (std::size_t i = 0; i < si.natural_frequency.size(); ++i)
    CHECK(us.natural_frequency[i] == Approx(si.natural_frequency[i]).epsilon(1e-9));
}

TEST_CASE("required structural damping is confirmed by a modal-damping rerun", "[stability][validation]") {
  // VALIDATION.md V4: a mildly unstable case (a single-DOF bending instability from a slightly
  // negative lift slope, like CC flutter), rerun with that viscous modal damping added.
  // (For a coupled flutter mode the criterion is looser: the added 2 zeta_s w_i acts at the
  // in-vacuo frequency, not the flutter frequency.)
  const std::vector<std::string> mild = {"model=cantilever", "wing.elements=8",
                                         "wing.airfoil={lift_slope: -0.5, moment_slope: 0.0}",
                                         "flight.velocity={start: 60, stop: 400, num: 18}"};
  const auto bare = stability::analyse_case(load("configs/baseline.yaml", mild).definition);
  REQUIRE(bare.status == stability::CaseStatus::Ok);
  const stability::MinDamping* worst = nullptr;
  for (const auto& m : bare.min_damping)
    if (!worst || m.required_structural_damping > worst->required_structural_damping) worst = &m;
  REQUIRE(worst != nullptr);
  INFO(worst->mode << " requires " << worst->required_structural_damping);
  REQUIRE(worst->mode == "1B");
  REQUIRE(worst->required_structural_damping > 0.005);
  REQUIRE(worst->required_structural_damping < 0.05);
  auto sets = mild;
  sets.push_back("analysis.structural_damping_model=modal");
  sets.push_back("wing.structural_damping=" + std::to_string(worst->required_structural_damping));
  const auto damped = stability::analyse_case(load("configs/baseline.yaml", sets).definition);
  REQUIRE(damped.status == stability::CaseStatus::Ok);
  bool found = false;
  for (const auto& m : damped.min_damping)
    if (m.mode == worst->mode) {
      found = true;
      CHECK(std::abs(m.damping) < 0.002);
    }
  CHECK(found);
}
