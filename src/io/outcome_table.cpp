#include "ccflutter/io/outcome_table.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <regex>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "ccflutter/core/atmosphere.hpp"

namespace ccflutter::io {

// A YAML scalar that is a plain decimal number (no units, no expression); declared in
// result_file.hpp. Here, not there, so that the config loader links without HDF5 (fuzz_config).
std::optional<double> plain_number(const std::string& yaml_text) {
  static const std::regex number(R"([+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?)");
  if (!std::regex_match(yaml_text, number)) return std::nullopt;
  return std::strtod(yaml_text.c_str(), nullptr);
}


// File-local helpers in a named namespace: the unity build joins sources into one translation unit.
namespace outcome_rows {

using stability::CaseResult;
using stability::CaseStatus;
using stability::Crossing;
using stability::CrossingKind;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ------------------------------------------------------------------ per-mode and per-case outcomes

/// One crossing as the tables show it (NaN everywhere when it does not occur).
struct Event {
  double tas = kNaN, eas = kNaN, mach = kNaN, frequency = kNaN;
  double at_sweep_start = kNaN;  // 0/1 when the event occurs
  bool occurs() const { return !std::isnan(tas); }
};

struct ModeOutcome {
  std::string mode;
  double natural_frequency = kNaN;
  Event flutter_onset, flutter_recovery, divergence_onset, divergence_recovery;
  int flutter_onsets = 0, divergence_onsets = 0;
  bool flutter_unstable_at_end = false, divergence_unstable_at_end = false;
  double min_damping = kNaN, min_damping_tas = kNaN, min_damping_eas = kNaN;
  double required = kNaN;
};

struct CaseOutcome {
  double velocity_min = kNaN, velocity_max = kNaN;
  std::string first_kind, first_mode;  // "none" when stable over the sweep; "" for a failed case
  Event first;
  std::string first_flutter_mode, first_divergence_mode;
  Event first_flutter, first_divergence;
  std::string max_required_mode, least_damped_mode;
  double max_required = kNaN, least_damping = kNaN, least_damping_tas = kNaN;
  int modes = 0;
};

bool is_flutter(CrossingKind k) {
  return k == CrossingKind::FlutterOnset || k == CrossingKind::FlutterRecovery;
}
bool is_onset(CrossingKind k) {
  return k == CrossingKind::FlutterOnset || k == CrossingKind::DivergenceOnset;
}

Event event_of(const Crossing& x, const ResultCase& c) {
  return {x.velocity, equivalent_airspeed(x.velocity, c.conditions.density, c.result.units), x.mach,
          x.frequency, x.at_sweep_start ? 1.0 : 0.0};
}

/// The crossings of one mode, by airspeed (stable for equal speeds: the analysis's order).
std::vector<const Crossing*> crossings_of(const CaseResult& r, const std::string& mode) {
  std::vector<const Crossing*> out;
  for (const auto& x : r.crossings)
    if (x.mode == mode) out.push_back(&x);
  std::stable_sort(out.begin(), out.end(),
                   [](const Crossing* a, const Crossing* b) { return a->velocity < b->velocity; });
  return out;
}

ModeOutcome mode_outcome(const ResultCase& c, std::size_t j) {
  const CaseResult& r = c.result;
  ModeOutcome m;
  m.mode = r.mode_label[j];
  if (j < r.natural_frequency.size()) m.natural_frequency = r.natural_frequency[j];
  const Crossing* last_flutter = nullptr;
  const Crossing* last_divergence = nullptr;
  for (const Crossing* x : crossings_of(r, m.mode)) {
    const Event e = event_of(*x, c);
    switch (x->kind) {
      case CrossingKind::FlutterOnset:
        if (m.flutter_onsets++ == 0) m.flutter_onset = e;
        break;
      case CrossingKind::FlutterRecovery: m.flutter_recovery = e; break;
      case CrossingKind::DivergenceOnset:
        if (m.divergence_onsets++ == 0) m.divergence_onset = e;
        break;
      case CrossingKind::DivergenceRecovery: m.divergence_recovery = e; break;
    }
    (is_flutter(x->kind) ? last_flutter : last_divergence) = x;
  }
  m.flutter_unstable_at_end = last_flutter && is_onset(last_flutter->kind);
  m.divergence_unstable_at_end = last_divergence && is_onset(last_divergence->kind);
  for (const auto& d : r.min_damping)
    if (d.mode == m.mode) {
      m.min_damping = d.damping;
      m.min_damping_tas = d.velocity;
      m.min_damping_eas = equivalent_airspeed(d.velocity, c.conditions.density, r.units);
      m.required = d.required_structural_damping;
      break;
    }
  return m;
}

CaseOutcome case_outcome_of(const ResultCase& c) {
  const CaseResult& r = c.result;
  CaseOutcome o;
  if (!r.velocity.empty()) {
    o.velocity_min = r.velocity.front();
    o.velocity_max = r.velocity.back();
  }
  o.modes = static_cast<int>(r.mode_label.size());
  if (r.status != CaseStatus::Ok) return o;
  o.first_kind = "none";
  const Crossing* first = nullptr;
  const Crossing* first_flutter = nullptr;
  const Crossing* first_divergence = nullptr;
  for (const auto& x : r.crossings) {
    if (!is_onset(x.kind)) continue;
    auto earlier = [&](const Crossing* best) { return !best || x.velocity < best->velocity; };
    if (earlier(first)) first = &x;
    if (x.kind == CrossingKind::FlutterOnset && earlier(first_flutter)) first_flutter = &x;
    if (x.kind == CrossingKind::DivergenceOnset && earlier(first_divergence)) first_divergence = &x;
  }
  if (first) {
    o.first_kind = stability::to_string(first->kind);
    o.first_mode = first->mode;
    o.first = event_of(*first, c);
  }
  if (first_flutter) {
    o.first_flutter_mode = first_flutter->mode;
    o.first_flutter = event_of(*first_flutter, c);
  }
  if (first_divergence) {
    o.first_divergence_mode = first_divergence->mode;
    o.first_divergence = event_of(*first_divergence, c);
  }
  for (const auto& d : r.min_damping) {
    if (std::isnan(o.max_required) || d.required_structural_damping > o.max_required) {
      o.max_required = d.required_structural_damping;
      o.max_required_mode = d.mode;
    }
    if (std::isnan(o.least_damping) || d.damping < o.least_damping) {
      o.least_damping = d.damping;
      o.least_damping_tas = d.velocity;
      o.least_damped_mode = d.mode;
    }
  }
  return o;
}

// ------------------------------------------------------------------ column specifications

enum class Unit { Velocity, Density, One, RadPerSecond, None };

std::string unit_text(Unit u, UnitSystem s) {
  switch (u) {
    case Unit::Velocity: return unit_names(s).velocity;
    case Unit::Density: return s == UnitSystem::US ? "slug/ft^3" : "kg/m^3";
    case Unit::One: return "1";
    case Unit::RadPerSecond: return "rad/s";
    case Unit::None: return "";
  }
  return "";
}

template <class Row>
struct Spec {
  const char* name;
  TableColumn::Kind kind;
  Unit unit;
  std::function<double(const Row&)> number;       // Number and Integer
  std::function<std::string(const Row&)> text;    // Text
};

using Kind = TableColumn::Kind;

template <class Row>
Spec<Row> num(const char* name, Unit u, std::function<double(const Row&)> f) {
  return {name, Kind::Number, u, std::move(f), {}};
}
template <class Row>
Spec<Row> integer(const char* name, std::function<double(const Row&)> f) {
  return {name, Kind::Integer, Unit::None, std::move(f), {}};
}
template <class Row>
Spec<Row> text(const char* name, std::function<std::string(const Row&)> f) {
  return {name, Kind::Text, Unit::None, {}, std::move(f)};
}

/// The four columns of an event: <prefix>_tas, _eas, _mach[, _frequency][, _at_sweep_start].
template <class Row>
void event_specs(std::vector<Spec<Row>>& out, const char* prefix_tas, const char* prefix_eas,
                 const char* prefix_mach, const char* prefix_frequency, const char* prefix_start,
                 std::function<const Event&(const Row&)> get) {
  out.push_back(num<Row>(prefix_tas, Unit::Velocity, [get](const Row& r) { return get(r).tas; }));
  out.push_back(num<Row>(prefix_eas, Unit::Velocity, [get](const Row& r) { return get(r).eas; }));
  out.push_back(num<Row>(prefix_mach, Unit::One, [get](const Row& r) { return get(r).mach; }));
  if (prefix_frequency)
    out.push_back(
        num<Row>(prefix_frequency, Unit::RadPerSecond, [get](const Row& r) { return get(r).frequency; }));
  if (prefix_start)
    out.push_back({prefix_start, Kind::Integer, Unit::None,
                   [get](const Row& r) { return get(r).at_sweep_start; }, {}});
}

const std::vector<Spec<ModeOutcome>>& mode_specs() {
  static const std::vector<Spec<ModeOutcome>> specs = [] {
    using R = ModeOutcome;
    std::vector<Spec<R>> s;
    s.push_back(text<R>("mode", [](const R& m) { return m.mode; }));
    s.push_back(num<R>("natural_frequency", Unit::RadPerSecond,
                       [](const R& m) { return m.natural_frequency; }));
    event_specs<R>(s, "flutter_onset_tas", "flutter_onset_eas", "flutter_onset_mach",
                   "flutter_onset_frequency", "flutter_onset_at_sweep_start",
                   [](const R& m) -> const Event& { return m.flutter_onset; });
    event_specs<R>(s, "flutter_recovery_tas", "flutter_recovery_eas", "flutter_recovery_mach",
                   "flutter_recovery_frequency", nullptr,
                   [](const R& m) -> const Event& { return m.flutter_recovery; });
    s.push_back(integer<R>("flutter_onsets", [](const R& m) { return m.flutter_onsets; }));
    s.push_back(integer<R>("flutter_unstable_at_end",
                           [](const R& m) { return m.flutter_unstable_at_end ? 1.0 : 0.0; }));
    event_specs<R>(s, "divergence_onset_tas", "divergence_onset_eas", "divergence_onset_mach",
                   nullptr, "divergence_onset_at_sweep_start",
                   [](const R& m) -> const Event& { return m.divergence_onset; });
    event_specs<R>(s, "divergence_recovery_tas", "divergence_recovery_eas",
                   "divergence_recovery_mach", nullptr, nullptr,
                   [](const R& m) -> const Event& { return m.divergence_recovery; });
    s.push_back(integer<R>("divergence_onsets", [](const R& m) { return m.divergence_onsets; }));
    s.push_back(integer<R>("divergence_unstable_at_end",
                           [](const R& m) { return m.divergence_unstable_at_end ? 1.0 : 0.0; }));
    s.push_back(num<R>("min_damping", Unit::One, [](const R& m) { return m.min_damping; }));
    s.push_back(num<R>("min_damping_tas", Unit::Velocity, [](const R& m) { return m.min_damping_tas; }));
    s.push_back(num<R>("min_damping_eas", Unit::Velocity, [](const R& m) { return m.min_damping_eas; }));
    s.push_back(num<R>("required_structural_damping", Unit::One, [](const R& m) { return m.required; }));
    return s;
  }();
  return specs;
}

const std::vector<Spec<CaseOutcome>>& case_specs() {
  static const std::vector<Spec<CaseOutcome>> specs = [] {
    using R = CaseOutcome;
    std::vector<Spec<R>> s;
    s.push_back(num<R>("velocity_min", Unit::Velocity, [](const R& o) { return o.velocity_min; }));
    s.push_back(num<R>("velocity_max", Unit::Velocity, [](const R& o) { return o.velocity_max; }));
    s.push_back(text<R>("first_instability_kind", [](const R& o) { return o.first_kind; }));
    s.push_back(text<R>("first_instability_mode", [](const R& o) { return o.first_mode; }));
    event_specs<R>(s, "first_instability_tas", "first_instability_eas", "first_instability_mach",
                   "first_instability_frequency", "first_instability_at_sweep_start",
                   [](const R& o) -> const Event& { return o.first; });
    s.push_back(text<R>("first_flutter_mode", [](const R& o) { return o.first_flutter_mode; }));
    event_specs<R>(s, "first_flutter_tas", "first_flutter_eas", "first_flutter_mach",
                   "first_flutter_frequency", nullptr,
                   [](const R& o) -> const Event& { return o.first_flutter; });
    s.push_back(text<R>("first_divergence_mode", [](const R& o) { return o.first_divergence_mode; }));
    event_specs<R>(s, "first_divergence_tas", "first_divergence_eas", "first_divergence_mach",
                   nullptr, nullptr, [](const R& o) -> const Event& { return o.first_divergence; });
    s.push_back(num<R>("max_required_structural_damping", Unit::One,
                       [](const R& o) { return o.max_required; }));
    s.push_back(text<R>("max_required_mode", [](const R& o) { return o.max_required_mode; }));
    s.push_back(num<R>("least_damping", Unit::One, [](const R& o) { return o.least_damping; }));
    s.push_back(text<R>("least_damped_mode", [](const R& o) { return o.least_damped_mode; }));
    s.push_back(num<R>("least_damping_tas", Unit::Velocity,
                       [](const R& o) { return o.least_damping_tas; }));
    s.push_back(integer<R>("modes", [](const R& o) { return o.modes; }));
    return s;
  }();
  return specs;
}

// ------------------------------------------------------------------ building tables

/// A column as declared before any row: name, kind, unit (per row's system for Velocity).
struct Declared {
  std::string name;
  Kind kind;
  Unit unit;
  bool parameter = false;  // a swept key: number if every row's YAML text is a plain number
};

/// Collects rows in declared column order; a table with no rows still has every column.
class TableBuilder {
 public:
  TableBuilder(std::string name, std::vector<Declared> columns) : declared_(std::move(columns)) {
    table_.name = std::move(name);
    // A swept key named like an outcome column (no config key is today) keeps both columns.
    std::set<std::string> fixed;
    for (const auto& d : declared_)
      if (!d.parameter) fixed.insert(d.name);
    for (auto& d : declared_)
      if (d.parameter && fixed.count(d.name)) d.name = "swept:" + d.name;
    for (const auto& d : declared_)
      table_.columns.push_back({d.name, "", d.parameter ? Kind::Text : d.kind, {}, {}});
  }

  void begin_row(UnitSystem s) {
    if (next_ != 0 && next_ != declared_.size()) throw Error("outcome table: a row is incomplete");
    next_ = 0;
    systems_.insert(s);
  }
  void put(double x) { current(false).numbers.push_back(x); }
  void put(const std::string& x) { current(true).texts.push_back(x); }

  OutcomeTable finish(UnitSystem fallback) {
    if (systems_.empty()) systems_.insert(fallback);
    for (std::size_t k = 0; k < declared_.size(); ++k) {
      TableColumn& c = table_.columns[k];
      const Declared& d = declared_[k];
      if (d.parameter) {
        c.units = "config";
        std::vector<double> numbers;
        for (const auto& t : c.texts)
          if (auto x = plain_number(t)) numbers.push_back(*x);
        if (numbers.size() == c.texts.size()) {
          c.kind = Kind::Number;
          c.numbers = std::move(numbers);
          c.texts.clear();
        }
        continue;
      }
      std::vector<std::string> units;
      for (UnitSystem s : systems_) {
        const std::string u = unit_text(d.unit, s);
        if (std::find(units.begin(), units.end(), u) == units.end()) units.push_back(u);
      }
      c.units = fmt::format("{}", fmt::join(units, "|"));
    }
    return std::move(table_);
  }

 private:
  TableColumn& current(bool text) {
    if (next_ >= declared_.size()) throw Error("outcome table: too many values in a row");
    TableColumn& c = table_.columns[next_++];
    if (text != (c.kind == Kind::Text)) throw Error("outcome table: wrong kind for " + c.name);
    return c;
  }

  OutcomeTable table_;
  std::vector<Declared> declared_;
  std::set<UnitSystem> systems_;
  std::size_t next_ = 0;
};

/// The columns every table starts with: which case, its status and unit system, its parameters.
std::vector<Declared> case_declarations(const ResultFile& file) {
  std::vector<Declared> d = {{"case_index", Kind::Integer, Unit::None},
                             {"case_id", Kind::Text, Unit::None},
                             {"status", Kind::Text, Unit::None},
                             {"unit_system", Kind::Text, Unit::None}};
  for (const auto& key : file.swept_keys) d.push_back({key, Kind::Text, Unit::None, true});
  return d;
}

void put_case(TableBuilder& b, const ResultFile& file, const ResultCase& c) {
  b.begin_row(c.result.units);
  b.put(static_cast<double>(c.index));
  b.put(c.id);
  b.put(std::string(stability::to_string(c.result.status)));
  b.put(std::string(to_string(c.result.units)));
  for (const auto& key : file.swept_keys) {
    std::string value;
    for (const auto& [k, v] : c.parameters)
      if (k == key) value = v;
    b.put(value);
  }
}

template <class Row>
void declare_specs(std::vector<Declared>& d, const std::vector<Spec<Row>>& specs) {
  for (const auto& s : specs) d.push_back({s.name, s.kind, s.unit});
}

template <class Row>
void put_specs(TableBuilder& b, const std::vector<Spec<Row>>& specs, const Row& row) {
  for (const auto& spec : specs) {
    if (spec.kind == Kind::Text) b.put(spec.text(row));
    else b.put(spec.number(row));
  }
}

std::vector<const ResultCase*> by_index(const ResultFile& file) {
  std::vector<const ResultCase*> cases;
  for (const auto& c : file.cases) cases.push_back(&c);
  std::stable_sort(cases.begin(), cases.end(),
                   [](const ResultCase* a, const ResultCase* b) { return a->index < b->index; });
  return cases;
}

UnitSystem fallback_units(const ResultFile& file) {
  return file.cases.empty() ? UnitSystem::US : file.cases.front().result.units;
}

OutcomeTable modes_table(const ResultFile& file) {
  auto d = case_declarations(file);
  d.push_back({"structural_damping", Kind::Number, Unit::One});
  declare_specs(d, mode_specs());
  TableBuilder b("modes", d);
  for (const ResultCase* c : by_index(file)) {
    if (c->result.status != CaseStatus::Ok) continue;
    for (std::size_t j = 0; j < c->result.mode_label.size(); ++j) {
      put_case(b, file, *c);
      b.put(c->conditions.structural_damping);
      put_specs(b, mode_specs(), mode_outcome(*c, j));
    }
  }
  return b.finish(fallback_units(file));
}

OutcomeTable cases_table(const ResultFile& file) {
  auto d = case_declarations(file);
  d.push_back({"density", Kind::Number, Unit::Density});
  d.push_back({"speed_of_sound", Kind::Number, Unit::Velocity});
  d.push_back({"structural_damping", Kind::Number, Unit::One});
  declare_specs(d, case_specs());
  d.push_back({"message", Kind::Text, Unit::None});
  TableBuilder b("cases", d);
  for (const ResultCase* c : by_index(file)) {
    put_case(b, file, *c);
    b.put(c->conditions.density);
    b.put(c->conditions.speed_of_sound);
    b.put(c->conditions.structural_damping);
    put_specs(b, case_specs(), case_outcome_of(*c));
    b.put(c->result.message);
  }
  return b.finish(fallback_units(file));
}

OutcomeTable events_table(const ResultFile& file) {
  auto d = case_declarations(file);
  for (Declared x : std::vector<Declared>{{"mode", Kind::Text, Unit::None},
                                          {"kind", Kind::Text, Unit::None},
                                          {"occurrence", Kind::Integer, Unit::None},
                                          {"tas", Kind::Number, Unit::Velocity},
                                          {"eas", Kind::Number, Unit::Velocity},
                                          {"mach", Kind::Number, Unit::One},
                                          {"frequency", Kind::Number, Unit::RadPerSecond},
                                          {"damping_threshold", Kind::Number, Unit::One},
                                          {"at_sweep_start", Kind::Integer, Unit::None}})
    d.push_back(x);
  TableBuilder b("events", d);
  for (const ResultCase* c : by_index(file)) {
    if (c->result.status != CaseStatus::Ok) continue;
    std::map<std::pair<std::string, CrossingKind>, int> seen;
    for (const auto& label : c->result.mode_label)
      for (const Crossing* x : crossings_of(c->result, label)) {
        put_case(b, file, *c);
        b.put(x->mode);
        b.put(std::string(stability::to_string(x->kind)));
        b.put(static_cast<double>(++seen[{x->mode, x->kind}]));
        const Event e = event_of(*x, *c);
        b.put(e.tas);
        b.put(e.eas);
        b.put(e.mach);
        b.put(e.frequency);
        b.put(x->damping_threshold);
        b.put(e.at_sweep_start);
      }
  }
  return b.finish(fallback_units(file));
}

/// analysis.sensitivities (docs/SENSITIVITIES.md): one row per case, event quantity and
/// parameter; the derivative's units depend on the row (derivative_units). Only in files whose
/// cases hold sensitivities.
OutcomeTable sensitivities_table(const ResultFile& file) {
  auto d = case_declarations(file);
  for (Declared x : std::vector<Declared>{{"mode", Kind::Text, Unit::None},
                                          {"quantity", Kind::Text, Unit::None},
                                          {"event_tas", Kind::Number, Unit::Velocity},
                                          {"quantity_value", Kind::Number, Unit::None},
                                          {"quantity_units", Kind::Text, Unit::None},
                                          {"parameter", Kind::Text, Unit::None},
                                          {"parameter_value", Kind::Number, Unit::None},
                                          {"parameter_units", Kind::Text, Unit::None},
                                          {"derivative", Kind::Number, Unit::None},
                                          {"derivative_units", Kind::Text, Unit::None},
                                          {"normalised", Kind::Number, Unit::One},
                                          {"sensitivity_status", Kind::Text, Unit::None}})
    d.push_back(x);
  TableBuilder b("sensitivities", d);
  for (const ResultCase* c : by_index(file)) {
    const std::string v = unit_names(c->result.units).velocity;
    for (const auto& x : c->result.sensitivities) {
      put_case(b, file, *c);
      b.put(x.mode);
      b.put(x.quantity);
      b.put(x.event_velocity);
      b.put(x.quantity_value);
      const std::string y_units = stability::sensitivity_quantity_units(x.quantity, v);
      b.put(y_units);
      b.put(x.parameter);
      b.put(x.parameter_value);
      b.put(x.parameter_units);
      b.put(x.derivative);
      b.put(y_units + " per " + (x.parameter_units.empty() ? "config unit" : x.parameter_units));
      b.put(x.normalised);
      b.put(x.status);
    }
  }
  return b.finish(fallback_units(file));
}

}  // namespace outcome_rows

// ------------------------------------------------------------------ public: tables and outcomes


const TableColumn* OutcomeTable::find(const std::string& column) const {
  using namespace outcome_rows;
  for (const auto& c : columns)
    if (c.name == column) return &c;
  return nullptr;
}

std::string OutcomeTable::attribute(const std::string& key) const {
  using namespace outcome_rows;
  for (const auto& [k, v] : attributes)
    if (k == key) return v;
  return "";
}

double equivalent_airspeed(double tas, double density, UnitSystem units) {
  using namespace outcome_rows;
  if (!(density > 0)) return kNaN;
  static const double rho_sl_us = isa(0.0, UnitSystem::US).density;
  static const double rho_sl_si = isa(0.0, UnitSystem::SI).density;
  return tas * std::sqrt(density / (units == UnitSystem::US ? rho_sl_us : rho_sl_si));
}

std::vector<OutcomeTable> outcome_tables(const ResultFile& file) {
  using namespace outcome_rows;
  std::vector<OutcomeTable> tables = {modes_table(file), cases_table(file), events_table(file)};
  const bool sensitivities = std::any_of(file.cases.begin(), file.cases.end(), [](const ResultCase& c) {
    return !c.result.sensitivities.empty();
  });
  if (sensitivities) tables.push_back(sensitivities_table(file));
  return tables;
}

std::vector<std::string> mode_outcome_columns() {
  using namespace outcome_rows;
  std::vector<std::string> out;
  for (const auto& s : mode_specs())
    if (s.kind == Kind::Number) out.push_back(s.name);
  return out;
}

std::vector<std::string> case_outcome_columns() {
  using namespace outcome_rows;
  std::vector<std::string> out;
  for (const auto& s : case_specs())
    if (s.kind == Kind::Number) out.push_back(s.name);
  return out;
}

double case_outcome(const ResultCase& c, const std::string& column, const std::string& mode) {
  using namespace outcome_rows;
  if (!mode.empty()) {
    for (const auto& s : mode_specs())
      if (s.name == column && s.kind != Kind::Text) {
        if (c.result.status != CaseStatus::Ok) return kNaN;
        for (std::size_t j = 0; j < c.result.mode_label.size(); ++j)
          if (c.result.mode_label[j] == mode) return s.number(mode_outcome(c, j));
        return kNaN;
      }
    throw Error(fmt::format("'{}' is not a numeric column of the modes table", column));
  }
  for (const auto& s : case_specs())
    if (s.name == column && s.kind != Kind::Text)
      return c.result.status == CaseStatus::Ok ? s.number(case_outcome_of(c)) : kNaN;
  throw Error(fmt::format("'{}' is not a numeric column of the cases table", column));
}

}  // namespace ccflutter::io
