// The mode at each crossing (issue 15 item 6, mode_shape.hpp): computed at the refined crossing
// airspeed (its damping is the threshold to the crossing tolerance, which no output airspeed
// has), a root of T(p) with a small residual, the eigenvector of the full state matrix of Eq. 18
// at that airspeed, independent of the output grid, and physically the coupled bending-torsion
// mode the benchmarks say flutters.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "ccflutter/io/result_file.hpp"
#include "ccflutter/io/summary.hpp"
#include "ccflutter/stability/aeroelastic_system.hpp"
#include "ccflutter/stability/analysis.hpp"
#include "ccflutter/stability/model_builder.hpp"
#include "ccflutter/stability/tracking.hpp"
#include "ccflutter/study/config.hpp"
#include "ccflutter/study/loader.hpp"
#include "../test_support.hpp"

using namespace ccflutter;
using stability::CrossingKind;

namespace test_mode_shape {

namespace {

stability::CaseDefinition load(const std::string& rel) {
  const study::Value tree = study::load_yaml_file(std::string(CCFLUTTER_SOURCE_DIR) + "/" + rel);
  study::InputCache cache;
  return study::parse_case_config(tree, cache).definition;
}

const stability::CrossingMode* shape_of(const stability::CaseResult& r, CrossingKind kind) {
  for (const auto& m : r.crossing_modes)
    if (m.kind == kind) return &m;
  return nullptr;
}

int coordinate(const stability::CrossingMode& m, const std::string& label) {
  const auto it = std::find(m.coordinate.begin(), m.coordinate.end(), label);
  REQUIRE(it != m.coordinate.end());
  return static_cast<int>(it - m.coordinate.begin());
}

/// The eigenvalue of the full state matrix of Eq. 18 at the crossing airspeed nearest the shape's
/// root, and the MAC of its modal part (the first n entries of [z, z', x]) with the shape's.
std::pair<double, double> state_matrix_check(const stability::CaseDefinition& def,
                                             const stability::CrossingMode& m) {
  const auto structure = std::make_shared<const stability::StructuralCase>(stability::build_structure(def));
  const stability::AeroelasticModel model(def, structure);
  const Eigen::MatrixXd A = stability::AeroelasticModel::state_matrix(model.modal_system(m.velocity));
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(A);
  REQUIRE(eig.info() == Eigen::Success);
  Eigen::Index best = 0;
  double distance = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < A.rows(); ++i)
    if (std::abs(eig.eigenvalues()(i) - m.eigenvalue) < distance) {
      distance = std::abs(eig.eigenvalues()(i) - m.eigenvalue);
      best = i;
    }
  const Eigen::VectorXcd z = eig.eigenvectors().col(best).head(model.modes());
  return {distance / std::abs(m.eigenvalue), stability::mac(z, m.modal)};
}

/// The shape is the one the retained modes give for its modal vector (recomputed here).
void check_physical_shape(const stability::CaseDefinition& def, const stability::CrossingMode& m) {
  const auto s = stability::build_structure(def);
  const Eigen::VectorXcd full = s.basis.shapes_full.cast<std::complex<double>>() * m.modal;
  REQUIRE(static_cast<Eigen::Index>(m.station.size()) * 3 == full.size());
  double largest = 0;
  for (std::size_t i = 0; i < m.station.size(); ++i) {
    CHECK(std::abs(m.bending(i) - full(3 * i) / m.semichord) <= 1e-12);
    CHECK(std::abs(m.twist(i) - full(3 * i + 2)) <= 1e-12);
    largest = std::max({largest, std::abs(m.bending(i)), std::abs(m.twist(i))});
  }
  CHECK(largest == Approx(1.0).epsilon(1e-14));
}

}  // namespace

TEST_CASE("Goland wing: the flutter mode at the refined crossing is the state matrix's eigenvector, "
          "a coupled first bending and torsion", "[stability][mode_shape]") {
  const auto def = load("configs/goland.yaml");
  const auto r = stability::analyse_case(def);
  REQUIRE(r.status == stability::CaseStatus::Ok);
  REQUIRE(r.crossing_modes.size() == r.crossings.size());
  const auto* m = shape_of(r, CrossingKind::FlutterOnset);
  REQUIRE(m != nullptr);
  const auto& crossing = r.crossings[static_cast<std::size_t>(m->crossing)];
  CHECK(crossing.kind == CrossingKind::FlutterOnset);
  CHECK(m->velocity == crossing.velocity);
  CHECK(m->mode == crossing.mode);
  CHECK(std::abs(m->eigenvalue.imag()) == Approx(crossing.frequency).epsilon(1e-12));

  // At the refined crossing airspeed, not the nearest output airspeed: the root's damping is the
  // threshold to the crossing tolerance, while the nearest output point's is far from it.
  const double zeta_s = def.structural_damping;
  CHECK(std::abs(stability::damping_ratio(m->eigenvalue) + zeta_s) < 1e-9);
  std::size_t k = 0;
  for (std::size_t i = 0; i < r.velocity.size(); ++i)
    if (std::abs(r.velocity[i] - m->velocity) < std::abs(r.velocity[k] - m->velocity)) k = i;
  const int j = static_cast<int>(std::find(r.mode_label.begin(), r.mode_label.end(), m->mode) -
                                 r.mode_label.begin());
  CHECK(std::abs(r.damping(static_cast<Eigen::Index>(k), j) + zeta_s) > 1e-5);

  CHECK(m->residual < 1e-12);
  const auto [distance, mac] = state_matrix_check(def, *m);
  CHECK(distance < 1e-9);
  CHECK(mac > 1.0 - 1e-6);
  check_physical_shape(def, *m);

  // Goland's flutter mode couples the first bending and the first torsion mode (VALIDATION.md
  // V3: between the 49.5 and 87 rad/s in-vacuo frequencies): most of the energy in those two,
  // each a real share, and bending and twist out of phase (a flutter mode extracts energy only
  // with a phase lag between them).
  const double b1 = m->participation(coordinate(*m, "1B")), t1 = m->participation(coordinate(*m, "1T"));
  INFO("1B " << b1 << ", 1T " << t1);
  CHECK(b1 + t1 > 0.9);
  CHECK(b1 > 0.05);
  CHECK(t1 > 0.05);
  const auto tip = m->station.size() - 1;
  const double lag = std::arg(m->twist(tip) / m->bending(tip));
  INFO("twist leads bending at the tip by " << lag * 180 / M_PI << " deg");
  CHECK(std::abs(std::sin(lag)) > 0.05);
  // The cantilever's root does not move.
  CHECK(std::abs(m->bending(0)) == 0.0);
  CHECK(std::abs(m->twist(0)) == 0.0);

  // summary --json gives each crossing's participation, the text the modes above 5 %.
  io::ResultFile file;
  io::ResultCase c;
  c.id = "goland";
  c.result = r;
  file.cases.push_back(c);
  const auto json = io::summary_json(file);
  const auto& share = json["cases"][0]["crossings"][m->crossing]["participation"];
  CHECK(share["1B"].get<double>() == b1);
  CHECK(share["1T"].get<double>() == t1);
  REQUIRE(b1 > t1);  // largest first
  const std::string line = fmt::format("1B {:.0f}% 1T {:.0f}%", 100 * b1, 100 * t1);
  INFO(io::summary_text(file));
  CHECK(io::summary_text(file).find(line) != std::string::npos);
}

TEST_CASE("crossing modes do not depend on the output grid", "[stability][mode_shape]") {
  auto coarse = load("configs/goland.yaml");
  auto fine = coarse;
  const auto v = coarse.flight.velocities;
  coarse.flight.velocities = {v.front(), 0.5 * (v.front() + v.back()), v.back()};
  fine.flight.velocities.clear();
  for (int k = 0; k < 500; ++k) fine.flight.velocities.push_back(v.front() + (v.back() - v.front()) * k / 499.0);
  fine.flight.velocities.back() = v.back();
  const auto a = stability::analyse_case(coarse), b = stability::analyse_case(fine);
  REQUIRE(a.crossing_modes.size() == b.crossing_modes.size());
  REQUIRE(!a.crossing_modes.empty());
  for (std::size_t k = 0; k < a.crossing_modes.size(); ++k) {
    const auto &x = a.crossing_modes[k], &y = b.crossing_modes[k];
    CHECK(x.velocity == Approx(y.velocity).epsilon(1e-9));
    CHECK(std::abs(x.eigenvalue - y.eigenvalue) <= 1e-8 * std::abs(y.eigenvalue));
    CHECK((x.bending - y.bending).norm() <= 1e-7);
    CHECK((x.twist - y.twist).norm() <= 1e-7);
  }
}

TEST_CASE("Hodges-Pierce section: flutter couples both section modes, the divergence shape is the "
          "static vector of T(0)", "[stability][mode_shape]") {
  const auto def = load("tests/data/configs/hodges_pierce.yaml");
  const auto r = stability::analyse_case(def);
  REQUIRE(r.status == stability::CaseStatus::Ok);
  REQUIRE(r.crossing_modes.size() == r.crossings.size());
  const auto* f = shape_of(r, CrossingKind::FlutterOnset);
  REQUIRE(f != nullptr);
  REQUIRE(f->station.size() == 1);
  const auto [distance, mac] = state_matrix_check(def, *f);
  CHECK(distance < 1e-9);
  CHECK(mac > 1.0 - 1e-6);
  check_physical_shape(def, *f);
  // Coalescence flutter: both in-vacuo modes take a real share; plunge and pitch out of phase.
  CHECK(f->participation(0) > 0.05);
  CHECK(f->participation(1) > 0.05);
  CHECK(std::abs(std::sin(std::arg(f->twist(0) / f->bending(0)))) > 0.05);

  // A cache entry of the case reads back (its checksum covers the shapes: no signed zero or
  // other bit may change on the way).
  {
    io::ResultCase c;
    c.id = "section";
    c.result = r;
    const auto dir = testing::temp_dir("mode_shape_entry");
    io::write_case_entry((dir / "e.h5").string(), c);
    CHECK(io::read_case_entry((dir / "e.h5").string()).result.crossing_modes.size() == r.crossing_modes.size());
    std::filesystem::remove_all(dir);
  }

  const auto* d = shape_of(r, CrossingKind::DivergenceOnset);
  REQUIRE(d != nullptr);
  CHECK(std::abs(d->eigenvalue) < 1e-6);
  CHECK(d->residual < 1e-12);
  CHECK(d->rigid_body_known);
  // Static divergence in closed form: the pitch spring balances the lift 2 pi rho V^2 b theta at
  // e = 1/2 + a semichords ahead of the EA, and the plunge spring m w_h^2 h the same lift, so
  // h / (b theta) = r^2 / (e sigma^2) = 0.24 / (0.3 * 0.16) = 5: plunge up with nose up.
  const std::complex<double> ratio = d->bending(0) / d->twist(0);
  INFO("h / (b theta) = " << ratio);
  CHECK(ratio.real() == Approx(0.24 / (0.3 * 0.16)).epsilon(1e-6));
  CHECK(std::abs(ratio.imag()) < 1e-9);
}

TEST_CASE("aircraft: crossing modes are state-matrix eigenvectors with the fuselage motion, shapes "
          "round-trip through the result file bit for bit", "[stability][mode_shape]") {
  // The paper's aircraft with high blowing (reduced regression study): 1B and 2B flutter humps,
  // the short period unstable (real) from the first airspeed and recovering at 393 ft/s.
  study::InputCache cache;
  const auto loaded = study::load_and_validate(
      std::string(CCFLUTTER_SOURCE_DIR) + "/tests/regression/studies/reg_fig08_aircraft_high_blowing.yaml",
      {}, cache);
  REQUIRE(loaded.configs.size() == 1);
  const auto def = loaded.configs[0].definition;
  const auto r = stability::analyse_case(def);
  REQUIRE(r.status == stability::CaseStatus::Ok);
  REQUIRE(r.crossing_modes.size() == r.crossings.size());
  int flutter = 0, free_static = 0;
  for (const auto& m : r.crossing_modes) {
    INFO(m.mode << " " << stability::to_string(m.kind) << " at " << m.velocity);
    CHECK(m.coordinate.front() == "PL");
    CHECK(m.residual < 1e-12);
    const bool oscillatory = m.kind == CrossingKind::FlutterOnset || m.kind == CrossingKind::FlutterRecovery;
    const auto& x = r.crossings[static_cast<std::size_t>(m.crossing)];
    if (!x.at_sweep_start)  // refined: on the threshold (flutter) or at zero (divergence)
      CHECK(std::abs(oscillatory ? stability::damping_ratio(m.eigenvalue) + def.structural_damping
                                 : m.eigenvalue.real()) < 1e-9);
    if (!oscillatory && !x.at_sweep_start) {
      // p = 0 of a free aircraft: elastic part only (mode_shape.hpp).
      ++free_static;
      CHECK(!m.rigid_body_known);
      CHECK(m.modal.head(2).norm() == 0.0);
      continue;
    }
    flutter += oscillatory;
    CHECK(m.rigid_body_known);
    const auto [distance, mac] = state_matrix_check(def, m);
    CHECK(distance < 1e-9);
    CHECK(mac > 1.0 - 1e-6);
    check_physical_shape(def, m);
    // The root section moves with the fuselage (MODEL.md section 1, paper Eq. 8).
    const double sweep = def.wing.sweep, b = m.semichord;
    const auto w_root = m.plunge * b - def.wing.root_offset * m.pitch;
    CHECK(std::abs(m.bending(0) * b - w_root) <= 1e-12 * (1 + std::abs(w_root)));
    CHECK(std::abs(m.twist(0) - m.pitch * std::cos(sweep)) <= 1e-12);
  }
  CHECK(flutter == 4);
  CHECK(free_static == 1);

  io::ResultFile file;
  file.study_name = "mode shapes";
  io::ResultCase c;
  c.id = "aircraft";
  c.result = r;
  file.cases.push_back(c);
  const auto dir = testing::temp_dir("mode_shape");
  const std::string path = (dir / "r.h5").string();
  io::write_result_file(path, file);
  const auto back = io::read_result_file(path).cases.at(0).result.crossing_modes;
  REQUIRE(back.size() == r.crossing_modes.size());
  for (std::size_t k = 0; k < back.size(); ++k) {
    const auto &x = back[k], &y = r.crossing_modes[k];
    CHECK(x.crossing == y.crossing);
    CHECK(x.mode == y.mode);
    CHECK(x.kind == y.kind);
    CHECK(x.velocity == y.velocity);
    CHECK(x.eigenvalue == y.eigenvalue);
    CHECK(x.coordinate == y.coordinate);
    CHECK(x.station == y.station);
    CHECK(x.modal == y.modal);
    CHECK(x.bending == y.bending);
    CHECK(x.twist == y.twist);
    CHECK(x.plunge == y.plunge);
    CHECK(x.pitch == y.pitch);
    CHECK(x.rigid_body_known == y.rigid_body_known);
  }
  std::filesystem::remove_all(dir);
}

}  // namespace test_mode_shape
