#include "ccflutter/study/config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <optional>
#include <string_view>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <openssl/sha.h>

#include "ccflutter/core/atmosphere.hpp"
#include "ccflutter/io/files.hpp"
#include "ccflutter/stability/model_builder.hpp"

namespace ccflutter::study {

namespace fs = std::filesystem;
using aero::AeroModel;
using structure::Support;

// ---- diagnostics and helpers -----------------------------------------------------------------

void Diagnostics::error(const SourceLocation& where, const std::string& key_path,
                        std::string message) {
  list_.push_back(Diagnostic{where.file_name(), where.line, where.column, key_path,
                             std::move(message)});
}

void Diagnostics::append(const std::vector<Diagnostic>& more) {
  list_.insert(list_.end(), more.begin(), more.end());
}

void Diagnostics::throw_if_any() const {
  if (!list_.empty()) throw InputError(list_);
}

namespace {

/// SHA-256 by OpenSSL's own SHA256_* functions. Start-up time (issue 14): the EVP interface
/// loads OpenSSL 3's default provider on first use (EVP_MD_fetch: 1.2 ms, more than hashing the
/// 387 kB airfoil table); these call the same SHA-NI/AVX2 block code directly. Same digests.
/// (Deprecated in OpenSSL 3 in favour of EVP; Debian's build keeps them.)
std::string sha256_of(std::string_view bytes) {
  unsigned char digest[SHA256_DIGEST_LENGTH];
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
  SHA256_CTX ctx;
  const bool ok = SHA256_Init(&ctx) == 1 && SHA256_Update(&ctx, bytes.data(), bytes.size()) == 1 &&
                  SHA256_Final(digest, &ctx) == 1;
#pragma GCC diagnostic pop
  if (!ok) throw Error("SHA-256 failed");
  const unsigned int length = SHA256_DIGEST_LENGTH;
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex(2 * length, '0');
  for (unsigned int i = 0; i < length; ++i) {
    hex[2 * i] = kHex[digest[i] >> 4];
    hex[2 * i + 1] = kHex[digest[i] & 15];
  }
  return hex;
}

}  // namespace

std::string sha256_hex(const std::string& bytes) { return sha256_of(bytes); }

namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = 3;
  for (const auto& c : candidates) {
    std::size_t d = edit_distance(word, c);
    if (d >= 3 && word.size() >= 3 && (c.rfind(word, 0) == 0 || word.rfind(c, 0) == 0)) d = 2;
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best;
}

std::string resolve_relative(const std::string& path, const SourceLocation& loc) {
  const fs::path p(path);
  if (p.is_absolute() || !loc.file) return path;
  return (fs::path(*loc.file).parent_path() / p).lexically_normal().string();
}

std::string input_file_problem(const std::string& what, const std::string& name,
                               const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (st.type() == fs::file_type::regular) return "";
  if (st.type() == fs::file_type::directory)
    return fmt::format("{} '{}' is a directory ('{}'), not a file", what, name, path);
  if (ec && ec != std::errc::no_such_file_or_directory)
    return fmt::format("{} '{}' cannot be opened ('{}': {})", what, name, path, ec.message());
  if (st.type() != fs::file_type::not_found)
    return fmt::format("{} '{}' is not a regular file ('{}')", what, name, path);
  return fmt::format("{} '{}' not found (looked for '{}'; paths are relative to the file that "
                     "names them)", what, name, path);
}

// ---- the schema: keys allowed at each level ------------------------------------------------

std::vector<std::string> allowed_keys(const std::string& path) {
  static const std::map<std::string, std::vector<std::string>> schema = {
      {"", {"units", "model", "description", "flight", "wing", "fuselage", "tail", "aero",
            "analysis", "section"}},
      {"flight", {"altitude", "density", "speed_of_sound", "velocity", "alpha"}},
      {"flight.velocity", {"start", "stop", "num"}},
      {"wing", {"semispan", "chord", "sweep", "root_offset", "elastic_axis", "cg_offset",
                "mass_per_length", "inertia_per_length", "EI", "GJ", "elements",
                "structural_damping", "airfoil", "blowing", "point_masses"}},
      {"airfoil", {"file", "lift_slope", "aero_center", "moment_slope"}},
      {"blowing", {"schedule", "cmu", "cmu_mach2", "pressure_ratio", "slot_height_ratio",
                   "spanwise_factor"}},
      {"point_mass", {"station", "mass", "inertia", "offset"}},
      {"fuselage", {"mass", "pitch_inertia"}},
      {"tail", {"area", "arm", "lift_slope"}},
      {"aero", {"model", "pitch_rate_moment", "low_mach", "A1", "b1", "A2", "b2", "A3", "b3",
                "A4", "b4", "A5", "b5", "kappa"}},
      {"analysis", {"elastic_modes", "structural_damping_model", "solver", "tracking",
                    "sensitivities"}},
      {"analysis.tracking", {"min_confidence", "max_halvings"}},
      {"section", {"semichord", "elastic_axis", "cg_offset", "r2", "mass_ratio",
                   "mass_per_length", "omega_h", "omega_theta", "airfoil", "structural_damping"}},
      {"airfoil_table", {"airfoil_table", "description", "source", "units", "alpha",
                         "extrapolation", "interpolation", "mach", "cmu", "lift_slope",
                         "moment_slope"}},
  };
  const auto it = schema.find(path);
  return it == schema.end() ? std::vector<std::string>{} : it->second;
}

namespace {

/// The schema name (allowed_keys) of the map at a dotted config path; nullopt if none is a map.
std::optional<std::string> schema_of(const std::string& dotted) {
  // The schema of the map under each key that holds one.
  static const std::map<std::pair<std::string, std::string>, std::string> maps = {
      {{"", "flight"}, "flight"},       {{"", "wing"}, "wing"},
      {{"", "fuselage"}, "fuselage"},   {{"", "tail"}, "tail"},
      {{"", "aero"}, "aero"},           {{"", "analysis"}, "analysis"},
      {{"", "section"}, "section"},     {{"flight", "velocity"}, "flight.velocity"},
      {{"wing", "airfoil"}, "airfoil"}, {{"section", "airfoil"}, "airfoil"},
      {{"wing", "blowing"}, "blowing"}, {{"analysis", "tracking"}, "analysis.tracking"}};
  std::string schema;
  for (std::size_t start = 0; start < dotted.size();) {
    const std::size_t dot = std::min(dotted.find('.', start), dotted.size());
    const auto it = maps.find({schema, dotted.substr(start, dot - start)});
    if (it == maps.end()) return std::nullopt;
    schema = it->second;
    start = dot + 1;
  }
  return schema;
}

}  // namespace

std::vector<std::string> allowed_keys_under(const std::string& dotted_map) {
  const auto schema = schema_of(dotted_map);
  return schema ? allowed_keys(*schema) : std::vector<std::string>{};
}

bool is_config_key(const std::string& dotted) {
  const auto dot = dotted.rfind('.');
  const std::string parent = dot == std::string::npos ? "" : dotted.substr(0, dot);
  const std::string key = dot == std::string::npos ? dotted : dotted.substr(dot + 1);
  const auto allowed = allowed_keys_under(parent);
  return !key.empty() && std::find(allowed.begin(), allowed.end(), key) != allowed.end();
}

namespace {

enum class Check { Any, Positive, NonNegative };

/// Reads one map, remembering which keys were used; finish() reports the rest as unknown.
class MapReader {
 public:
  MapReader(const Value* v, std::string path, std::string schema, Diagnostics& d,
            const SourceLocation& parent)
      : v_(v), path_(std::move(path)), schema_(std::move(schema)), d_(d), parent_(parent) {
    if (v_ && !v_->is_map()) {
      d_.error(v_->location(), path_, fmt::format("must be a map of keys, got {}", v_->kind_name()));
      v_ = nullptr;
      bad_ = true;
    }
  }

  bool present() const { return v_ != nullptr; }
  bool bad() const { return bad_; }
  const std::string& path() const { return path_; }
  SourceLocation location() const { return v_ ? v_->location() : parent_; }

  const Value* take(const std::string& key) {
    used_.push_back(key);
    return v_ ? v_->find(key) : nullptr;
  }
  bool has(const std::string& key) const { return v_ && v_->find(key); }
  /// Where `key`'s value was written (the map itself when absent).
  SourceLocation location_of(const std::string& key) const {
    const Value* x = v_ ? v_->find(key) : nullptr;
    return x ? x->location() : location();
  }

  void missing(const std::string& key, const std::string& what) {
    if (bad_) return;  // the map itself was reported: its keys are not missing, it is wrong
    d_.error(location(), key_path(path_, key), fmt::format("missing required key; {}", what));
  }

  /// A number; NaN when absent (and no default) or invalid (reported).
  double number(const std::string& key, std::optional<double> fallback, Check check,
                const std::string& what) {
    const Value* x = take(key);
    if (!x) {
      if (fallback) return *fallback;
      missing(key, what);
      return std::nan("");
    }
    return checked_number(*x, key_path(path_, key), check, what, d_);
  }

  static double checked_number(const Value& x, const std::string& path, Check check,
                               const std::string& what, Diagnostics& d) {
    const auto n = x.as_number();
    if (!n) {
      d.error(x.location(), path, fmt::format("must be a number ({}), got {}", what, x.kind_name()));
      return std::nan("");
    }
    if (!std::isfinite(*n)) {
      d.error(x.location(), path,
              fmt::format("must be a finite number ({}), got {}", what, x.text()));
      return std::nan("");
    }
    if (check == Check::Positive && !(*n > 0)) {
      d.error(x.location(), path, fmt::format("must be > 0 ({}), got {}", what, x.text()));
      return std::nan("");
    }
    if (check == Check::NonNegative && !(*n >= 0)) {
      d.error(x.location(), path, fmt::format("must be >= 0 ({}), got {}", what, x.text()));
      return std::nan("");
    }
    return *n;
  }

  int integer(const std::string& key, std::optional<int> fallback, int lo, int hi,
              const std::string& what) {
    const Value* x = take(key);
    if (!x) {
      if (fallback) return *fallback;
      missing(key, what);
      return -1;
    }
    const auto n = x->as_number();
    if (!n || !std::isfinite(*n) || *n != std::floor(*n)) {
      d_.error(x->location(), key_path(path_, key),
               fmt::format("must be a whole number ({}), got {}", what,
                           n ? x->text() : x->kind_name()));
      return -1;
    }
    if (*n < lo || *n > hi) {
      d_.error(x->location(), key_path(path_, key),
               fmt::format("must be between {} and {} ({}), got {}", lo, hi, what, x->text()));
      return -1;
    }
    return static_cast<int>(*n);
  }

  /// One of `allowed`; "" when invalid (reported).
  std::string choice(const std::string& key, std::optional<std::string> fallback,
                     const std::vector<std::string>& allowed) {
    const Value* x = take(key);
    if (!x) {
      if (fallback) return *fallback;
      missing(key, fmt::format("one of {}", fmt::join(allowed, ", ")));
      return "";
    }
    if (x->is_scalar() &&
        std::find(allowed.begin(), allowed.end(), x->text()) != allowed.end())
      return x->text();
    std::string hint;
    if (x->is_scalar()) {
      const auto guess = did_you_mean(x->text(), allowed);
      if (!guess.empty()) hint = fmt::format(" (did you mean '{}'?)", guess);
    }
    d_.error(x->location(), key_path(path_, key),
             fmt::format("must be one of {}, got {}{}", fmt::join(allowed, ", "), x->kind_name(), hint));
    return "";
  }

  std::string text(const std::string& key, const std::string& fallback) {
    const Value* x = take(key);
    if (!x) return fallback;
    if (!x->is_scalar()) {
      d_.error(x->location(), key_path(path_, key), fmt::format("must be text, got {}", x->kind_name()));
      return fallback;
    }
    return x->text();
  }

  void finish() {
    if (!v_) return;
    const auto allowed = allowed_keys(schema_);
    for (const auto& e : v_->entries()) {
      if (std::find(used_.begin(), used_.end(), e.key) != used_.end()) continue;
      const auto guess = did_you_mean(e.key, allowed);
      const std::string hint = guess.empty() ? "" : fmt::format("did you mean '{}'? ", guess);
      d_.error(e.key_location, key_path(path_, e.key),
               fmt::format("unknown key; {}allowed here: {}", hint, fmt::join(allowed, ", ")));
    }
  }

 private:
  const Value* v_;
  std::string path_, schema_;
  Diagnostics& d_;
  SourceLocation parent_;
  std::vector<std::string> used_;
  bool bad_ = false;
};

// ---- sections of the config ----------------------------------------------------------------

std::vector<double> read_velocity(const Value& v, const std::string& path, Diagnostics& d) {
  std::vector<double> speeds;
  if (v.is_sequence()) {
    if (v.items().empty()) d.error(v.location(), path, "must list at least one airspeed");
    if (v.items().size() > static_cast<std::size_t>(kMaxAirspeeds)) {
      d.error(v.location(), path, fmt::format("too many airspeeds (at most {})", kMaxAirspeeds));
      return {};
    }
    for (std::size_t i = 0; i < v.items().size(); ++i)
      speeds.push_back(MapReader::checked_number(v.items()[i], fmt::format("{}[{}]", path, i),
                                                 Check::Positive, "true airspeed", d));
  } else {
    MapReader r(&v, path, "flight.velocity", d, v.location());
    if (r.bad()) {
      d.error(v.location(), path, "or give a list of airspeeds [v1, v2, ...]");
      return {};
    }
    const double start = r.number("start", std::nullopt, Check::Positive, "first airspeed");
    const double stop = r.number("stop", std::nullopt, Check::Positive, "last airspeed");
    const int num = r.integer("num", std::nullopt, 1, kMaxAirspeeds, "number of airspeeds");
    r.finish();
    if (std::isnan(start) || std::isnan(stop) || num < 1) return {};
    if (num == 1) return {start};
    if (!(stop > start)) {
      d.error(v.location(), path,
              fmt::format("the sweep must increase: stop ({}) must be > start ({})", stop, start));
      return {};
    }
    for (int i = 0; i < num; ++i) speeds.push_back(start + (stop - start) * i / (num - 1));
    speeds.back() = stop;
    return speeds;
  }
  if (std::any_of(speeds.begin(), speeds.end(), [](double x) { return std::isnan(x); }))
    return speeds;  // an invalid airspeed was reported: do not also call the list unordered
  for (std::size_t i = 1; i < speeds.size(); ++i)
    if (!(speeds[i] > speeds[i - 1])) {
      d.error(v.items()[i].location(), fmt::format("{}[{}]", path, i),
              fmt::format("airspeeds must increase strictly: {} follows {}", speeds[i],
                          speeds[i - 1]));
      break;
    }
  return speeds;
}

aero::Airfoil read_airfoil(const Value* v, const std::string& path, const SourceLocation& parent,
                           InputCache& cache, Diagnostics& d,
                           std::vector<std::string>& files, bool required) {
  aero::Airfoil airfoil;
  if (!v) {
    if (required)
      d.error(parent, path,
              "missing required key; an airfoil table {file: ...} or {lift_slope, aero_center}");
    return airfoil;
  }
  MapReader r(v, path, "airfoil", d, parent);
  if (r.bad()) return airfoil;
  if (const Value* f = r.take("file")) {
    if (r.has("lift_slope") || r.has("aero_center") || r.has("moment_slope"))
      d.error(r.location(), path, "give either file or inline slopes, not both");
    if (!f->is_scalar()) {
      d.error(f->location(), path + ".file", "must be a file path");
    } else {
      const std::string resolved = resolve_relative(f->text(), f->location());
      if (const std::string problem = input_file_problem("airfoil table", f->text(), resolved);
          !problem.empty()) {
        d.error(f->location(), path + ".file", problem);
      } else {
        files.push_back(resolved);
        airfoil.table = cache.airfoil_table(resolved, d);
      }
    }
    r.take("lift_slope");
    r.take("aero_center");
    r.take("moment_slope");
  } else {
    airfoil.lift_slope = r.number("lift_slope", std::nullopt, Check::Any, "dCl/dalpha per rad");
    const bool ac = r.has("aero_center"), ms = r.has("moment_slope");
    if (ac && ms) d.error(r.location(), path, "give aero_center or moment_slope, not both");
    if (!ac && !ms)
      d.error(r.location(), path,
              "missing aero_center (chords aft of the leading edge) or moment_slope "
              "(dCm_c/4/dalpha per rad)");
    if (ac && ms) {
      r.take("aero_center");
      r.take("moment_slope");
    } else if (ac) {
      const double x = r.number("aero_center", std::nullopt, Check::Any, "chords aft of the LE");
      airfoil.moment_slope = airfoil.lift_slope * (0.25 - x);
    } else if (ms) {
      airfoil.moment_slope = r.number("moment_slope", std::nullopt, Check::Any, "per rad");
    }
  }
  r.finish();
  return airfoil;
}

aero::Blowing read_blowing(const Value* v, const std::string& path, const SourceLocation& parent,
                           Diagnostics& d) {
  aero::Blowing b;
  if (!v) return b;
  MapReader r(v, path, "blowing", d, parent);
  if (r.bad()) return b;
  const std::string s = r.choice("schedule", std::nullopt,
                                 {"none", "constant_cmu", "constant_pressure_ratio", "duct_pressure"});
  if (s == "constant_cmu") {
    b.schedule = aero::BlowingSchedule::ConstantCmu;
    b.cmu = r.number("cmu", std::nullopt, Check::NonNegative, "blowing momentum coefficient");
  } else if (s == "constant_pressure_ratio") {
    b.schedule = aero::BlowingSchedule::ConstantPressureRatio;
    b.cmu_mach2 = r.number("cmu_mach2", std::nullopt, Check::NonNegative, "C_mu M^2");
  } else if (s == "duct_pressure") {
    b.schedule = aero::BlowingSchedule::DuctPressure;
    b.pressure_ratio = r.number("pressure_ratio", std::nullopt, Check::Positive, "P_d / p_inf");
    b.slot_height_ratio = r.number("slot_height_ratio", std::nullopt, Check::Positive, "h/c");
    if (b.pressure_ratio < 1.0)
      d.error(r.location_of("pressure_ratio"), path + ".pressure_ratio",
              fmt::format("must be >= 1 (duct pressure at least ambient), got {}", b.pressure_ratio));
  }
  if (const Value* f = r.take("spanwise_factor")) {
    if (!f->is_sequence() || f->items().empty()) {
      d.error(f->location(), path + ".spanwise_factor",
              "must be a list of factors: one per element, or stations equally spaced root to tip");
    } else {
      for (std::size_t i = 0; i < f->items().size(); ++i)
        b.spanwise_factor.push_back(MapReader::checked_number(
            f->items()[i], fmt::format("{}.spanwise_factor[{}]", path, i), Check::NonNegative,
            "factor on C_mu", d));
    }
  }
  // Parameters of another schedule are mistakes, not unknown keys: say which schedule uses them.
  const std::pair<const char*, const char*> owners[] = {{"cmu", "constant_cmu"},
                                                        {"cmu_mach2", "constant_pressure_ratio"},
                                                        {"pressure_ratio", "duct_pressure"},
                                                        {"slot_height_ratio", "duct_pressure"}};
  for (const auto& [key, owner] : owners)
    if (r.has(key) && s != owner && !s.empty()) {
      d.error(find_path(*v, key)->location(), key_path(path, key),
              fmt::format("is used only by schedule {}, not {}", owner, s));
      r.take(key);
    }
  r.finish();
  return b;
}

std::vector<structure::PointMass> read_point_masses(const Value* v, const std::string& path,
                                                    double semispan, Diagnostics& d) {
  std::vector<structure::PointMass> masses;
  if (!v) return masses;
  if (!v->is_sequence()) {
    d.error(v->location(), path, "must be a list of {station, mass, inertia, offset}");
    return masses;
  }
  for (std::size_t i = 0; i < v->items().size(); ++i) {
    const std::string p = fmt::format("{}[{}]", path, i);
    MapReader r(&v->items()[i], p, "point_mass", d, v->location());
    if (r.bad()) continue;
    structure::PointMass m;
    m.station = r.number("station", std::nullopt, Check::NonNegative, "along the EA from the root");
    m.mass = r.number("mass", std::nullopt, Check::Positive, "store mass");
    m.inertia = r.number("inertia", 0.0, Check::NonNegative, "pitch inertia about its CG");
    m.offset = r.number("offset", 0.0, Check::Any, "CG aft of the EA");
    if (m.station > semispan * (1 + 1e-12))
      d.error(r.location_of("station"), p + ".station",
              fmt::format("must lie on the wing (0 to semispan {}), got {}", semispan, m.station));
    r.finish();
    masses.push_back(m);
  }
  return masses;
}

void read_wing(MapReader& r, stability::CaseDefinition& c, InputCache& cache, Diagnostics& d,
               std::vector<std::string>& files) {
  auto& w = c.wing;
  w.semispan = r.number("semispan", std::nullopt, Check::Positive, "along the elastic axis");
  w.chord = r.number("chord", std::nullopt, Check::Positive, "normal to the elastic axis");
  const double sweep = r.number("sweep", 0.0, Check::Any, "degrees, positive aft");
  if (std::abs(sweep) >= 80.0)
    d.error(r.location_of("sweep"), r.path() + ".sweep",
            fmt::format("|sweep| must be < 80 deg, got {}", sweep));
  w.sweep = sweep * units::kDegree;
  w.root_offset = r.number("root_offset", 0.0, Check::Any, "root EA aft of the aircraft CG");
  w.elastic_axis = r.number("elastic_axis", 0.0, Check::Any, "semichords aft of mid-chord");
  w.cg_offset = r.number("cg_offset", 0.0, Check::Any, "semichords aft of the EA");
  if (std::abs(w.elastic_axis) > 1.0)
    d.error(r.location_of("elastic_axis"), r.path() + ".elastic_axis",
            fmt::format("must lie on the chord, -1 to 1 semichords, got {}", w.elastic_axis));
  else if (std::abs(w.elastic_axis + w.cg_offset) > 1.0)
    d.error(r.location_of("cg_offset"), r.path() + ".cg_offset",
            fmt::format("puts the section CG off the chord (elastic_axis + cg_offset = {})",
                        w.elastic_axis + w.cg_offset));
  w.mass_per_length = r.number("mass_per_length", std::nullopt, Check::Positive, "mass per length");
  w.inertia_per_length =
      r.number("inertia_per_length", std::nullopt, Check::Positive, "pitch inertia per length about the EA");
  w.EI = r.number("EI", std::nullopt, Check::Positive, "bending stiffness");
  w.GJ = r.number("GJ", std::nullopt, Check::Positive, "torsion stiffness");
  w.elements = r.integer("elements", std::nullopt, 1, kMaxElements, "beam elements");
  c.structural_damping =
      r.number("structural_damping", 0.0, Check::NonNegative, "zeta_s, fraction of critical");
  c.airfoil = read_airfoil(r.take("airfoil"), r.path() + ".airfoil", r.location(), cache, d, files,
                           !r.bad());
  c.blowing = read_blowing(r.take("blowing"), r.path() + ".blowing", r.location(), d);
  w.point_masses = read_point_masses(r.take("point_masses"), r.path() + ".point_masses",
                                     w.semispan, d);
  r.finish();
}

void read_section(MapReader& r, stability::CaseDefinition& c, double density, InputCache& cache,
                  Diagnostics& d, std::vector<std::string>& files) {
  auto& s = c.section;
  s.semichord = r.number("semichord", std::nullopt, Check::Positive, "b");
  s.elastic_axis = r.number("elastic_axis", std::nullopt, Check::Any, "a, semichords aft of mid-chord");
  s.cg_offset = r.number("cg_offset", std::nullopt, Check::Any, "x_theta, semichords aft of the EA");
  s.r2 = r.number("r2", std::nullopt, Check::Positive, "(radius of gyration / b)^2");
  const bool has_ratio = r.has("mass_ratio"), has_mass = r.has("mass_per_length");
  if (has_ratio == has_mass)
    d.error(r.location(), r.path(), "give exactly one of mass_ratio (mu = m/(pi rho b^2)) and mass_per_length");
  if (has_ratio) {
    const double mu = r.number("mass_ratio", std::nullopt, Check::Positive, "mu = m/(pi rho b^2)");
    s.mass_per_length = mu * units::kPi * density * s.semichord * s.semichord;
  } else if (has_mass) {
    s.mass_per_length = r.number("mass_per_length", std::nullopt, Check::Positive, "mass per length");
  }
  s.omega_h = r.number("omega_h", std::nullopt, Check::Positive, "uncoupled plunge frequency, rad/s");
  s.omega_theta = r.number("omega_theta", std::nullopt, Check::Positive, "uncoupled pitch frequency, rad/s");
  c.structural_damping =
      r.number("structural_damping", 0.0, Check::NonNegative, "zeta_s, fraction of critical");
  if (const Value* a = r.take("airfoil"))
    c.airfoil = read_airfoil(a, r.path() + ".airfoil", r.location(), cache, d, files, false);
  else
    c.airfoil = aero::Airfoil{};  // flat plate: 2 pi, x_ac = 1/4
  // the section is its own chord: c = 2b
  c.wing.chord = 2.0 * s.semichord;
  c.wing.elastic_axis = s.elastic_axis;
  r.finish();
}

void read_aero(MapReader& r, stability::AeroOptions& a) {
  const std::string m = r.choice("model", std::string("leishman"), {"leishman", "wagner", "quasi_steady"});
  a.model = m == "wagner" ? AeroModel::Wagner
            : m == "quasi_steady" ? AeroModel::QuasiSteady
                                  : AeroModel::Leishman;
  const std::string p = r.choice("pitch_rate_moment", std::string("unblown"), {"unblown", "table"});
  a.pitch_rate_moment = p == "table" ? stability::PitchRateMoment::Table : stability::PitchRateMoment::Unblown;
  const std::string l = r.choice("low_mach", std::string("error"), {"error", "incompressible"});
  a.low_mach = l == "incompressible" ? stability::LowMachPolicy::Incompressible
                                     : stability::LowMachPolicy::Error;
  auto& k = a.coefficients;
  const std::pair<const char*, double*> fields[] = {
      {"A1", &k.A1}, {"b1", &k.b1}, {"A2", &k.A2}, {"b2", &k.b2}, {"A3", &k.A3}, {"b3", &k.b3},
      {"A4", &k.A4}, {"b4", &k.b4}, {"A5", &k.A5}, {"b5", &k.b5}, {"kappa", &k.kappa}};
  for (const auto& [name, target] : fields) {
    const bool time_constant = name[0] == 'b' || std::string(name) == "kappa";
    *target = r.number(name, *target, time_constant ? Check::Positive : Check::Any,
                       time_constant ? "indicial time constant or factor, > 0" : "indicial amplitude");
  }
  r.finish();
}

void read_analysis(MapReader& r, stability::CaseDefinition& c, Diagnostics& d) {
  c.elastic_modes = r.integer("elastic_modes", 3, 1, kMaxElasticModes, "retained elastic modes");
  const std::string m = r.choice("structural_damping_model", std::string("threshold"), {"threshold", "modal"});
  c.damping_model = m == "modal" ? stability::StructuralDampingModel::Modal
                                 : stability::StructuralDampingModel::Threshold;
  const std::string solver = r.choice("solver", std::string("reduced"), {"reduced", "full"});
  c.solver = solver == "full" ? stability::SolverKind::Full : stability::SolverKind::Reduced;
  r.take("sensitivities");  // read with the whole case (read_sensitivities)
  MapReader t(r.take("tracking"), r.path() + ".tracking", "analysis.tracking", d, r.location());
  if (t.present()) {
    c.tracking.min_confidence =
        t.number("min_confidence", c.tracking.min_confidence, Check::NonNegative, "0 to 1");
    if (c.tracking.min_confidence > 1.0)
      d.error(t.location_of("min_confidence"), t.path() + ".min_confidence", "must be between 0 and 1");
    c.tracking.max_halvings = t.integer("max_halvings", c.tracking.max_halvings, 0, 30,
                                        "local step halvings per airspeed interval");
    t.finish();
  }
  r.finish();
}

void read_flight(MapReader& r, stability::CaseDefinition& c, Diagnostics& d) {
  const double altitude = r.number("altitude", 0.0, Check::Any, "ISA geopotential altitude");
  const double limit = kIsaMaxAltitudeMetres / units::length_to_si(c.units);
  AtmosphereState atm = isa(0.0, c.units);
  if (!std::isnan(altitude)) {
    if (altitude < 0 || altitude > limit * (1 + 1e-12))
      d.error(r.location(), r.path() + ".altitude",
              fmt::format("must be within the ISA range 0 to {} {} (20 km), got {}", limit,
                          unit_names(c.units).length, altitude));
    else
      atm = isa(altitude, c.units);
  }
  c.flight.density = r.number("density", atm.density, Check::Positive, "air density");
  c.flight.speed_of_sound = r.number("speed_of_sound", atm.speed_of_sound, Check::Positive, "speed of sound");
  c.flight.alpha_deg = r.number("alpha", 0.0, Check::Any, "wing angle of attack, degrees");
  if (const Value* v = r.take("velocity"))
    c.flight.velocities = read_velocity(*v, r.path() + ".velocity", d);
  else
    r.missing("velocity", "{start, stop, num} or a list of true airspeeds");
  r.finish();
}

/// Checks that need several sections at once.
void check_case(const Value& tree, const stability::CaseDefinition& c, Diagnostics& d) {
  const Value* vel = find_path(tree, "flight.velocity");
  const SourceLocation at = vel ? vel->location() : tree.location();
  if (!c.flight.velocities.empty() && c.flight.speed_of_sound > 0) {
    const double cos_sweep = c.support == Support::Section ? 1.0 : std::cos(c.wing.sweep);
    const double mach = c.flight.velocities.back() * cos_sweep / c.flight.speed_of_sound;
    if (mach >= aero::kMaxMach)
      d.error(at, "flight.velocity",
              fmt::format("reaches normal Mach {:.4g}; strip aerodynamics here are subsonic only "
                          "(normal Mach < {})",
                          mach, aero::kMaxMach));
  }
  if (c.airfoil.table && c.airfoil.table->alpha.size() == 1 &&
      std::abs(c.airfoil.table->alpha[0] - c.flight.alpha_deg) > 1e-9) {
    const Value* a = find_path(tree, "flight.alpha");
    d.error(a ? a->location() : tree.location(), "flight.alpha",
            fmt::format("is {} deg but airfoil table '{}' holds data at alpha = {} deg only",
                        c.flight.alpha_deg, c.airfoil.table->name, c.airfoil.table->alpha[0]));
  }
  if (c.support != Support::Section && c.wing.elements > 0) {
    const int dofs = 3 * c.wing.elements;  // elastic DOFs of either support
    if (c.elastic_modes > dofs) {
      const Value* m = find_path(tree, "analysis.elastic_modes");
      d.error(m ? m->location() : tree.location(), "analysis.elastic_modes",
              fmt::format("asks for {} modes but the mesh has only {} elastic DOFs", c.elastic_modes, dofs));
    }
  }
}

// ---- analysis.sensitivities (SENSITIVITIES.md) ---------------------------------------------------

/// Units of the parameters users differentiate most, as written in configs (CONFIG.md: angles in
/// degrees, the rest in the units of `units`); "" for a key not listed.
std::string parameter_units(const std::string& key, UnitSystem u) {
  const bool us = u == UnitSystem::US;
  const std::string L = us ? "ft" : "m", M = us ? "slug" : "kg", F = us ? "lbf" : "N";
  static const char* angles[] = {"wing.sweep", "flight.alpha"};
  for (const char* a : angles)
    if (key == a) return "deg";
  const std::map<std::string, std::string> units = {
      {"wing.semispan", L}, {"wing.chord", L}, {"wing.root_offset", L}, {"flight.altitude", L},
      {"tail.arm", L}, {"tail.area", L + "^2"}, {"wing.elastic_axis", "1"},
      {"wing.cg_offset", "1"}, {"fuselage.mass", M}, {"fuselage.pitch_inertia", M + " " + L + "^2"},
      {"wing.mass_per_length", M + "/" + L}, {"wing.inertia_per_length", M + " " + L + "^2/" + L},
      {"wing.EI", F + " " + L + "^2"}, {"wing.GJ", F + " " + L + "^2"},
      {"flight.density", M + "/" + L + "^3"}, {"flight.speed_of_sound", L + "/s"},
      {"tail.lift_slope", "1/rad"}, {"wing.airfoil.lift_slope", "1/rad"},
      {"wing.airfoil.moment_slope", "1/rad"}, {"wing.structural_damping", "1"},
      {"section.structural_damping", "1"}, {"wing.blowing.cmu", "1"},
      {"wing.blowing.cmu_mach2", "1"}, {"wing.blowing.pressure_ratio", "1"},
      {"wing.blowing.slot_height_ratio", "1"}, {"section.omega_h", "rad/s"},
      {"section.omega_theta", "rad/s"}, {"section.mass_ratio", "1"}, {"section.r2", "1"}};
  const auto it = units.find(key);
  return it == units.end() ? "" : it->second;
}

/// Relative finite-difference steps of the assembled system (SENSITIVITIES.md): parameters that
/// change the structure move the modes by Nelson's method from K' and M' of the assembled
/// matrices (rounding eps / h per entry against the truncation h^2 of a curved structure); the
/// others enter the aerodynamics only.
constexpr double kStructuralStep = 1e-4;
constexpr double kAeroStep = 1e-5;

/// The case with `key` set to `x` (and no sensitivities of its own).
std::shared_ptr<const stability::CaseDefinition> case_at(const Value& tree, const std::string& key,
                                                          double x, InputCache& cache) {
  Value t = tree;
  set_path(t, key, Value::number(x, find_path(tree, key)->location()));
  if (Value* analysis = t.find("analysis")) analysis->erase("sensitivities");
  return std::make_shared<const stability::CaseDefinition>(parse_case_config(t, cache).definition);
}

/// One parameter: a central stencil theta +- h, or a forward one (theta, theta + h, theta + 2h)
/// where theta - h is not a valid config (a bound: wing.structural_damping: 0). Throws InputError.
stability::SensitivityParameter sensitivity_parameter(const Value& tree, const std::string& key,
                                                      double theta, const stability::CaseDefinition& c,
                                                      InputCache& cache) {
  stability::SensitivityParameter p;
  p.key = key;
  p.units = parameter_units(key, c.units);
  p.value = theta;
  // The step is relative to |theta|; at theta = 0 to the parameter's own scale: 1 config unit,
  // or 1 rad for an angle in degrees (the model sees it through sines and cosines, and a step of
  // 1e-4 deg would leave its tiny change to the system at the rounding of the assembly).
  const double scale = theta != 0 ? std::abs(theta) : (p.units == "deg" ? 1.0 / units::kDegree : 1.0);
  const auto stencil = [&](double h, std::shared_ptr<const stability::CaseDefinition> plus) {
    p.step = h;
    p.stencil.clear();
    try {
      auto minus = case_at(tree, key, theta - h, cache);
      const double up = (theta + h) - theta, down = (theta - h) - theta;  // as represented
      p.stencil.push_back({up, 1.0 / (up - down), plus});
      p.stencil.push_back({down, -1.0 / (up - down), minus});
    } catch (const InputError&) {
      auto plus2 = case_at(tree, key, theta + 2 * h, cache);
      const double o1 = (theta + h) - theta, o2 = (theta + 2 * h) - theta;
      const double w1 = o2 / (o1 * (o2 - o1)), w2 = -o1 / (o2 * (o2 - o1));
      p.stencil.push_back({0.0, -(w1 + w2), nullptr});
      p.stencil.push_back({o1, w1, plus});
      p.stencil.push_back({o2, w2, plus2});
    }
  };
  // The step follows from theta + h alone (whether the parameter changes the structure): one
  // parse at the aerodynamic step decides, and is the stencil's first point when it stays.
  auto plus = case_at(tree, key, theta + kAeroStep * scale, cache);
  const bool structural = stability::structural_key(*plus) != stability::structural_key(c);
  if (structural)
    stencil(kStructuralStep * scale, case_at(tree, key, theta + kStructuralStep * scale, cache));
  else
    stencil(kAeroStep * scale, std::move(plus));
  using aero::BlowingSchedule;
  p.blowing_level = (key == "wing.blowing.cmu" && c.blowing.schedule == BlowingSchedule::ConstantCmu) ||
                    (key == "wing.blowing.cmu_mach2" && c.blowing.schedule == BlowingSchedule::ConstantPressureRatio);
  return p;
}

void read_sensitivities(const Value& tree, stability::CaseDefinition& c, InputCache& cache,
                        Diagnostics& d) {
  const Value* list = find_path(tree, "analysis.sensitivities");
  if (!list || list->is_null()) return;
  const std::string path = "analysis.sensitivities";
  if (!list->is_sequence()) {
    d.error(list->location(), path, "must be a list of numeric config keys, e.g. [wing.EI, wing.GJ]");
    return;
  }
  std::vector<std::string> seen;
  for (std::size_t i = 0; i < list->items().size(); ++i) {
    const Value& item = list->items()[i];
    const std::string at = fmt::format("{}[{}]", path, i);
    if (!item.is_scalar() || item.text().empty()) {
      d.error(item.location(), at, fmt::format("must be a config key path (wing.GJ), got {}", item.kind_name()));
      continue;
    }
    const std::string key = item.text();
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
      d.error(item.location(), at, fmt::format("'{}' is listed twice", key));
      continue;
    }
    seen.push_back(key);
    const bool discrete = key.rfind("analysis.", 0) == 0 || key.rfind("flight.velocity", 0) == 0 ||
                          key == "wing.elements" || key == "units" || key == "model";
    if (discrete) {
      d.error(item.location(), at,
              fmt::format("'{}' is not a continuous physical parameter: sensitivities are to "
                          "numeric keys of the aircraft and flight (not the mesh, the airspeed "
                          "grid or analysis options)", key));
      continue;
    }
    const Value* target = find_path(tree, key);
    const auto theta = target && target->is_scalar() && !target->quoted() ? target->as_number()
                                                                           : std::nullopt;
    if (!target) {
      d.error(item.location(), at,
              fmt::format("'{}' is not set in this case; set it explicitly to differentiate "
                          "with respect to it", key));
      continue;
    }
    if (!theta || !std::isfinite(*theta)) {
      d.error(item.location(), at, fmt::format("'{}' is {}, not a number", key,
                                               target->is_scalar() ? "'" + target->text() + "'"
                                                                   : target->kind_name()));
      continue;
    }
    try {
      c.sensitivities.push_back(sensitivity_parameter(tree, key, *theta, c, cache));
    } catch (const InputError& e) {
      const auto& problems = e.diagnostics();
      d.error(item.location(), at,
              fmt::format("'{}' = {} cannot be varied by a small step: {}", key, *theta,
                          problems.empty() ? std::string(e.what()) : problems.front().message));
    }
  }
}

}  // namespace

CaseConfig parse_case_config(const Value& tree, InputCache& cache) {
  Diagnostics d;
  CaseConfig out;
  out.tree = tree;
  auto& c = out.definition;
  MapReader top(&tree, "", "", d, tree.location());
  if (top.bad()) d.throw_if_any();

  const std::string u = top.choice("units", std::nullopt, {"US", "SI"});
  c.units = u == "SI" ? UnitSystem::SI : UnitSystem::US;
  const std::string model = top.choice("model", std::nullopt, {"aircraft", "cantilever", "section"});
  c.support = model == "aircraft" ? Support::Aircraft
              : model == "section" ? Support::Section
                                   : Support::Cantilever;
  top.text("description", "");

  MapReader flight(top.take("flight"), "flight", "flight", d, top.location());
  if (!flight.present() && !flight.bad()) top.missing("flight", "the flight condition and airspeed sweep");
  read_flight(flight, c, d);

  MapReader aero(top.take("aero"), "aero", "aero", d, top.location());
  read_aero(aero, c.aero);
  MapReader analysis(top.take("analysis"), "analysis", "analysis", d, top.location());
  read_analysis(analysis, c, d);

  if (c.support == Support::Section) {
    for (const char* k : {"wing", "fuselage", "tail"})
      if (top.has(k))
        d.error(find_path(tree, k)->location(), k,
                "not used by a section model (section: replaces wing, fuselage and tail)");
    MapReader s(top.take("section"), "section", "section", d, top.location());
    if (!s.present() && !s.bad()) top.missing("section", "the typical-section properties");
    read_section(s, c, c.flight.density, cache, d, out.referenced_files);
    c.elastic_modes = 2;
    top.take("wing");
    top.take("fuselage");
    top.take("tail");
  } else {
    if (top.has("section"))
      d.error(find_path(tree, "section")->location(), "section", "only for model: section");
    top.take("section");
    MapReader w(top.take("wing"), "wing", "wing", d, top.location());
    if (!w.present() && !w.bad()) top.missing("wing", "the wing properties");
    read_wing(w, c, cache, d, out.referenced_files);

    MapReader f(top.take("fuselage"), "fuselage", "fuselage", d, top.location());
    if (f.present()) {
      structure::FuselageProperties fp;
      fp.mass = f.number("mass", std::nullopt, Check::Positive, "whole aircraft fuselage mass");
      fp.pitch_inertia = f.number("pitch_inertia", std::nullopt, Check::Positive, "about the aircraft CG");
      f.finish();
      if (c.support == Support::Aircraft) c.fuselage = fp;
    } else if (c.support == Support::Aircraft && !f.bad()) {
      top.missing("fuselage", "an aircraft needs {mass, pitch_inertia}");
    }
    MapReader t(top.take("tail"), "tail", "tail", d, top.location());
    if (t.present()) {
      aero::TailProperties tp;
      tp.area = t.number("area", std::nullopt, Check::Positive, "whole horizontal tail area");
      tp.arm = t.number("arm", std::nullopt, Check::Any, "aft of the aircraft CG");
      tp.lift_slope = t.number("lift_slope", std::nullopt, Check::Positive, "per rad");
      t.finish();
      if (c.support == Support::Aircraft) c.tail = tp;
    }
  }
  top.finish();
  if (d.empty()) check_case(tree, c, d);
  if (d.empty()) read_sensitivities(tree, c, cache, d);
  d.throw_if_any();
  return out;
}

// ---- airfoil table files -------------------------------------------------------------------

namespace {

std::vector<double> read_grid(MapReader& r, const std::string& key, Diagnostics& d) {
  std::vector<double> grid;
  const Value* v = r.take(key);
  if (!v) {
    r.missing(key, "a strictly increasing list");
    return grid;
  }
  if (v->is_scalar()) {
    grid.push_back(MapReader::checked_number(*v, key, Check::Any, "grid value", d));
    return grid;
  }
  if (!v->is_sequence()) {
    d.error(v->location(), key, "must be a list of numbers");
    return grid;
  }
  for (std::size_t i = 0; i < v->items().size(); ++i)
    grid.push_back(MapReader::checked_number(v->items()[i], fmt::format("{}[{}]", key, i),
                                             Check::Any, "grid value", d));
  return grid;
}

/// Flatten a nested list of `dims` levels with the given sizes.
void read_cells(const Value& v, const std::string& path, const std::vector<std::size_t>& sizes,
                std::size_t level, std::vector<double>& out, Diagnostics& d) {
  if (!v.is_sequence() || v.items().size() != sizes[level]) {
    d.error(v.location(), path,
            fmt::format("must be a list of {} {}", sizes[level],
                        level + 1 == sizes.size() ? "numbers" : "rows"));
    return;
  }
  for (std::size_t i = 0; i < v.items().size(); ++i) {
    const std::string p = fmt::format("{}[{}]", path, i);
    if (level + 1 == sizes.size()) {
      const auto x = v.items()[i].as_number();
      if (!x || !std::isfinite(*x)) {
        d.error(v.items()[i].location(), p, "must be a finite number");
        out.push_back(std::nan(""));
      } else {
        out.push_back(*x);
      }
    } else {
      read_cells(v.items()[i], p, sizes, level + 1, out, d);
    }
  }
}

}  // namespace

std::shared_ptr<const aero::AirfoilTable> parse_airfoil_table(const Value& tree, Diagnostics& d) {
  const std::size_t before = d.list().size();
  auto t = std::make_shared<aero::AirfoilTable>();
  MapReader r(&tree, "", "airfoil_table", d, tree.location());
  if (r.bad()) return nullptr;
  t->name = r.text("airfoil_table", "");
  if (t->name.empty()) r.missing("airfoil_table", "the table's name");
  t->description = r.text("description", "");
  t->source = r.text("source", "");
  r.take("units");  // free-form documentation
  const std::string e = r.choice("extrapolation", std::string("error"), {"error", "clamp"});
  t->extrapolation = e == "clamp" ? aero::Extrapolation::Clamp : aero::Extrapolation::Error;
  const std::string i = r.choice("interpolation", std::string("bilinear"), {"bilinear", "monotone"});
  t->interpolation = i == "monotone" ? aero::Interpolation::Monotone : aero::Interpolation::Bilinear;
  t->alpha = read_grid(r, "alpha", d);
  t->mach = read_grid(r, "mach", d);
  t->cmu = read_grid(r, "cmu", d);
  const bool three_d = t->alpha.size() > 1;
  const bool grids_ok = d.list().size() == before;  // cells are checked against valid grids
  std::vector<std::size_t> sizes;
  if (three_d) sizes.push_back(t->alpha.size());
  sizes.push_back(t->mach.size());
  sizes.push_back(t->cmu.size());
  for (const char* column : {"lift_slope", "moment_slope"}) {
    const Value* v = r.take(column);
    auto& out = std::string(column) == "lift_slope" ? t->lift_slope : t->moment_slope;
    if (!v) r.missing(column, three_d ? "[alpha][mach][cmu] per rad" : "[mach][cmu] per rad");
    else if (grids_ok) read_cells(*v, column, sizes, 0, out, d);
  }
  r.finish();
  if (d.list().size() == before)
    for (const auto& problem : t->problems()) {
      // Problems name their grid or column first ("mach grid is not ..."): point at it.
      const std::string key = problem.substr(0, problem.find(' '));
      const Value* at = tree.find(key);
      d.error(at ? at->location() : tree.location(), at ? key : "", problem);
    }
  return d.list().size() == before ? t : nullptr;
}

std::string InputCache::content_hash(const std::string& path) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = hashes_.find(path);
    if (it != hashes_.end()) return it->second;
  }
  std::string text;
  try {
    text = read_file(path, kMaxInputFileBytes);  // the table is parsed next, with this limit
  } catch (const IoError& e) {
    throw InputError(Diagnostic{path, 0, 0, "", e.what()});
  }
  const std::string hash = sha256_hex(text);
  std::lock_guard<std::mutex> lock(mutex_);
  hashes_[path] = hash;
  return hash;
}

// ---- the parsed-table cache (docs/CONFIG.md) --------------------------------------------------

namespace {

// yaml-cpp takes ~150 ms for the 387 kB CC17 table, which is most of what a small run costs:
// valid tables are kept parsed, in a per-user folder, under the SHA-256 of their YAML. A cache
// file is <aero::encode_table bytes><64 hex: the YAML's hash><64 hex: SHA-256 of all before>;
// anything else under the name (damaged, foreign, another format version) is ignored and
// rewritten. It holds only tables that passed every check, so errors are always reported from
// the YAML, located. Writing it is best effort (a read-only or full home folder just means the
// YAML is parsed each time).
constexpr std::size_t kMaxTableCacheBytes = std::size_t{64} << 20;
// Bump when parse_airfoil_table changes what a YAML table means (a default, a key): the tables
// cached by earlier versions are then not used.
constexpr int kTableParserVersion = 1;

std::string table_cache_file(const std::string& folder, const std::string& hash) {
  return fmt::format("{}/{}.p{}.table", folder, hash, kTableParserVersion);
}

std::string table_cache_folder() {
  if (const char* dir = std::getenv("CCFLUTTER_TABLE_CACHE")) return dir;  // "" turns it off
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg == '/')
    return std::string(xdg) + "/ccflutter/airfoil-tables";
  if (const char* home = std::getenv("HOME"); home && *home == '/')
    return std::string(home) + "/.cache/ccflutter/airfoil-tables";
  return "";
}

/// The cached table of YAML `hash`, read into `bytes` (the YAML text's buffer: its pages are
/// touched already, and a fresh page costs more than reading into it, issue 14). `bytes` is
/// left as it was when there is no cache file; otherwise its content is lost.
std::shared_ptr<const aero::AirfoilTable> cached_table(const std::string& folder,
                                                       const std::string& hash, std::string& bytes,
                                                       bool& overwritten) {
  overwritten = false;
  if (folder.empty()) return nullptr;
  try {
    const io::ReadableFile file(table_cache_file(folder, hash));
    if (file.size() > kMaxTableCacheBytes) return nullptr;
    overwritten = true;
    bytes.resize(static_cast<std::size_t>(file.size()));
    file.read_at(0, bytes.data(), bytes.size());
    if (bytes.size() < 128) return nullptr;
    const std::string_view body(bytes.data(), bytes.size() - 128);
    if (std::string_view(bytes).substr(bytes.size() - 128, 64) != hash ||
        std::string_view(bytes).substr(bytes.size() - 64) !=
            sha256_of(std::string_view(bytes).substr(0, bytes.size() - 64)))
      return nullptr;
    auto table = aero::decode_table(body);
    if (!table || !table->problems().empty()) return nullptr;
    return std::make_shared<const aero::AirfoilTable>(std::move(*table));
  } catch (const std::exception&) {
    return nullptr;  // missing, not a regular file, unreadable: parse the YAML
  }
}

void store_table(const std::string& folder, const std::string& hash, const aero::AirfoilTable& t) {
  if (folder.empty()) return;
  try {
    std::error_code ec;
    fs::create_directories(folder, ec);
    std::string bytes = aero::encode_table(t) + hash;
    bytes += sha256_hex(bytes);
    io::write_file_atomically(table_cache_file(folder, hash), bytes, io::Durability::Sealed);
  } catch (const std::exception&) {
    // best effort (see above)
  }
}

}  // namespace

std::shared_ptr<const aero::AirfoilTable> InputCache::airfoil_table(const std::string& path,
                                                                    Diagnostics& diag) {
  // The file is read once: what is hashed (the case key) is what is parsed.
  std::string text, hash;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (const auto it = hashes_.find(path); it != hashes_.end()) {
      hash = it->second;
      if (const auto t = tables_.find(hash); t != tables_.end()) return t->second;
    }
  }
  // Reads the YAML and records the hash of its text (false: unreadable, the problem in diag).
  const auto read_and_hash = [&] {
    try {
      text = read_input_text(path);
    } catch (const InputError& e) {
      diag.append(e.diagnostics());
      return false;
    }
    hash = sha256_hex(text);
    std::lock_guard<std::mutex> lock(mutex_);
    hashes_[path] = hash;
    return true;
  };
  if (!read_and_hash()) return nullptr;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (const auto t = tables_.find(hash); t != tables_.end()) return t->second;
  }
  const std::string folder = table_cache_folder();
  bool overwritten = false;
  std::shared_ptr<const aero::AirfoilTable> table = cached_table(folder, hash, text, overwritten);
  // a damaged or foreign cache file: the YAML again, and the hash of what is parsed
  if (!table && overwritten && !read_and_hash()) return nullptr;
  if (!table) {
    try {
      Diagnostics local;
      table = parse_airfoil_table(parse_yaml(text, path), local);
      diag.append(local.list());
    } catch (const InputError& e) {
      diag.append(e.diagnostics());
      return nullptr;
    }
    if (table) store_table(folder, hash, *table);
  }
  if (table) {
    std::lock_guard<std::mutex> lock(mutex_);
    tables_[hash] = table;
  }
  return table;
}

}  // namespace ccflutter::study
