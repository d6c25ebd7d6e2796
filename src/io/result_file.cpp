#include "ccflutter/io/result_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>

#include <fmt/format.h>

#include "ccflutter/core/version.hpp"
#include "ccflutter/io/checksum.hpp"
#include "ccflutter/io/files.hpp"
#include "ccflutter/io/hdf5.hpp"
#include "ccflutter/io/outcome_table.hpp"
#include "outcome_h5.hpp"

namespace ccflutter::io {

namespace {

using h5::Column;
using h5::Dataset;
using h5::Group;
using stability::CaseResult;

const char* const kStudyColumns[] = {"case_id", "case_key", "status", "outcomes"};

// ------------------------------------------------------------------ names and validation

// Group name of a case id: '/' separates HDF5 paths and "." is the group itself.
std::string group_name(const std::string& id) {
  if (id == ".") return "%2E";
  std::string out;
  for (char ch : id) {
    if (ch == '%')
      out += "%25";
    else if (ch == '/')
      out += "%2F";
    else
      out += ch;
  }
  return out;
}

void check_case(const ResultCase& c, const std::vector<std::string>* swept_keys) {
  if (c.id.empty()) throw Error(fmt::format("case {}: empty case id", c.index));
  if (!swept_keys) return;
  std::set<std::string> keys;
  for (const auto& p : c.parameters) keys.insert(p.first);
  const std::set<std::string> swept(swept_keys->begin(), swept_keys->end());
  if (keys != swept || keys.size() != c.parameters.size())
    throw Error(fmt::format("case {} '{}': its parameters are not the swept keys [{}]", c.index,
                            c.id, fmt::join(*swept_keys, ", ")));
}

// The YAML text of swept key `key` in case `c` (present: checked by check_case).
const std::string& parameter_text(const ResultCase& c, const std::string& key) {
  for (const auto& [k, text] : c.parameters)
    if (k == key) return text;
  throw Error(fmt::format("case '{}': no parameter '{}'", c.id, key));
}

void check_swept_keys(const std::vector<std::string>& keys) {
  std::set<std::string> seen;
  for (const auto& k : keys) {
    const bool reserved =
        std::find(std::begin(kStudyColumns), std::end(kStudyColumns), k) != std::end(kStudyColumns);
    if (k.empty() || k == "." || k.find('/') != std::string::npos || reserved ||
        !seen.insert(k).second)
      throw Error(
          fmt::format("swept key '{}' cannot name a dataset in /study (empty, repeated, "
                      "contains '/', or one of case_id, case_key, status, outcomes)",
                      k));
  }
}

// The cases in index order; ids and indices must not repeat.
std::vector<const ResultCase*> ordered_cases(const ResultFile& file) {
  check_swept_keys(file.swept_keys);
  std::vector<const ResultCase*> cases;
  std::set<std::string> ids;
  for (const auto& c : file.cases) {
    check_case(c, &file.swept_keys);
    if (!ids.insert(group_name(c.id)).second)
      throw Error(fmt::format("case id '{}' repeats", c.id));
    cases.push_back(&c);
  }
  std::stable_sort(cases.begin(), cases.end(),
                   [](const ResultCase* a, const ResultCase* b) { return a->index < b->index; });
  for (std::size_t k = 1; k < cases.size(); ++k)
    if (cases[k]->index == cases[k - 1]->index)
      throw Error(fmt::format("case index {} repeats ('{}' and '{}')", cases[k]->index,
                              cases[k - 1]->id, cases[k]->id));
  return cases;
}

// ------------------------------------------------------------------ matrices (row-major on disk)

template <class Matrix>
std::vector<hsize_t> shape_of(const Matrix& m) {
  return {static_cast<hsize_t>(m.rows()), static_cast<hsize_t>(m.cols())};
}

template <class Matrix>
std::vector<typename Matrix::Scalar> row_major(const Matrix& m) {
  std::vector<typename Matrix::Scalar> v;
  v.reserve(static_cast<std::size_t>(m.size()));
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) v.push_back(m(i, j));
  return v;
}

std::vector<std::int8_t> flags_row_major(const Eigen::MatrixXi& m, const std::string& id) {
  std::vector<std::int8_t> v;
  for (int x : row_major(m)) {
    if (x < -128 || x > 127)
      throw Error(fmt::format("case '{}': tracking_flagged value {} does not fit int8", id, x));
    v.push_back(static_cast<std::int8_t>(x));
  }
  return v;
}

template <class Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> from_row_major(const Dataset& d,
                                                                     std::vector<Scalar> v) {
  const auto s = d.shape();
  if (s.size() != 2) d.fail(fmt::format("expected 2 dimensions, found {}", s.size()));
  using RowMajor = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  return Eigen::Map<RowMajor>(v.data(), static_cast<Eigen::Index>(s[0]),
                              static_cast<Eigen::Index>(s[1]));
}

// ------------------------------------------------------------------ writing a case

void set_units(const Dataset& d, const std::string& units) { d.write_attribute("units", units); }

// How the roots were computed (stability::SolverCounts): case attributes solver_*.
using Count = int stability::SolverCounts::*;
const std::pair<const char*, Count> kSolverCounts[] = {
    {"solver_knots", &stability::SolverCounts::knots},
    {"solver_start_steps", &stability::SolverCounts::start_steps},
    {"solver_rejected_steps", &stability::SolverCounts::rejected_steps},
    {"solver_eigen_steps", &stability::SolverCounts::eigen_steps},
    {"solver_eigen_solves", &stability::SolverCounts::eigen_solves},
    {"solver_newton_solves", &stability::SolverCounts::newton_solves},
    {"solver_event_evaluations", &stability::SolverCounts::event_evaluations},
    {"solver_transitions", &stability::SolverCounts::transitions}};

void write_case_attributes(const Group& g, const ResultCase& c) {
  g.write_attribute("id", c.id);
  g.write_attribute("index", c.index);
  g.write_attribute("key", c.key);
  g.write_attribute("status", stability::to_string(c.result.status));
  g.write_attribute("message", c.result.message);
  g.write_attribute("units", to_string(c.result.units));
  g.write_attribute("software_version",
                    c.software_version.empty() ? software_version() : c.software_version);
  g.write_attribute("git_commit", c.git_commit.empty() ? git_commit() : c.git_commit);
  for (const auto& [name, count] : kSolverCounts) g.write_attribute(name, c.result.solver.*count);
}

// The curves against airspeed; velocity is the dimension scale of their first dimension.
void write_curves(const Group& g, const ResultCase& c) {
  const CaseResult& r = c.result;
  const std::string v_units = unit_names(r.units).velocity;
  Dataset velocity = g.write_doubles("velocity", r.velocity);
  set_units(velocity, v_units);
  Dataset mach = g.write_doubles("mach", r.mach);
  set_units(mach, "1");
  Dataset eigenvalue =
      g.write_complex("eigenvalue", row_major(r.eigenvalue), shape_of(r.eigenvalue));
  set_units(eigenvalue, "rad/s");
  Dataset damping = g.write_doubles("damping", row_major(r.damping), shape_of(r.damping));
  set_units(damping, "1");
  Dataset frequency = g.write_doubles("frequency", row_major(r.frequency), shape_of(r.frequency));
  set_units(frequency, "rad/s");
  Dataset confidence = g.write_doubles("tracking_confidence", row_major(r.tracking_confidence),
                                       shape_of(r.tracking_confidence));
  set_units(confidence, "1");
  Dataset flagged = g.write_int8s("tracking_flagged", flags_row_major(r.tracking_flagged, c.id),
                                  shape_of(r.tracking_flagged));
  set_units(flagged, "1");
  velocity.make_dimension_scale("velocity");
  std::vector<const Dataset*> along_v;
  for (const Dataset* d : {&mach, &eigenvalue, &damping, &frequency, &confidence, &flagged})
    if (d->shape().front() == r.velocity.size()) along_v.push_back(d);
  velocity.attach_as_scale(along_v, 0);
}

h5::Table crossings_table(const std::vector<stability::Crossing>& crossings) {
  std::vector<std::string> mode, kind;
  std::vector<double> velocity, frequency, mach, threshold;
  std::vector<std::int8_t> at_start;
  for (const auto& x : crossings) {
    mode.push_back(x.mode);
    kind.push_back(stability::to_string(x.kind));
    velocity.push_back(x.velocity);
    frequency.push_back(x.frequency);
    mach.push_back(x.mach);
    threshold.push_back(x.damping_threshold);
    at_start.push_back(x.at_sweep_start ? 1 : 0);
  }
  return {Column::of_strings("mode", mode),
          Column::of_strings("kind", kind),
          Column::of_doubles("velocity", velocity),
          Column::of_doubles("frequency", frequency),
          Column::of_doubles("mach", mach),
          Column::of_doubles("damping_threshold", threshold),
          Column::of_int8s("at_sweep_start", at_start)};
}

h5::Table min_damping_table(const std::vector<stability::MinDamping>& rows) {
  std::vector<std::string> mode;
  std::vector<double> damping, velocity, required;
  for (const auto& m : rows) {
    mode.push_back(m.mode);
    damping.push_back(m.damping);
    velocity.push_back(m.velocity);
    required.push_back(m.required_structural_damping);
  }
  return {Column::of_strings("mode", mode), Column::of_doubles("damping", damping),
          Column::of_doubles("velocity", velocity),
          Column::of_doubles("required_structural_damping", required)};
}


/// analysis.sensitivities (SENSITIVITIES.md): one row per event quantity and parameter.
h5::Table sensitivities_table(const std::vector<stability::Sensitivity>& rows,
                              const std::string& velocity_units) {
  std::vector<std::string> parameter, quantity, mode, status, parameter_units, y_units, d_units;
  std::vector<double> value, normalised, theta, step, at, y;
  for (const auto& x : rows) {
    parameter.push_back(x.parameter);
    quantity.push_back(x.quantity);
    mode.push_back(x.mode);
    value.push_back(x.derivative);
    normalised.push_back(x.normalised);
    status.push_back(x.status);
    parameter_units.push_back(x.parameter_units);
    theta.push_back(x.parameter_value);
    step.push_back(x.step);
    at.push_back(x.event_velocity);
    y.push_back(x.quantity_value);
    y_units.push_back(stability::sensitivity_quantity_units(x.quantity, velocity_units));
    d_units.push_back(y_units.back() + " per " +
                      (x.parameter_units.empty() ? "config unit" : x.parameter_units));
  }
  return {Column::of_strings("parameter", parameter),
          Column::of_strings("quantity", quantity),
          Column::of_strings("mode", mode),
          Column::of_doubles("value", value),
          Column::of_doubles("normalised", normalised),
          Column::of_strings("status", status),
          Column::of_doubles("parameter_value", theta),
          Column::of_strings("parameter_units", parameter_units),
          Column::of_doubles("step", step),
          Column::of_doubles("event_velocity", at),
          Column::of_doubles("quantity_value", y),
          Column::of_strings("quantity_units", y_units),
          Column::of_strings("value_units", d_units)};
}

void write_modes_and_tables(const Group& g, const CaseResult& r) {
  const std::string v_units = unit_names(r.units).velocity;
  set_units(g.write_strings("mode_label", r.mode_label), "");
  set_units(g.write_doubles("natural_frequency", r.natural_frequency), "rad/s");
  set_units(
      g.write_table("crossings", crossings_table(r.crossings)),
      fmt::format("velocity [{}], frequency [rad/s], mach [1], damping_threshold [1]", v_units));
  set_units(g.write_table("min_damping", min_damping_table(r.min_damping)),
            fmt::format("damping [1], velocity [{}], required_structural_damping [1]", v_units));
  set_units(g.write_strings("notes", r.notes), "");
  if (!r.sensitivities.empty())
    set_units(g.write_table("sensitivities", sensitivities_table(r.sensitivities, v_units)),
              fmt::format("value [value_units: quantity_units per parameter_units], normalised "
                          "[1: parameter_value / quantity_value * value], parameter_value and step "
                          "[parameter_units], event_velocity [{}], quantity_value [quantity_units]",
                          v_units));
}

// ------------------------------------------------------------------ the mode at each crossing

// /cases/<id>/crossing_modes/<crossing>/ (DESIGN.md section 5): the complex datasets are the
// data (read back bit for bit); amplitudes, phases and participation are written for readers.
double phase_deg(std::complex<double> x) { return std::arg(x) * 180.0 / M_PI; }

std::vector<std::complex<double>> entries(const Eigen::VectorXcd& v) {
  return {v.data(), v.data() + v.size()};
}

void write_amplitude_phase(const Group& g, const std::string& name, const Eigen::VectorXcd& v,
                           const std::string& units) {
  std::vector<double> amplitude, phase;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    amplitude.push_back(std::abs(v(i)));
    phase.push_back(phase_deg(v(i)));
  }
  set_units(g.write_doubles(name + "_amplitude", amplitude), units);
  set_units(g.write_doubles(name + "_phase", phase), "deg");
}

void write_crossing_mode(const Group& parent, const stability::CrossingMode& m, UnitSystem units) {
  Group g = parent.create_group(fmt::format("{}", m.crossing));
  g.write_attribute("crossing", m.crossing);
  g.write_attribute("mode", m.mode);
  g.write_attribute("kind", stability::to_string(m.kind));
  g.write_attribute("velocity", m.velocity);
  g.write_attribute("eigenvalue_real", m.eigenvalue.real());
  g.write_attribute("eigenvalue_imag", m.eigenvalue.imag());
  g.write_attribute("residual", m.residual);
  g.write_attribute("semichord", m.semichord);
  g.write_attribute("rigid_body_known", m.rigid_body_known ? 1 : 0);
  if (!m.rigid_body_known)
    g.write_attribute("rigid_body_note",
                      "a free aircraft's root at p = 0: its rigid-body part is a steady plunge and "
                      "pitch drift, not a displacement; the shape and participation are of the "
                      "elastic deformation (the retained elastic modes) only");
  g.write_attribute("normalisation",
                    "q(s, t) = Re(x(s) exp(p t)); bending = w / semichord, twist = phi [rad]; "
                    "the largest of |bending| and |twist| over the nodes is 1 at phase 0");
  set_units(g.write_doubles("station", m.station), unit_names(units).length);
  set_units(g.write_complex("bending", entries(m.bending)), "1");
  set_units(g.write_complex("twist", entries(m.twist)), "rad");
  write_amplitude_phase(g, "bending", m.bending, "1");
  write_amplitude_phase(g, "twist", m.twist, "rad");
  set_units(g.write_strings("coordinate", m.coordinate), "");
  set_units(g.write_complex("modal", entries(m.modal)), "1");
  std::vector<double> share, amplitude, phase;
  for (Eigen::Index i = 0; i < m.modal.size(); ++i) {
    share.push_back(m.participation(static_cast<int>(i)));
    amplitude.push_back(std::abs(m.modal(i)));
    phase.push_back(phase_deg(m.modal(i)));
  }
  set_units(g.write_table("participation",
                          {Column::of_strings("mode", m.coordinate),
                           Column::of_doubles("participation", share),
                           Column::of_doubles("amplitude", amplitude),
                           Column::of_doubles("phase", phase)}),
            "participation [1], amplitude [1], phase [deg]");
  if (!m.coordinate.empty() && m.coordinate.front() == "PL") {  // an aircraft: the fuselage
    set_units(g.write_complex("fuselage", {m.plunge, m.pitch}), "w0 / semichord [1], theta0 [rad]");
    g.write_attribute("fuselage_plunge_amplitude", std::abs(m.plunge));
    g.write_attribute("fuselage_plunge_phase", phase_deg(m.plunge));
    g.write_attribute("fuselage_pitch_amplitude", std::abs(m.pitch));
    g.write_attribute("fuselage_pitch_phase", phase_deg(m.pitch));
  }
}

void write_crossing_modes(const Group& g, const CaseResult& r) {
  if (r.crossing_modes.empty()) return;
  Group modes = g.create_group("crossing_modes");
  for (const auto& m : r.crossing_modes) write_crossing_mode(modes, m, r.units);
}

// Written only when known (result files; cache entries leave them to the study).
void write_conditions(const Group& g, const CaseConditions& k) {
  const std::pair<const char*, double> values[] = {{"density", k.density},
                                                   {"speed_of_sound", k.speed_of_sound},
                                                   {"structural_damping", k.structural_damping}};
  for (const auto& [name, x] : values)
    if (std::isfinite(x)) g.write_attribute(name, x);
}

void read_conditions(const Group& g, CaseConditions& k) {
  const std::pair<const char*, double*> values[] = {{"density", &k.density},
                                                    {"speed_of_sound", &k.speed_of_sound},
                                                    {"structural_damping", &k.structural_damping}};
  for (const auto& [name, x] : values)
    if (g.has_attribute(name)) *x = g.read_double_attribute(name);
}

void write_case_group(const Group& cases, const ResultCase& c) {
  Group g = cases.create_group(group_name(c.id));
  write_case_attributes(g, c);
  write_conditions(g, c.conditions);
  set_units(g.write_string("config_yaml", c.resolved_yaml), "");
  write_curves(g, c);
  write_modes_and_tables(g, c.result);
  write_crossing_modes(g, c.result);
}

// ------------------------------------------------------------------ reading a case

std::vector<double> read_vector(const Group& g, const std::string& name) {
  Dataset d = g.open_dataset(name);
  if (d.shape().size() != 1) d.fail("expected one dimension");
  return d.read_doubles();
}

const Column& column(const Dataset& d, const h5::Table& t, const std::string& name,
                     Column::Kind kind) {
  for (const auto& c : t)
    if (c.name == name) {
      if (c.kind != kind) d.fail("member '" + name + "' has the wrong type");
      return c;
    }
  d.fail("missing member '" + name + "'");
}

std::vector<stability::Crossing> read_crossings(const Group& g) {
  Dataset d = g.open_dataset("crossings");
  const h5::Table t = d.read_table();
  using K = Column::Kind;
  const auto& mode = column(d, t, "mode", K::String).strings;
  const auto& kind = column(d, t, "kind", K::String).strings;
  const auto& velocity = column(d, t, "velocity", K::Double).doubles;
  const auto& frequency = column(d, t, "frequency", K::Double).doubles;
  const auto& mach = column(d, t, "mach", K::Double).doubles;
  const auto& threshold = column(d, t, "damping_threshold", K::Double).doubles;
  const auto& at_start = column(d, t, "at_sweep_start", K::Int8).int8s;
  std::vector<stability::Crossing> out;
  for (std::size_t k = 0; k < mode.size(); ++k)
    out.push_back({mode[k], stability::crossing_kind_from_string(kind[k]), velocity[k],
                   frequency[k], mach[k], threshold[k], at_start[k] != 0});
  return out;
}

std::vector<stability::MinDamping> read_min_damping(const Group& g) {
  Dataset d = g.open_dataset("min_damping");
  const h5::Table t = d.read_table();
  using K = Column::Kind;
  const auto& mode = column(d, t, "mode", K::String).strings;
  const auto& damping = column(d, t, "damping", K::Double).doubles;
  const auto& velocity = column(d, t, "velocity", K::Double).doubles;
  const auto& required = column(d, t, "required_structural_damping", K::Double).doubles;
  std::vector<stability::MinDamping> out;
  for (std::size_t k = 0; k < mode.size(); ++k)
    out.push_back({mode[k], damping[k], velocity[k], required[k]});
  return out;
}

Eigen::VectorXcd read_complex_vector(const Group& g, const std::string& name) {
  Dataset d = g.open_dataset(name);
  if (d.shape().size() != 1) d.fail("expected one dimension");
  const auto v = d.read_complex();
  return Eigen::Map<const Eigen::VectorXcd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

stability::CrossingMode read_crossing_mode(const Group& g) {
  stability::CrossingMode m;
  m.crossing = static_cast<int>(g.read_int_attribute("crossing"));
  m.mode = g.read_string_attribute("mode");
  try {
    m.kind = stability::crossing_kind_from_string(g.read_string_attribute("kind"));
  } catch (const Error& e) {
    g.fail(e.what());
  }
  m.velocity = g.read_double_attribute("velocity");
  m.eigenvalue = {g.read_double_attribute("eigenvalue_real"), g.read_double_attribute("eigenvalue_imag")};
  m.residual = g.read_double_attribute("residual");
  m.semichord = g.read_double_attribute("semichord");
  m.rigid_body_known = g.read_int_attribute("rigid_body_known") != 0;
  m.station = read_vector(g, "station");
  m.bending = read_complex_vector(g, "bending");
  m.twist = read_complex_vector(g, "twist");
  m.coordinate = g.open_dataset("coordinate").read_strings();
  m.modal = read_complex_vector(g, "modal");
  if (m.bending.size() != static_cast<Eigen::Index>(m.station.size()) ||
      m.twist.size() != m.bending.size() ||
      m.modal.size() != static_cast<Eigen::Index>(m.coordinate.size()))
    g.fail("station, bending, twist (and modal, coordinate) differ in length");
  if (g.contains("fuselage")) {
    const Eigen::VectorXcd f = read_complex_vector(g, "fuselage");
    if (f.size() != 2) g.fail("fuselage: expected 2 entries (plunge, pitch)");
    m.plunge = f(0);
    m.pitch = f(1);
  }
  return m;
}

std::vector<stability::CrossingMode> read_crossing_modes(const Group& g) {
  std::vector<stability::CrossingMode> out;
  if (!g.contains("crossing_modes")) return out;  // no crossings, or a file from before them
  Group modes = g.open_group("crossing_modes");
  for (const auto& name : modes.member_names()) out.push_back(read_crossing_mode(modes.open_group(name)));
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.crossing < b.crossing; });
  return out;
}

std::vector<stability::Sensitivity> read_sensitivities(const Group& g) {
  if (!g.contains("sensitivities")) return {};  // not asked for (or a file from before them)
  Dataset d = g.open_dataset("sensitivities");
  const h5::Table t = d.read_table();
  using K = Column::Kind;
  const auto& parameter = column(d, t, "parameter", K::String).strings;
  const auto& quantity = column(d, t, "quantity", K::String).strings;
  const auto& mode = column(d, t, "mode", K::String).strings;
  const auto& value = column(d, t, "value", K::Double).doubles;
  const auto& normalised = column(d, t, "normalised", K::Double).doubles;
  const auto& status = column(d, t, "status", K::String).strings;
  const auto& theta = column(d, t, "parameter_value", K::Double).doubles;
  const auto& units = column(d, t, "parameter_units", K::String).strings;
  const auto& step = column(d, t, "step", K::Double).doubles;
  const auto& at = column(d, t, "event_velocity", K::Double).doubles;
  const auto& y = column(d, t, "quantity_value", K::Double).doubles;
  std::vector<stability::Sensitivity> out;
  for (std::size_t k = 0; k < parameter.size(); ++k)
    out.push_back({parameter[k], units[k], theta[k], step[k], quantity[k], mode[k], at[k], y[k],
                   value[k], normalised[k], status[k]});
  return out;
}

void read_case_attributes(const Group& g, ResultCase& c) {
  CaseResult& r = c.result;
  c.id = g.read_string_attribute("id");
  c.index = static_cast<int>(g.read_int_attribute("index"));
  c.key = g.read_string_attribute("key");
  const std::string status = g.read_string_attribute("status");
  if (status != "ok" && status != "failed") g.fail("unknown status '" + status + "'");
  r.status = status == "ok" ? stability::CaseStatus::Ok : stability::CaseStatus::Failed;
  r.message = g.read_string_attribute("message");
  const std::string units = g.read_string_attribute("units");
  if (units != "US" && units != "SI") g.fail("unknown units '" + units + "'");
  r.units = units == "US" ? UnitSystem::US : UnitSystem::SI;
  // Per-case provenance (files written before it have none: the caller fills in the root's).
  if (g.has_attribute("software_version")) c.software_version = g.read_string_attribute("software_version");
  if (g.has_attribute("git_commit")) c.git_commit = g.read_string_attribute("git_commit");
  for (const auto& [name, count] : kSolverCounts)  // files before the counts have none
    if (g.has_attribute(name)) r.solver.*count = static_cast<int>(g.read_int_attribute(name));
}

ResultCase read_case_group(const Group& g) {
  ResultCase c;
  read_case_attributes(g, c);
  read_conditions(g, c.conditions);
  CaseResult& r = c.result;
  c.resolved_yaml = g.open_dataset("config_yaml").read_string();
  r.velocity = read_vector(g, "velocity");
  r.mach = read_vector(g, "mach");
  Dataset eigenvalue = g.open_dataset("eigenvalue");
  r.eigenvalue = from_row_major(eigenvalue, eigenvalue.read_complex());
  const std::pair<const char*, Eigen::MatrixXd*> real_matrices[] = {
      {"damping", &r.damping},
      {"frequency", &r.frequency},
      {"tracking_confidence", &r.tracking_confidence}};
  for (const auto& [name, m] : real_matrices) {
    Dataset d = g.open_dataset(name);
    *m = from_row_major(d, d.read_doubles());
  }
  Dataset flagged = g.open_dataset("tracking_flagged");
  r.tracking_flagged = from_row_major(flagged, flagged.read_ints());
  r.mode_label = g.open_dataset("mode_label").read_strings();
  r.natural_frequency = read_vector(g, "natural_frequency");
  r.crossings = read_crossings(g);
  r.min_damping = read_min_damping(g);
  r.notes = g.open_dataset("notes").read_strings();
  r.crossing_modes = read_crossing_modes(g);
  r.sensitivities = read_sensitivities(g);
  return c;
}

// ------------------------------------------------------------------ /study and the root

void write_parameter(const Group& study, const std::string& key,
                     const std::vector<std::string>& texts) {
  std::vector<double> numbers;
  for (const auto& t : texts)
    if (auto x = plain_number(t)) numbers.push_back(*x);
  if (numbers.size() == texts.size()) {
    Dataset d = study.write_doubles(key, numbers);
    d.write_attribute("yaml_text", texts);  // "45" and "45.0" are one double
    set_units(d, "config");
  } else {
    set_units(study.write_strings(key, texts), "config");
  }
}

void write_study(const h5::File& f, const ResultFile& rf,
                 const std::vector<const ResultCase*>& cases) {
  Group study = f.create_group("study");
  study.write_attribute("swept_keys", rf.swept_keys);
  std::vector<std::string> ids, keys, status;
  for (const auto* c : cases) {
    ids.push_back(c->id);
    keys.push_back(c->key);
    status.push_back(stability::to_string(c->result.status));
  }
  set_units(study.write_strings("case_id", ids), "");
  set_units(study.write_strings("case_key", keys), "");
  set_units(study.write_strings("status", status), "");
  for (std::size_t k = 0; k < rf.swept_keys.size(); ++k) {
    std::vector<std::string> texts;
    for (const auto* c : cases) texts.push_back(parameter_text(*c, rf.swept_keys[k]));
    write_parameter(study, rf.swept_keys[k], texts);
  }
  auto tables = outcome_tables(rf);  // docs/OUTCOMES.md: computed from the cases, never stored apart
  tables.insert(tables.end(), rf.design_tables.begin(), rf.design_tables.end());
  write_outcome_group(study, tables);
}

std::vector<std::string> read_parameter(const Group& study, const std::string& key, std::size_t n) {
  Dataset d = study.open_dataset(key);
  auto texts =
      d.has_attribute("yaml_text") ? d.read_strings_attribute("yaml_text") : d.read_strings();
  if (texts.size() != n) d.fail(fmt::format("{} values for {} cases", texts.size(), n));
  return texts;
}

void write_provenance(const h5::Object& root, const ResultFile& rf,
                      const std::vector<const ResultCase*>& cases) {
  const auto failed = std::count_if(cases.begin(), cases.end(), [](const ResultCase* c) {
    return c->result.status == stability::CaseStatus::Failed;
  });
  root.write_attribute("schema", kResultSchema);
  root.write_attribute("schema_version", kSchemaVersion);
  root.write_attribute("software_version",
                       rf.software_version.empty() ? software_version() : rf.software_version);
  root.write_attribute("git_commit", rf.git_commit.empty() ? git_commit() : rf.git_commit);
  root.write_attribute("created_utc", rf.created_utc.empty() ? utc_now() : rf.created_utc);
  root.write_attribute("command_line", rf.command_line);
  root.write_attribute("n_cases", static_cast<int>(cases.size()));
  root.write_attribute("n_failed", static_cast<int>(failed));
  root.write_attribute("complete", rf.complete ? 1 : 0);
  root.write_attribute("study_name", rf.study_name);
  root.write_attribute("study_cases", rf.study_cases);  // 0: not known to the writer
  if (!rf.study_key.empty()) root.write_attribute("study_key", rf.study_key);
}

// schema must be `expected`, schema_version 1.x.
void check_schema(const h5::File& f, const char* expected) {
  if (!f.has_attribute("schema"))
    throw ResultFileError(
        fmt::format("{}: not a ccflutter file (no 'schema' attribute)", f.file_name()));
  const std::string schema = f.read_string_attribute("schema");
  if (schema != expected)
    throw ResultFileError(fmt::format("{}: schema '{}', expected '{}'{}", f.file_name(), schema,
                                      expected,
                                      schema == kCaseEntrySchema ? " (a run-cache case entry)"
                                      : schema == kResultSchema  ? " (a study result file)"
                                                                 : ""));
  const std::string version =
      f.has_attribute("schema_version") ? f.read_string_attribute("schema_version") : "";
  if (version.rfind("1.", 0) != 0)
    throw ResultFileError(
        fmt::format("{}: schema_version '{}' is not supported (this build reads 1.x, writes {})",
                    f.file_name(), version, kSchemaVersion));
}

void read_root(const h5::File& f, ResultFile& rf) {
  rf.software_version = f.read_string_attribute("software_version");
  rf.git_commit = f.read_string_attribute("git_commit");
  rf.created_utc = f.read_string_attribute("created_utc");
  rf.command_line = f.read_string_attribute("command_line");
  rf.complete = f.read_int_attribute("complete") != 0;
  if (f.has_attribute("study_name")) rf.study_name = f.read_string_attribute("study_name");
  if (f.has_attribute("study_key")) rf.study_key = f.read_string_attribute("study_key");
  rf.study_yaml = f.open_group("provenance").open_dataset("study_yaml").read_string();
}

void read_cases(const h5::File& f, ResultFile& rf) {
  Group study = f.open_group("study");
  rf.swept_keys = study.read_strings_attribute("swept_keys");
  const auto ids = study.open_dataset("case_id").read_strings();
  const auto n_cases = static_cast<std::size_t>(f.read_int_attribute("n_cases"));
  if (ids.size() != n_cases)
    study.fail(fmt::format("{} case ids, but n_cases = {}", ids.size(), n_cases));
  std::vector<std::vector<std::string>> values;
  for (const auto& key : rf.swept_keys) values.push_back(read_parameter(study, key, ids.size()));
  Group cases = f.open_group("cases");
  for (std::size_t i = 0; i < ids.size(); ++i) {
    ResultCase c = read_case_group(cases.open_group(group_name(ids[i])));
    if (c.id != ids[i]) cases.fail(fmt::format("case '{}' has id attribute '{}'", ids[i], c.id));
    for (std::size_t k = 0; k < rf.swept_keys.size(); ++k)
      c.parameters.emplace_back(rf.swept_keys[k], values[k][i]);
    if (c.software_version.empty()) c.software_version = rf.software_version;
    if (c.git_commit.empty()) c.git_commit = rf.git_commit;
    rf.cases.push_back(std::move(c));
  }
  rf.study_cases =
      f.has_attribute("study_cases") ? static_cast<int>(f.read_int_attribute("study_cases")) : 0;
  if (study.contains("outcomes"))
    for (auto& t : read_outcome_group(study.open_group("outcomes")))
      if (!is_computed_table(t.name)) rf.design_tables.push_back(std::move(t));
}

// ------------------------------------------------------------------ the seal

// Every file written here starts with a 512-byte HDF5 user block holding the SHA-256 of the rest
// of the file and the file's size:
//   "ccflutter-sha256:<64 hex>\nsize:<bytes>\n", NUL-padded
// It is checked before HDF5 parses the file: libhdf5 1.10 can crash on some damage (a flipped
// length of a variable-length string makes H5HG_read copy far past its buffer), so a damaged or
// truncated cache entry or result file of ours must never reach its parser; and the size is
// checked before anything is read (a damaged 3 GB entry is refused at once, not read). Files
// sealed before the size was recorded, and result files without a seal (written before it, or
// by other programs), are still read; a case entry must be sealed.
constexpr std::size_t kUserBlock = 512;
constexpr std::string_view kSealTag = "ccflutter-sha256:";
constexpr std::string_view kSizeTag = "size:";
// Files up to this size are read into memory once, checked there and parsed from there (no
// second read, nothing can change in between); larger ones are hashed in blocks and parsed
// from the disk.
constexpr std::uint64_t kMaxInMemory = std::uint64_t{256} << 20;

// Seal `file`: kUserBlock zero bytes, then an HDF5 image made with a user block of that size
// (H5Fget_file_image gives the bytes from the superblock on). The seal is written into that block.
void seal_in_place(std::string& file) {
  const std::string seal =
      fmt::format("{}{}\n{}{}\n", kSealTag,
                  sha256_hex(std::string_view(file).substr(kUserBlock)), kSizeTag, file.size());
  if (file.size() < kUserBlock || seal.size() > kUserBlock)
    throw Error("internal: no room for the seal");
  file.replace(0, seal.size(), seal);
}

struct Seal {
  std::string digest;                 ///< 64 hex characters
  std::optional<std::uint64_t> size;  ///< absent in the first sealed files
};

// The seal in a user block, if it has one.
std::optional<Seal> parse_seal(std::string_view block) {
  if (block.size() < kSealTag.size() + 64 || block.substr(0, kSealTag.size()) != kSealTag)
    return std::nullopt;
  Seal s{std::string(block.substr(kSealTag.size(), 64)), std::nullopt};
  std::string_view rest = block.substr(kSealTag.size() + 64);
  if (rest.size() > 1 + kSizeTag.size() && rest[0] == '\n' &&
      rest.substr(1, kSizeTag.size()) == kSizeTag) {
    rest = rest.substr(1 + kSizeTag.size());
    const auto end = rest.find('\n');
    const std::string digits(rest.substr(0, end));
    if (!digits.empty() && digits.size() <= 19 &&
        digits.find_first_not_of("0123456789") == std::string::npos)
      s.size = std::stoull(digits);
  }
  return s;
}

[[noreturn]] void damaged(const std::string& path, const std::string& what) {
  throw ResultFileError(fmt::format("{}: corrupted or truncated file: {}", path, what));
}

// SHA-256 of bytes [from, size) of `f`, read in blocks (bounded memory for any size).
std::string digest_from(const ReadableFile& f, std::uint64_t from) {
  Sha256 h;
  std::vector<char> block(std::size_t{1} << 20);
  for (std::uint64_t at = from; at < f.size();) {
    const auto n = static_cast<std::size_t>(std::min<std::uint64_t>(block.size(), f.size() - at));
    f.read_at(at, block.data(), n);
    h.update(block.data(), n);
    at += n;
  }
  return h.hex();
}

// Open `path` for reading after its checks: the file's type, then the seal's size (before
// reading anything else), then its digest. A sealed file of up to kMaxInMemory bytes is read
// once and parsed from memory. `seal_required`: an unsealed file is refused (case entries).
h5::File open_checked(const std::string& path, bool seal_required) {
  std::error_code ec;
  const auto type = std::filesystem::status(path, ec).type();
  if (type == std::filesystem::file_type::not_found)
    throw ResultFileError(fmt::format("{}: no such file", path));
  if (type == std::filesystem::file_type::directory)
    throw ResultFileError(fmt::format("{}: is a directory", path));
  const ReadableFile f(path);  // a FIFO or device is refused here, without blocking
  std::string head(static_cast<std::size_t>(std::min<std::uint64_t>(f.size(), kUserBlock)), '\0');
  f.read_at(0, head.data(), head.size());
  const auto seal = parse_seal(head);
  if (!seal) {
    if (seal_required)
      throw ResultFileError(fmt::format(
          "{}: not a sealed ccflutter file (no checksum block; written by another program or an "
          "older ccflutter)",
          path));
    return h5::File::open(path);
  }
  if (f.size() < kUserBlock) damaged(path, "shorter than its user block");
  if (seal->size && *seal->size != f.size())
    damaged(path, fmt::format("{} bytes, its seal says {}", f.size(), *seal->size));
  std::string bytes;
  std::string actual;
  if (f.size() <= kMaxInMemory) {
    bytes = f.read_all(kMaxInMemory);
    actual = sha256_hex(std::string_view(bytes).substr(kUserBlock));
  } else {
    actual = digest_from(f, kUserBlock);
  }
  if (actual != seal->digest)
    damaged(path, fmt::format("checksum sha256:{} sealed, content has sha256:{}", seal->digest, actual));
  return bytes.empty() ? h5::File::open(path) : h5::File::open_image(path, bytes);
}

// Build the file in memory through `body`, seal it, and write it atomically (temporary in the
// same folder, fsync, rename): a crash never leaves a truncated file under the final name, and
// every write error (a full disk) is an IoError naming the file, never a crash in libhdf5.
std::string sealed_image(const std::string& path, const std::function<void(const h5::File&)>& body,
                         std::size_t expected_bytes) {
  std::string file;
  {
    h5::File f = h5::File::create_in_memory(path, kUserBlock,
                                            std::max<std::size_t>(expected_bytes / 8, 1 << 16));
    body(f);
    file = f.close_to_image(kUserBlock);
  }
  seal_in_place(file);
  return file;
}

void atomic_write(const std::string& path, const std::function<void(const h5::File&)>& body,
                  std::size_t expected_bytes, Durability durability) {
  write_file_atomically(path, sealed_image(path, body, expected_bytes), durability);
}

// Run a reader; any failure becomes a ResultFileError carrying the full message.
template <class F>
auto reading(const std::string& path, F&& f) {
  try {
    return f();
  } catch (const ResultFileError&) {
    throw;
  } catch (const std::exception& e) {
    const std::string text = describe(e);
    throw ResultFileError(text.rfind(path, 0) == 0 ? text : path + ": " + text);
  }
}

}  // namespace

std::string result_file_image(const std::string& path, const ResultFile& file) {
  const auto cases = ordered_cases(file);
  std::size_t expected = 1 << 16;  // memory grows by an eighth of this at a time
  for (const auto* c : cases)
    expected += 8 * static_cast<std::size_t>(c->result.damping.size()) * 6 + 4096;
  return sealed_image(path, [&](const h5::File& f) {
    write_provenance(f, file, cases);
    set_units(f.create_group("provenance").write_string("study_yaml", file.study_yaml), "");
    write_study(f, file, cases);
    Group group = f.create_group("cases");
    for (const auto* c : cases) write_case_group(group, *c);
  }, expected);
}

void write_result_file(const std::string& path, const ResultFile& file) {
  write_file_atomically(path, result_file_image(path, file), Durability::Durable);
}

FileBytes reuse_result_file(const std::string& path, const std::string& command_line,
                                  const StoredCasesCheck& holds) {
  return reading(path, [&] {
    // The checks of open_checked before HDF5 sees a byte: type, seal, size, digest.
    std::error_code ec;
    if (std::filesystem::status(path, ec).type() != std::filesystem::file_type::regular)
      throw ResultFileError(fmt::format("{}: not a regular file", path));
    const ReadableFile in(path);
    std::string head(static_cast<std::size_t>(std::min<std::uint64_t>(in.size(), kUserBlock)), '\0');
    in.read_at(0, head.data(), head.size());
    const auto seal = parse_seal(head);
    if (!seal || !seal->size) throw ResultFileError(fmt::format("{}: not a sealed ccflutter file", path));
    if (*seal->size != in.size() || in.size() <= kUserBlock)
      damaged(path, fmt::format("{} bytes, its seal says {}", in.size(), *seal->size));
    if (in.size() > kMaxInMemory)
      throw ResultFileError(fmt::format("{}: larger than {} bytes", path, kMaxInMemory));
    h5::ImageBuffer image(static_cast<std::size_t>(in.size()));
    in.read_at(0, image.data(), image.size());
    const std::string actual =
        sha256_hex(std::string_view(image.data() + kUserBlock, image.size() - kUserBlock));
    if (actual != seal->digest)
      damaged(path, fmt::format("checksum sha256:{} sealed, content has sha256:{}", seal->digest, actual));
    {
      h5::File f = h5::File::open_in_place(path, image);
      check_schema(f, kResultSchema);
      Group study = f.open_group("study");
      const auto ids = study.open_dataset("case_id").read_strings();
      const auto keys = study.open_dataset("case_key").read_strings();
      const std::string study_key = f.has_attribute("study_key") ? f.read_string_attribute("study_key") : "";
      if (!holds(ids, keys, study_key, f.read_int_attribute("complete") != 0))
        throw ResultFileError(path + ": holds other cases than this run's");
      f.write_attribute("created_utc", utc_now());
      f.write_attribute("command_line", command_line);
      f.close_in_place(image);
    }
    if (image.size() <= kUserBlock) damaged(path, "shorter than its user block");
    const std::string new_seal =
        fmt::format("{}{}\n{}{}\n", kSealTag,
                    sha256_hex(std::string_view(image.data() + kUserBlock, image.size() - kUserBlock)),
                    kSizeTag, image.size());
    std::memset(image.data(), 0, kUserBlock);
    std::memcpy(image.data(), new_seal.data(), new_seal.size());
    FileBytes bytes;
    bytes.size = image.size();
    bytes.data.reset(image.release());
    return bytes;
  });
}

ResultFile read_result_file(const std::string& path) {
  return reading(path, [&] {
    h5::File f = open_checked(path, false);
    check_schema(f, kResultSchema);
    ResultFile rf;
    read_root(f, rf);
    read_cases(f, rf);
    return rf;
  });
}

void write_case_entry(const std::string& path, const ResultCase& c) {
  check_case(c, nullptr);
  const std::string checksum = "sha256:" + case_checksum(c);
  atomic_write(path, [&](const h5::File& f) {
    f.write_attribute("schema", kCaseEntrySchema);
    f.write_attribute("schema_version", kSchemaVersion);
    f.write_attribute("software_version", software_version());
    f.write_attribute("git_commit", git_commit());
    f.write_attribute("checksum", checksum);
    std::vector<std::string> keys, values;
    for (const auto& [k, v] : c.parameters) {
      keys.push_back(k);
      values.push_back(v);
    }
    Group p = f.create_group("parameters");
    set_units(p.write_strings("keys", keys), "");
    set_units(p.write_strings("values", values), "");
    write_case_group(f.create_group("cases"), c);
  }, 8 * static_cast<std::size_t>(c.result.damping.size()) * 6 + 8192, Durability::Sealed);
}

ResultCase read_case_entry(const std::string& path) {
  return reading(path, [&] {
    h5::File f = open_checked(path, true);
    check_schema(f, kCaseEntrySchema);
    Group p = f.open_group("parameters");
    const auto keys = p.open_dataset("keys").read_strings();
    const auto values = p.open_dataset("values").read_strings();
    if (keys.size() != values.size()) p.fail("keys and values differ in length");
    Group cases = f.open_group("cases");
    const auto names = cases.member_names();
    if (names.size() != 1) cases.fail(fmt::format("expected one case, found {}", names.size()));
    ResultCase c = read_case_group(cases.open_group(names.front()));
    for (std::size_t k = 0; k < keys.size(); ++k) c.parameters.emplace_back(keys[k], values[k]);
    if (c.software_version.empty()) c.software_version = f.read_string_attribute("software_version");
    if (c.git_commit.empty()) c.git_commit = f.read_string_attribute("git_commit");
    const std::string stored = f.read_string_attribute("checksum");
    const std::string actual = "sha256:" + case_checksum(c);
    if (stored != actual)
      throw ResultFileError(fmt::format(
          "{}: corrupted case entry: checksum {} stored, content has {}", path, stored, actual));
    return c;
  });
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

}  // namespace ccflutter::io
