// The `search:` and `refine:` blocks of a study file (docs/CONFIG.md).
#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "ccflutter/io/outcome_table.hpp"
#include "ccflutter/study/adaptive.hpp"

namespace ccflutter::study {

namespace adaptive_spec_impl {

const std::vector<std::string> kSearchKeys = {"parameter", "range", "scan", "scale", "outcome",
                                              "mode", "target", "tolerance", "absolute_tolerance",
                                              "max_evaluations"};
const std::vector<std::string> kRefineKeys = {"parameter", "tolerance", "absolute_tolerance",
                                              "max_evaluations"};

/// Reads one block's keys, reporting unknown and missing ones at their place.
class BlockReader {
 public:
  BlockReader(const Value& block, std::string name, const std::vector<std::string>& allowed,
              Diagnostics& d)
      : block_(block), name_(std::move(name)), d_(d) {
    for (const auto& e : block.entries())
      if (std::find(allowed.begin(), allowed.end(), e.key) == allowed.end()) {
        const auto guess = did_you_mean(e.key, allowed);
        error(e.key_location, e.key,
              fmt::format("unknown key; {}allowed: {}",
                          guess.empty() ? "" : fmt::format("did you mean '{}'? ", guess),
                          fmt::join(allowed, ", ")));
      }
  }

  const Value* find(const std::string& key) const { return block_.find(key); }
  std::string path(const std::string& key) const { return name_ + "." + key; }
  void error(const SourceLocation& at, const std::string& key, const std::string& what) {
    d_.error(at, path(key), what);
  }
  const SourceLocation& location() const { return block_.location(); }

  std::string text(const std::string& key, bool required, const std::string& what) {
    const Value* v = find(key);
    if (!v || v->is_null()) {
      if (required) error(location(), key, "missing; " + what);
      return "";
    }
    if (!v->is_scalar() || v->text().empty()) {
      error(v->location(), key, fmt::format("must be {}, got {}", what, v->kind_name()));
      return "";
    }
    return v->text();
  }

  std::optional<double> number(const std::string& key, std::optional<double> fallback,
                               const std::string& what) {
    const Value* v = find(key);
    if (!v || v->is_null()) {
      if (!fallback) error(location(), key, "missing; " + what);
      return fallback;
    }
    const auto x = v->is_scalar() && !v->quoted() ? v->as_number() : std::nullopt;
    if (!x || !std::isfinite(*x)) {
      error(v->location(), key,
            fmt::format("must be a finite number ({}), got {}", what,
                        v->is_scalar() ? "'" + v->text() + "'" : v->kind_name()));
      return std::nullopt;
    }
    return x;
  }

  int whole(const std::string& key, int fallback, int low, int high, const std::string& what) {
    const auto x = number(key, static_cast<double>(fallback), what);
    if (!x) return fallback;
    if (*x != std::floor(*x) || *x < low || *x > high) {
      error(find(key)->location(), key,
            fmt::format("must be a whole number from {} to {} ({}), got {}", low, high, what, *x));
      return fallback;
    }
    return static_cast<int>(*x);
  }

  /// tolerance (relative) and absolute_tolerance: the larger applies; absolute_tolerance alone
  /// replaces the default relative one.
  void tolerances(double& relative, double& absolute) {
    const Value* rel = find("tolerance");
    const Value* abs = find("absolute_tolerance");
    if (abs && !abs->is_null() && (!rel || rel->is_null())) {
      relative = 0;
      if (auto x = number("absolute_tolerance", absolute, "in the parameter's units")) {
        if (*x <= 0) error(abs->location(), "absolute_tolerance",
                           fmt::format("must be positive, got {}", *x));
        else absolute = *x;
      }
      return;
    }
    if (auto x = number("tolerance", relative, "relative tolerance")) {
      if (*x < 1e-10 || *x >= 1) error(find("tolerance")->location(), "tolerance",
                                       fmt::format("must be from 1e-10 to below 1, got {}", *x));
      else relative = *x;
    }
    if (auto x = number("absolute_tolerance", absolute, "in the parameter's units")) {
      if (*x < 0) error(find("absolute_tolerance")->location(), "absolute_tolerance",
                        fmt::format("must not be negative, got {}", *x));
      else absolute = *x;
    }
  }

 private:
  const Value& block_;
  std::string name_;
  Diagnostics& d_;
};

/// A dotted path naming a numeric config key (its last part a key the config allows there).
bool known_config_key(const std::string& path) {
  const auto dot = path.rfind('.');
  const std::string parent = dot == std::string::npos ? "" : path.substr(0, dot);
  const std::string last = dot == std::string::npos ? path : path.substr(dot + 1);
  const auto keys = allowed_keys(parent);
  return std::find(keys.begin(), keys.end(), last) != keys.end();
}

std::string canonical_outcome(const std::string& name) {
  if (name == "required_damping") return "required_structural_damping";
  if (name == "flutter_onset") return "flutter_onset_tas";
  if (name == "flutter_recovery") return "flutter_recovery_tas";
  if (name == "divergence_onset") return "divergence_onset_tas";
  if (name == "first_instability") return "first_instability_tas";
  return name;
}

bool is_onset_speed(const std::string& column) {
  for (const char* prefix : {"flutter_onset_", "divergence_onset_", "first_instability_",
                             "first_flutter_", "first_divergence_"})
    if (column.rfind(prefix, 0) == 0 && column.find("frequency") == std::string::npos &&
        column.find("at_sweep_start") == std::string::npos)
      return true;
  return false;
}

SearchSpec read_search(const Value& block, const std::vector<std::string>& swept, Diagnostics& d) {
  BlockReader r(block, "search", kSearchKeys, d);
  SearchSpec s;
  s.parameter = r.text("parameter", true, "the dotted config key to search, e.g. fuselage.pitch_inertia");
  if (!s.parameter.empty()) {
    const Value* v = r.find("parameter");
    if (std::find(swept.begin(), swept.end(), s.parameter) != swept.end())
      r.error(v->location(), "parameter",
              fmt::format("'{}' is swept; the search sets it, so remove it from sweep:", s.parameter));
    else if (!known_config_key(s.parameter))
      r.error(v->location(), "parameter",
              fmt::format("'{}' is not a config key (docs/CONFIG.md)", s.parameter));
  }
  const Value* range = r.find("range");
  const bool range_ok = range && range->is_sequence() && range->items().size() == 2;
  if (!range_ok) {
    r.error(range ? range->location() : r.location(), "range",
            range ? "must be a list [low, high]" : "missing; the interval to search, [low, high]");
  } else {
    std::optional<double> ends[2];
    for (int k = 0; k < 2; ++k) {
      const Value& item = range->items()[static_cast<std::size_t>(k)];
      ends[k] = item.is_scalar() && !item.quoted() ? item.as_number() : std::nullopt;
      if (!ends[k] || !std::isfinite(*ends[k]))
        r.error(item.location(), fmt::format("range[{}]", k), "must be a finite number");
    }
    if (ends[0] && ends[1]) {
      s.low = *ends[0];
      s.high = *ends[1];
      if (!(s.low < s.high))
        r.error(range->location(), "range",
                fmt::format("must be [low, high] with low < high, got [{}, {}]", s.low, s.high));
    }
  }
  s.scan = r.whole("scan", s.scan, 2, 1000, "coarse scan points, both ends included");
  const std::string scale = r.text("scale", false, "linear or log");
  if (scale == "log") s.log_scale = true;
  else if (!scale.empty() && scale != "linear")
    r.error(r.find("scale")->location(), "scale", fmt::format("must be linear or log, got '{}'", scale));
  if (s.log_scale && range_ok && s.low <= 0)
    r.error(range->location(), "range", "scale: log needs low > 0");
  s.mode = r.text("mode", false, "a mode label (1B, 2B, 1T, SP, ...)");
  const std::string outcome = r.text("outcome", true, "the outcome column to reach the target");
  s.outcome = canonical_outcome(outcome);
  if (!outcome.empty()) {
    const auto columns = s.mode.empty() ? io::case_outcome_columns() : io::mode_outcome_columns();
    if (std::find(columns.begin(), columns.end(), s.outcome) == columns.end())
      r.error(r.find("outcome")->location(), "outcome",
              fmt::format("'{}' is not a numeric column of the {} table{}; allowed: {}", outcome,
                          s.mode.empty() ? "cases" : "modes",
                          s.mode.empty() ? " (give mode: for a per-mode outcome)" : "",
                          fmt::join(columns, ", ")));
  }
  s.missing_is_above = is_onset_speed(s.outcome);
  if (auto t = r.number("target", std::nullopt, "the value of the outcome to reach")) s.target = *t;
  r.tolerances(s.tolerance, s.absolute_tolerance);
  s.max_evaluations = r.whole("max_evaluations", std::max(s.max_evaluations, s.scan + 10), 2, 10000,
                              "cases per task, the scan included");
  if (s.max_evaluations < s.scan)
    r.error(r.find("max_evaluations")->location(), "max_evaluations",
            fmt::format("must be at least scan ({})", s.scan));
  return s;
}

RefineSpec read_refine(const Value& block, const std::vector<std::string>& swept, Diagnostics& d) {
  BlockReader r(block, "refine", kRefineKeys, d);
  RefineSpec s;
  s.parameter = r.text("parameter", true, "the swept key to refine, e.g. wing.sweep");
  if (!s.parameter.empty() && std::find(swept.begin(), swept.end(), s.parameter) == swept.end())
    r.error(r.find("parameter")->location(), "parameter",
            fmt::format("'{}' is not swept; refine needs a sweep over it (swept: {})", s.parameter,
                        swept.empty() ? "none" : fmt::format("{}", fmt::join(swept, ", "))));
  r.tolerances(s.tolerance, s.absolute_tolerance);
  s.max_evaluations = r.whole("max_evaluations", s.max_evaluations, 1, 10000,
                              "refinement cases per task");
  return s;
}

}  // namespace adaptive_spec_impl

std::shared_ptr<const AdaptiveSpec> read_adaptive_spec(const Value& study_file, const Study& study,
                                                       Diagnostics& d) {
  using namespace adaptive_spec_impl;
  const auto& swept_keys = study.swept_keys;
  const Value* search = study_file.find("search");
  const Value* refine = study_file.find("refine");
  if ((!search || search->is_null()) && (!refine || refine->is_null())) return nullptr;
  auto spec = std::make_shared<AdaptiveSpec>();
  for (const auto& [name, block] : {std::pair{"search", search}, std::pair{"refine", refine}}) {
    if (!block || block->is_null()) continue;
    if (!block->is_map()) {
      d.error(block->location(), name, fmt::format("must be a map of keys, got {}", block->kind_name()));
      continue;
    }
    if (std::string(name) == "search") spec->search = read_search(*block, swept_keys, d);
    else spec->refine = read_refine(*block, swept_keys, d);
  }
  if (spec->search && spec->refine)
    d.error(refine->location(), "refine", "a study has either search: or refine:, not both");
  if (spec->refine && !spec->refine->parameter.empty())
    for (const auto& c : study.cases)
      for (const auto& [key, value] : c.parameters)
        if (key == spec->refine->parameter && !(value.is_scalar() && !value.quoted() &&
                                                value.as_number() && std::isfinite(*value.as_number()))) {
          d.error(value.location(), "refine.parameter",
                  fmt::format("refine needs numbers in the sweep of '{}'; case '{}' has {}", key,
                              c.id, value.is_scalar() ? "'" + value.text() + "'" : value.kind_name()));
          return spec;
        }
  return spec;
}

}  // namespace ccflutter::study
