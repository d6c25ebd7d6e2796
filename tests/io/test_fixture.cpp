// A synthetic two-case result (no physics): one ok case with complex roots, crossings and notes,
// one failed case with empty arrays; and a field-by-field equality check (doubles by bits).
// Other test files declare these functions; this file has no test cases of its own.
#include <catch2/catch.hpp>

#include <cstring>

#include "ccflutter/io/result_file.hpp"

namespace ccflutter::io::testing {

using stability::CaseStatus;
using stability::CrossingKind;

namespace {

// A distinctive double found exactly once in the files' raw data (the byte-flip test).
constexpr double kMarkerVelocity = 321.98765432109876;

ResultCase ok_case() {
  ResultCase c;
  c.index = 0;
  c.id = "sweep_m45_base";
  c.key = "3f2a9c0d1e";
  c.resolved_yaml = "units: US\nwing:\n  sweep: -45\n  chord: 3\n# ζ_s = 0\n";
  c.parameters = {{"wing.sweep", "-45"}, {"label", "base"}};
  auto& r = c.result;
  r.status = CaseStatus::Ok;
  r.units = UnitSystem::US;
  r.velocity = {60.0, 200.5, kMarkerVelocity, 1000.0};
  r.mach = {0.0537, 0.1795, 0.28829, 0.8953};
  r.mode_label = {"SP", "1B", "1T"};
  r.natural_frequency = {0.0, 12.3, 40.125};
  r.eigenvalue.resize(4, 3);
  r.damping.resize(4, 3);
  r.frequency.resize(4, 3);
  r.tracking_confidence.resize(4, 3);
  r.tracking_flagged.resize(4, 3);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) {
      const double sigma = -0.1 * (j + 1) + 0.05 * i, omega = (j == 0 ? 0.0 : 12.0 * j) + 0.25 * i;
      r.eigenvalue(i, j) = {sigma, omega};
      r.damping(i, j) = -sigma / std::hypot(sigma, omega) + 1.0 / 3.0 * 1e-3;
      r.frequency(i, j) = omega;
      r.tracking_confidence(i, j) = 1.0 - 0.01 * i * j;
      r.tracking_flagged(i, j) = (i == 2 && j == 1) ? 1 : 0;
    }
  r.eigenvalue(0, 0) = {-0.0, 5e-324};  // signed zero and a subnormal survive bit for bit
  r.crossings = {{"1B", CrossingKind::FlutterOnset, 60.0, 12.1, 0.0537, -0.0, true},
                 {"1B", CrossingKind::FlutterRecovery, 498.000123, 12.4, 0.446, 0.0, false},
                 {"1T", CrossingKind::DivergenceOnset, 543.21, 0.0, 0.4866, 0.0, false}};
  r.min_damping = {{"SP", 0.2, 1000.0, 0.0}, {"1B", -0.05, 200.5, 0.05}, {"1T", 0.01, 60.0, 0.0}};
  r.notes = {"airfoil table extrapolated (clamp) above M = 0.8",
             "SP split into two real roots at 250 ft/s"};
  return c;
}

ResultCase failed_case() {
  ResultCase c;
  c.index = 1;
  c.id = "sweep_0_half";
  c.key = "77aa01";
  c.resolved_yaml = "units: SI\nwing:\n  sweep: 0\n";
  c.parameters = {{"wing.sweep", "0.0"}, {"label", "half"}};
  c.result.status = CaseStatus::Failed;
  c.result.units = UnitSystem::SI;
  c.result.message = "eigen solve did not converge at V = 300 m/s";
  return c;  // every array empty
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void check_doubles(const std::vector<double>& a, const std::vector<double>& b, const char* what) {
  INFO(what);
  REQUIRE(a.size() == b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    INFO("element " << k << ": " << a[k] << " vs " << b[k]);
    CHECK(same_bits(a[k], b[k]));
  }
}

template <class M>
std::vector<double> flat(const M& m) {
  std::vector<double> v;
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) v.push_back(static_cast<double>(m(i, j)));
  return v;
}

std::vector<double> flat_complex(const Eigen::MatrixXcd& m) {
  std::vector<double> v;
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      v.push_back(m(i, j).real());
      v.push_back(m(i, j).imag());
    }
  return v;
}

template <class M>
void check_matrix(const M& a, const M& b, const char* what) {
  INFO(what);
  CHECK(a.rows() == b.rows());
  CHECK(a.cols() == b.cols());
}

}  // namespace

ResultFile synthetic_result_file() {
  ResultFile f;
  f.study_name = "synthetic";
  f.study_yaml =
      "study: synthetic\nbase: ../configs/baseline.yaml\nsweep:\n  zip: {wing.sweep: [-45, 0.0], "
      "label: [base, half]}\n";
  f.command_line = "ccflutter run studies/synthetic.yaml -o out.h5";
  f.created_utc = "2026-01-31T12:00:00Z";
  f.software_version = "0.1.0";
  f.git_commit = "0123456789abcdef0123456789abcdef01234567";
  f.complete = true;
  f.swept_keys = {"wing.sweep", "label"};
  f.cases = {ok_case(), failed_case()};
  f.study_cases = 2;
  return f;
}

double marker_velocity() { return kMarkerVelocity; }

void check_same_case(const ResultCase& a, const ResultCase& b) {
  INFO("case " << a.id);
  CHECK(a.index == b.index);
  CHECK(a.id == b.id);
  CHECK(a.key == b.key);
  CHECK(a.resolved_yaml == b.resolved_yaml);
  CHECK(a.parameters == b.parameters);
  const auto &ra = a.result, &rb = b.result;
  CHECK(ra.status == rb.status);
  CHECK(ra.message == rb.message);
  CHECK(ra.units == rb.units);
  check_doubles(ra.velocity, rb.velocity, "velocity");
  check_doubles(ra.mach, rb.mach, "mach");
  CHECK(ra.mode_label == rb.mode_label);
  check_doubles(ra.natural_frequency, rb.natural_frequency, "natural_frequency");
  check_matrix(ra.eigenvalue, rb.eigenvalue, "eigenvalue shape");
  check_doubles(flat_complex(ra.eigenvalue), flat_complex(rb.eigenvalue), "eigenvalue");
  check_matrix(ra.damping, rb.damping, "damping shape");
  check_doubles(flat(ra.damping), flat(rb.damping), "damping");
  check_matrix(ra.frequency, rb.frequency, "frequency shape");
  check_doubles(flat(ra.frequency), flat(rb.frequency), "frequency");
  check_matrix(ra.tracking_confidence, rb.tracking_confidence, "confidence shape");
  check_doubles(flat(ra.tracking_confidence), flat(rb.tracking_confidence), "tracking_confidence");
  check_matrix(ra.tracking_flagged, rb.tracking_flagged, "flagged shape");
  check_doubles(flat(ra.tracking_flagged), flat(rb.tracking_flagged), "tracking_flagged");
  REQUIRE(ra.crossings.size() == rb.crossings.size());
  for (std::size_t k = 0; k < ra.crossings.size(); ++k) {
    const auto &x = ra.crossings[k], &y = rb.crossings[k];
    INFO("crossing " << k);
    CHECK(x.mode == y.mode);
    CHECK(x.kind == y.kind);
    check_doubles({x.velocity, x.frequency, x.mach, x.damping_threshold},
                  {y.velocity, y.frequency, y.mach, y.damping_threshold}, "crossing values");
    CHECK(x.at_sweep_start == y.at_sweep_start);
  }
  REQUIRE(ra.min_damping.size() == rb.min_damping.size());
  for (std::size_t k = 0; k < ra.min_damping.size(); ++k) {
    const auto &x = ra.min_damping[k], &y = rb.min_damping[k];
    CHECK(x.mode == y.mode);
    check_doubles({x.damping, x.velocity, x.required_structural_damping},
                  {y.damping, y.velocity, y.required_structural_damping}, "min_damping values");
  }
  CHECK(ra.notes == rb.notes);
}

void check_same_file(const ResultFile& a, const ResultFile& b) {
  CHECK(a.study_name == b.study_name);
  CHECK(a.study_yaml == b.study_yaml);
  CHECK(a.command_line == b.command_line);
  CHECK(a.created_utc == b.created_utc);
  CHECK(a.software_version == b.software_version);
  CHECK(a.git_commit == b.git_commit);
  CHECK(a.complete == b.complete);
  CHECK(a.swept_keys == b.swept_keys);
  CHECK(a.study_cases == b.study_cases);
  REQUIRE(a.cases.size() == b.cases.size());
  for (std::size_t k = 0; k < a.cases.size(); ++k) check_same_case(a.cases[k], b.cases[k]);
}

}  // namespace ccflutter::io::testing
