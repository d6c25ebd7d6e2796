#include "ccflutter/study/study.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "ccflutter/study/adaptive.hpp"
#include "ccflutter/study/config.hpp"

namespace ccflutter::study {

namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kStudyKeys = {"study", "description", "base", "set", "sweep",
                                             "search", "refine"};
const std::vector<std::string> kGroupKinds = {"product", "zip"};

bool contains(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

/// `key=value`, the value parsed as YAML located at "--set key=value".
std::pair<std::string, Value> parse_assignment(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(Diagnostic{"", 0, 0, "--set",
                                fmt::format("'{}' must have the form key.path=value", assignment)});
  const std::string key = assignment.substr(0, eq);
  if (key.front() == '.' || key.back() == '.' || key.find("..") != std::string::npos)
    throw InputError(Diagnostic{"", 0, 0, "--set",
                                fmt::format("'{}': the key path '{}' has an empty part; write "
                                            "keys joined by single dots, e.g. wing.chord=3",
                                            assignment, key)});
  Value v = parse_yaml(assignment.substr(eq + 1), "--set " + assignment);
  // The origin "--set ..." is not a file a path could be relative to: use the working directory.
  const bool is_file_key = key == "file" || (key.size() > 5 && key.rfind(".file") == key.size() - 5);
  if (is_file_key && v.is_scalar() && !v.text().empty() && fs::path(v.text()).is_relative())
    v = Value::scalar(fs::absolute(v.text()).lexically_normal().string(), v.location(), v.quoted());
  return {key, std::move(v)};
}

}  // namespace

void apply_set(Value& tree, const std::string& assignment) {
  auto [key, v] = parse_assignment(assignment);
  set_path(tree, key, std::move(v));
}

// ---- layering ------------------------------------------------------------------------------

void merge_layer(Value& base, const Value& over) {
  if (!base.is_map() || !over.is_map()) {
    base = over;
    return;
  }
  for (const auto& e : over.entries()) {
    if (e.value.is_null()) {
      base.erase(e.key);
      continue;
    }
    Value* existing = base.find(e.key);
    if (!e.value.is_map()) {
      base.set(e.key, e.value, e.key_location);
      continue;
    }
    // Recurse even into a new map, so that nulls inside it are dropped too.
    if (!existing || !existing->is_map()) {
      base.set(e.key, Value::map(e.value.location()), e.key_location);
      existing = base.find(e.key);
    }
    merge_layer(*existing, e.value);
  }
}

void apply_set_map(Value& tree, const Value& set_map, const std::string& prefix) {
  for (const auto& e : set_map.entries()) {
    const std::string path = key_path(prefix, e.key);
    const Value& v = e.value;
    if (v.is_map() && !v.entries().empty()) {
      apply_set_map(tree, v, path);
      continue;
    }
    if (v.is_map()) {  // `key: {}` makes sure the map exists, like a merge of nothing
      const Value* existing = find_path(tree, path);
      if (existing && existing->is_map()) continue;
    }
    set_path(tree, path, v);
  }
}

// ---- study-level keys ----------------------------------------------------------------------

namespace {

/// The study name names files (results/<name>.h5, the cache manifest <name>.tsv): it must be a
/// name, not a path. "" if it is one.
std::string study_name_problem(const std::string& name) {
  constexpr std::size_t kMaxName = 200;  // the file names add suffixes; NAME_MAX is 255
  const bool control = std::any_of(name.begin(), name.end(), [](char ch) {
    return static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f;
  });
  if (name.find('/') == std::string::npos && name.find('\\') == std::string::npos && !control &&
      name.front() != '.' && name.size() <= kMaxName)
    return "";
  return fmt::format("'{}' must be a name, not a path: it names the files results/<name>.h5 and "
                     "the cache manifest; no '/', '\\' or control characters, not starting with "
                     "'.', at most {} bytes",
                     name.size() > 80 ? name.substr(0, 80) + "..." : name, kMaxName);
}

void check_study_keys(const Value& tree, Diagnostics& d) {
  for (const auto& e : tree.entries()) {
    if (contains(kStudyKeys, e.key)) continue;
    std::string hint;
    if (contains(allowed_keys(""), e.key))
      hint = fmt::format("'{}' is a config key: in a study put it under set: or in a base file; ",
                         e.key);
    else if (const auto guess = did_you_mean(e.key, kStudyKeys); !guess.empty())
      hint = fmt::format("did you mean '{}'? ", guess);
    d.error(e.key_location, e.key,
            fmt::format("unknown study key; {}allowed: {}", hint, fmt::join(kStudyKeys, ", ")));
  }
  const Value* name = tree.find("study");
  if (!name->is_scalar() || name->text().empty())
    d.error(name->location(), "study", fmt::format("must be the study name, got {}", name->kind_name()));
  else if (const std::string why = study_name_problem(name->text()); !why.empty())
    d.error(name->location(), "study", why);
  if (const Value* x = tree.find("description"); x && !x->is_scalar() && !x->is_null())
    d.error(x->location(), "description", fmt::format("must be text, got {}", x->kind_name()));
  if (const Value* x = tree.find("set"); x && !x->is_map() && !x->is_null())
    d.error(x->location(), "set",
            fmt::format("must be a map of key.path: value, got {}", x->kind_name()));
}

// ---- keys with no value -------------------------------------------------------------------

void report_unknown_null_key(const std::string& path, const SourceLocation& at, Diagnostics& d) {
  const std::string key = path.substr(path.rfind('.') == std::string::npos ? 0 : path.rfind('.') + 1);
  const bool digits = !key.empty() && key.find_first_not_of("0123456789") == std::string::npos;
  if (digits) {
    d.error(at, path,
            fmt::format("unknown key '{}' with no value: in a flow map {{...}} a comma separates "
                        "entries, so 'chord: 1,{}' is chord 1 and a key {}; write decimals with a "
                        "point (1.{})",
                        key, key, key, key));
    return;
  }
  const auto dot = path.rfind('.');
  const auto allowed = allowed_keys_under(dot == std::string::npos ? "" : path.substr(0, dot));
  const std::string guess = did_you_mean(key, allowed);
  d.error(at, path,
          fmt::format("unknown key (with no value, which would remove a key: there is no such "
                      "key){}{}",
                      guess.empty() ? "" : fmt::format("; did you mean '{}'?", guess),
                      allowed.empty() ? "" : fmt::format(" allowed here: {}", fmt::join(allowed, ", "))));
}

/// A --set override with a null value removes a key: it must be a config key.
void check_override_key(const std::string& key, const Value& v, Diagnostics& d) {
  if (v.is_null() && !is_config_key(key)) report_unknown_null_key(key, v.location(), d);
}

/// A key whose value is null removes that key when layered (a base's `tail: ~`), so it never
/// reaches validation: one that names no config key is reported here instead (`colour: ~`, or
/// `{chord: 1,5}`, where the comma makes a key `5`). `dotted`: keys may be dotted paths (set:).
void check_null_keys(const Value& map, const std::string& prefix, Diagnostics& d, bool dotted) {
  for (const auto& e : map.entries()) {
    const std::string path = key_path(prefix, e.key);
    if (!dotted && e.key.find('.') != std::string::npos) {  // no such key in a config file
      if (e.value.is_null()) report_unknown_null_key(path, e.key_location, d);
      continue;
    }
    if (e.value.is_map()) {
      if (dotted || is_config_key(path)) check_null_keys(e.value, path, d, dotted);
      continue;
    }
    if (!e.value.is_null() || is_config_key(path)) continue;
    report_unknown_null_key(path, e.key_location, d);
  }
}

// ---- base files ----------------------------------------------------------------------------

/// Loads files with their base chains; the stack of files being resolved detects cycles.
class Resolver {
 public:
  Resolver(Diagnostics& d, std::vector<std::string>* files) : d_(d), files_(files) {}

  /// The top file of a chain (errors in reading it propagate as they are); `text` receives
  /// what was read.
  Value load_top(const std::string& path, std::string* text = nullptr) {
    Value tree = load_yaml_file(path, text);
    record(path);
    return tree;
  }

  /// Resolve a file's layers (bases, then its own keys or its `set:`).
  Value layers(const Value& tree, const std::string& path) {
    if (tree.is_null()) return Value::map(tree.location());
    if (!tree.is_map()) {
      d_.error(tree.location(), "",
               fmt::format("a config or study file must be a map of keys, got {}", tree.kind_name()));
      return Value::map(tree.location());
    }
    chain_.push_back({path, identity(path)});
    Value out = tree.find("study") ? study_layers(tree) : config_layers(tree);
    chain_.pop_back();
    out.set_location(tree.location());  // top-level problems point at the file that was asked for
    return out;
  }

  /// Merge of the files named by a `base:` value (a path or a list of paths), in order.
  Value bases(const Value* base) {
    Value out = Value::map();
    if (!base || base->is_null()) return out;
    if (base->is_scalar()) {
      merge_layer(out, load_base(*base));
    } else if (base->is_sequence()) {
      for (std::size_t i = 0; i < base->items().size(); ++i) {
        const Value& item = base->items()[i];
        if (item.is_scalar()) merge_layer(out, load_base(item));
        else d_.error(item.location(), fmt::format("base[{}]", i), "must be a file path");
      }
    } else {
      d_.error(base->location(), "base",
               fmt::format("must be a file path or a list of file paths, got {}", base->kind_name()));
    }
    return out;
  }

 private:
  struct Link {
    std::string shown, id;
  };

  static std::string identity(const std::string& path) {
    std::error_code ec;
    const fs::path p = fs::weakly_canonical(path, ec);
    return ec ? fs::path(path).lexically_normal().string() : p.string();
  }

  void record(const std::string& path) {
    if (files_ && !contains(*files_, path)) files_->push_back(path);
  }

  Value study_layers(const Value& tree) {
    check_study_keys(tree, d_);
    if (const Value* s = tree.find("sweep"); s && !s->is_null() && chain_.size() > 1)
      d_.error(s->location(), "sweep",
               "a study used as a base gives one config and cannot sweep; sweep in the top study");
    for (const char* adaptive : {"search", "refine"})
      if (const Value* s = tree.find(adaptive); s && !s->is_null() && chain_.size() > 1)
        d_.error(s->location(), adaptive,
                 fmt::format("a study used as a base gives one config; put {}: in the top study",
                             adaptive));
    Value out = bases(tree.find("base"));
    if (const Value* s = tree.find("set"); s && s->is_map()) {
      check_null_keys(*s, "", d_, true);
      apply_set_map(out, *s);
    }
    return out;
  }

  Value config_layers(const Value& tree) {
    Value out = bases(tree.find("base"));
    Value own = tree;
    own.erase("base");
    check_null_keys(own, "", d_, false);
    merge_layer(out, own);
    return out;
  }

  Value load_base(const Value& name) {
    const std::string path = resolve_relative(name.text(), name.location());
    const std::string id = identity(path);
    const auto loop = std::find_if(chain_.begin(), chain_.end(), [&](const Link& l) { return l.id == id; });
    if (loop != chain_.end()) {
      std::vector<std::string> shown;
      for (auto it = loop; it != chain_.end(); ++it) shown.push_back(it->shown);
      shown.push_back(path);
      d_.error(name.location(), "base", fmt::format("cycle of base files: {}", fmt::join(shown, " -> ")));
      return Value::map();
    }
    if (const std::string problem = input_file_problem("base file", name.text(), path);
        !problem.empty()) {
      d_.error(name.location(), "base", problem);
      return Value::map();
    }
    try {
      return layers(load_top(path), path);
    } catch (const InputError& e) {
      d_.append(e.diagnostics());
      return Value::map();
    }
  }

  Diagnostics& d_;
  std::vector<std::string>* files_;
  std::vector<Link> chain_;
};

// ---- sweeps --------------------------------------------------------------------------------

struct Axis {
  std::string key;
  SourceLocation key_location;
  std::vector<Value> values;
};

struct Group {
  bool zip = false;
  std::vector<Axis> axes;
  std::vector<std::string> labels;  ///< zip only; empty = unlabelled
  SourceLocation location;

  /// Cases of this group alone (as a double: a product may be astronomically large).
  double size() const {
    if (zip) return axes.empty() ? 0.0 : static_cast<double>(axes.front().values.size());
    double n = 1;
    for (const auto& a : axes) n *= static_cast<double>(a.values.size());
    return n;
  }
};

/// `num` points from start to stop inclusive, the last exactly `stop` (the same arithmetic as
/// the airspeed range of a config, so a swept range and flight.velocity agree).
std::vector<Value> linspace(double start, double stop, int num, const SourceLocation& at) {
  std::vector<Value> out;
  for (int i = 0; i < num; ++i) {
    const double x = i == 0 ? start : i == num - 1 ? stop : start + (stop - start) * i / (num - 1);
    out.push_back(Value::number(x, at));
  }
  return out;
}

std::optional<std::vector<Value>> read_range(const Value& spec, const std::string& path,
                                             Diagnostics& d) {
  const std::vector<std::string> keys = {"start", "stop", "num"};
  bool ok = true;
  for (const auto& e : spec.entries())
    if (!contains(keys, e.key)) {
      const auto guess = did_you_mean(e.key, keys);
      d.error(e.key_location, key_path(path, e.key),
              fmt::format("unknown key; {}a range is {{start, stop, num}}",
                          guess.empty() ? "" : fmt::format("did you mean '{}'? ", guess)));
      ok = false;
    }
  std::optional<double> bounds[2];
  for (int i = 0; i < 2; ++i) {
    const Value* x = spec.find(keys[i]);
    if (x) bounds[i] = x->as_number();
    if (!bounds[i] || !std::isfinite(*bounds[i])) {
      d.error(x ? x->location() : spec.location(), key_path(path, keys[i]),
              x ? fmt::format("must be a finite number, got {}", x->kind_name())
                : "missing; a range is {start, stop, num}");
      ok = false;
    }
  }
  const Value* num = spec.find("num");
  const auto n = num ? num->as_number() : std::nullopt;
  if (!n || *n != std::floor(*n) || *n < 1 || *n > static_cast<double>(kMaxCases)) {
    d.error(num ? num->location() : spec.location(), key_path(path, "num"),
            fmt::format("must be a whole number from 1 to {}, got {}", kMaxCases,
                        !num ? "nothing" : num->is_scalar() ? num->text() : num->kind_name()));
    ok = false;
  }
  if (!ok) return std::nullopt;
  return linspace(*bounds[0], *bounds[1], static_cast<int>(*n), spec.location());
}

/// The values of one swept key: a list, or a range {start, stop, num}.
std::optional<std::vector<Value>> read_values(const Value& spec, const std::string& path,
                                              Diagnostics& d) {
  if (spec.is_map()) return read_range(spec, path, d);
  if (!spec.is_sequence()) {
    d.error(spec.location(), path,
            fmt::format("must be a list of values or a range {{start, stop, num}}, got {}",
                        spec.kind_name()));
    return std::nullopt;
  }
  if (spec.items().empty()) {
    d.error(spec.location(), path, "an empty list gives no cases; list at least one value");
    return std::nullopt;
  }
  return spec.items();
}

bool check_group_map(const Value& v, const std::string& path, Diagnostics& d) {
  if (v.is_map() && !v.entries().empty()) return true;
  d.error(v.location(), path,
          fmt::format("must be a map of key.path: values, got {}",
                      v.is_map() ? "an empty map" : v.kind_name()));
  return false;
}

std::optional<Group> read_product(const Value& v, const std::string& path, Diagnostics& d) {
  if (!check_group_map(v, path, d)) return std::nullopt;
  Group g;
  g.location = v.location();
  bool ok = true;
  for (const auto& e : v.entries()) {
    if (e.key == "label") {
      d.error(e.key_location, key_path(path, e.key),
              "label names zipped cases and is allowed in zip only");
      ok = false;
    } else if (auto values = read_values(e.value, key_path(path, e.key), d)) {
      g.axes.push_back({e.key, e.key_location, std::move(*values)});
    } else {
      ok = false;
    }
  }
  return ok ? std::optional<Group>(std::move(g)) : std::nullopt;
}

bool read_labels(const Value& v, const std::string& path, Group& g, Diagnostics& d) {
  if (!v.is_sequence()) {
    d.error(v.location(), path, fmt::format("must be a list of case names, got {}", v.kind_name()));
    return false;
  }
  for (const auto& item : v.items()) {
    if (!item.is_scalar()) {
      d.error(item.location(), path, fmt::format("must be a case name, got {}", item.kind_name()));
      return false;
    }
    g.labels.push_back(item.text());
  }
  return true;
}

bool check_zip_lengths(const Group& g, const std::string& path, Diagnostics& d) {
  std::vector<std::string> lengths;
  bool equal = true;
  const std::size_t n = g.axes.front().values.size();
  for (const auto& a : g.axes) {
    lengths.push_back(fmt::format("{} has {}", a.key, a.values.size()));
    equal = equal && a.values.size() == n;
  }
  if (!g.labels.empty()) {
    lengths.push_back(fmt::format("label has {}", g.labels.size()));
    equal = equal && g.labels.size() == n;
  }
  if (!equal)
    d.error(g.location, path, fmt::format("zip lists must have equal lengths: {}", fmt::join(lengths, ", ")));
  return equal;
}

std::optional<Group> read_zip(const Value& v, const std::string& path, Diagnostics& d) {
  if (!check_group_map(v, path, d)) return std::nullopt;
  Group g;
  g.zip = true;
  g.location = v.location();
  bool ok = true;
  for (const auto& e : v.entries()) {
    if (e.key == "label") ok = read_labels(e.value, key_path(path, e.key), g, d) && ok;
    else if (auto values = read_values(e.value, key_path(path, e.key), d))
      g.axes.push_back({e.key, e.key_location, std::move(*values)});
    else ok = false;
  }
  if (ok && g.axes.empty()) {
    d.error(v.location(), path, "a zip needs at least one key besides label");
    ok = false;
  }
  if (!ok || !check_zip_lengths(g, path, d)) return std::nullopt;
  return g;
}

/// One `{product: ..., zip: ...}` map: its groups in written order.
void read_group_map(const Value& v, const std::string& path, std::vector<Group>& groups,
                    Diagnostics& d) {
  if (!v.is_map()) {
    d.error(v.location(), path,
            fmt::format("must be a map {{product: ..., zip: ...}}, got {}", v.kind_name()));
    return;
  }
  for (const auto& e : v.entries()) {
    std::optional<Group> g;
    if (e.key == "product") {
      g = read_product(e.value, key_path(path, e.key), d);
    } else if (e.key == "zip") {
      g = read_zip(e.value, key_path(path, e.key), d);
    } else {
      const auto guess = did_you_mean(e.key, kGroupKinds);
      d.error(e.key_location, key_path(path, e.key),
              fmt::format("unknown sweep group; {}allowed: product, zip",
                          guess.empty() ? "" : fmt::format("did you mean '{}'? ", guess)));
    }
    if (g) groups.push_back(std::move(*g));
  }
}

std::vector<Group> read_sweep(const Value* sweep, Diagnostics& d) {
  std::vector<Group> groups;
  if (!sweep || sweep->is_null()) return groups;
  if (sweep->is_sequence()) {
    for (std::size_t i = 0; i < sweep->items().size(); ++i)
      read_group_map(sweep->items()[i], fmt::format("sweep[{}]", i), groups, d);
  } else {
    read_group_map(*sweep, "sweep", groups, d);
  }
  std::set<std::string> seen;
  for (const auto& g : groups)
    for (const auto& a : g.axes)
      if (!seen.insert(a.key).second)
        d.error(a.key_location, a.key, "is swept twice; sweep each key in one group only");
  return groups;
}

// ---- expansion -----------------------------------------------------------------------------

/// One "loop" of the expansion: a product axis, or a whole zip group (axis = -1).
struct Digit {
  const Group* group;
  int axis;
  std::size_t size;
};

std::vector<Digit> digits_of(const std::vector<Group>& groups) {
  std::vector<Digit> digits;
  for (const auto& g : groups) {
    if (g.zip) {
      digits.push_back({&g, -1, g.axes.front().values.size()});
      continue;
    }
    for (std::size_t a = 0; a < g.axes.size(); ++a)
      digits.push_back({&g, static_cast<int>(a), g.axes[a].values.size()});
  }
  return digits;
}

/// The last `n` dot-separated parts of `key` (all of it if it has fewer).
std::string key_suffix(const std::string& key, std::size_t n) {
  std::size_t start = key.size();
  for (std::size_t i = 0; i < n; ++i) {
    const auto dot = start == 0 ? std::string::npos : key.rfind('.', start - 1);
    if (dot == std::string::npos) return key;
    start = dot;
  }
  return key.substr(start + 1);
}

/// Shortest dotted suffix of each key that no other key shares ("wing.sweep" -> "sweep").
std::vector<std::string> short_names(const std::vector<std::string>& keys) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const auto depth = static_cast<std::size_t>(std::count(keys[i].begin(), keys[i].end(), '.'));
    std::string name = keys[i];
    for (std::size_t n = 1; n <= depth; ++n) {
      const std::string s = key_suffix(keys[i], n);
      bool shared = false;
      for (std::size_t j = 0; j < keys.size(); ++j)
        shared = shared || (j != i && key_suffix(keys[j], n) == s);
      if (!shared) {
        name = s;
        break;
      }
    }
    out.push_back(name);
  }
  return out;
}

/// A value as it appears in a case id: numbers in shortest form, text as written, anything
/// else by its 1-based position in the list.
std::string id_text(const Value& v, std::size_t position) {
  if (const auto x = v.as_number()) return format_number(*x);
  if (v.is_scalar()) return v.text();
  if (v.is_null()) return "null";
  return fmt::format("v{}", position + 1);
}

class Expander {
 public:
  Expander(const std::vector<Group>& groups, const Value& base,
           const std::vector<std::pair<std::string, Value>>& overrides)
      : digits_(digits_of(groups)), base_(base), overrides_(overrides) {
    std::vector<std::string> keys;
    for (const auto& dg : digits_)
      for_axes(dg, [&](const Axis& a) {
        if (dg.size > 1 && !(dg.axis < 0 && !dg.group->labels.empty())) keys.push_back(a.key);
      });
    const auto names = short_names(keys);
    for (std::size_t i = 0; i < keys.size(); ++i) id_names_[keys[i]] = names[i];
  }

  std::size_t count() const {
    std::size_t n = 1;
    for (const auto& dg : digits_) n *= dg.size;
    return n;
  }

  /// Case `index` (0-based): the last digit varies fastest.
  StudyCase make(std::size_t index) const {
    std::vector<std::size_t> at(digits_.size());
    for (std::size_t k = digits_.size(); k-- > 0;) {
      at[k] = index % digits_[k].size;
      index /= digits_[k].size;
    }
    StudyCase c;
    c.tree = base_;
    std::vector<std::string> values;
    for (std::size_t k = 0; k < digits_.size(); ++k) apply_digit(digits_[k], at[k], c, values);
    for (const auto& [key, v] : overrides_) set_path(c.tree, key, v);
    // Labels first: they are the names the user chose, the swept values follow.
    std::vector<std::string> parts = c.labels;
    parts.insert(parts.end(), values.begin(), values.end());
    c.id = sanitize_id(fmt::format("{}", fmt::join(parts, "_")));
    return c;
  }

 private:
  template <class F>
  static void for_axes(const Digit& dg, F&& f) {
    if (dg.axis >= 0) f(dg.group->axes[dg.axis]);
    else
      for (const auto& a : dg.group->axes) f(a);
  }

  void apply_digit(const Digit& dg, std::size_t i, StudyCase& c,
                   std::vector<std::string>& parts) const {
    for_axes(dg, [&](const Axis& a) {
      set_path(c.tree, a.key, a.values[i]);
      c.parameters.emplace_back(a.key, a.values[i]);
      const auto name = id_names_.find(a.key);
      if (name != id_names_.end()) parts.push_back(name->second + "=" + id_text(a.values[i], i));
    });
    if (dg.axis < 0 && !dg.group->labels.empty()) c.labels.push_back(dg.group->labels[i]);
  }

  std::vector<Digit> digits_;
  const Value& base_;
  const std::vector<std::pair<std::string, Value>>& overrides_;
  std::map<std::string, std::string> id_names_;  // swept key -> its name in ids
};

std::vector<std::pair<std::string, Value>> parse_overrides(const std::vector<std::string>& sets) {
  std::vector<std::pair<std::string, Value>> out;
  for (const auto& a : sets) out.push_back(parse_assignment(a));
  return out;
}

void check_count(const std::vector<Group>& groups, const Value& sweep, Diagnostics& d) {
  double n = 1;
  for (const auto& g : groups) n *= g.size();
  if (n > static_cast<double>(kMaxCases))
    d.error(sweep.location(), "sweep",
            fmt::format("expands to {:.0f} cases, more than the limit of {}; split the study",
                        n, kMaxCases));
}

/// Whether key paths `a` and `b` overlap: equal, or one is a map holding the other.
bool overlapping(const std::string& a, const std::string& b) {
  const auto holds = [](const std::string& map, const std::string& key) {
    return key.size() > map.size() && key.compare(0, map.size(), map) == 0 && key[map.size()] == '.';
  };
  return a == b || holds(a, b) || holds(b, a);
}

/// --set must not override what the study sweeps: every case would run at the --set value while
/// its id, /study/ and summary still showed the swept one.
void check_overrides(const std::vector<std::pair<std::string, Value>>& overrides,
                     const std::vector<Group>& groups, Diagnostics& d) {
  for (const auto& [key, v] : overrides) {
    check_override_key(key, v, d);
    for (const auto& g : groups)
      for (const auto& a : g.axes)
        if (overlapping(key, a.key))
          d.error(v.location(), key,
                  fmt::format("the study sweeps '{}' ({}:{}:{}): --set cannot override a swept "
                              "key (each case would run at the --set value while its id and "
                              "/study/ show the swept one); change the sweep instead",
                              a.key, a.key_location.file_name(), a.key_location.line,
                              a.key_location.column));
  }
}

/// Nor what a search sets: every evaluation runs at the searched value, the --set one would be
/// silently ignored.
void check_search_overrides(const Value& file, const SearchSpec& search,
                            const std::vector<std::string>& sets, Diagnostics& d) {
  const Value* block = file.find("search");
  const Value* at = block ? block->find("parameter") : nullptr;
  if (!at) return;
  for (const auto& [key, v] : parse_overrides(sets))
    if (overlapping(key, search.parameter))
      d.error(v.location(), key,
              fmt::format("the study searches '{}' ({}:{}:{}): --set cannot override the searched "
                          "key (the search sets it in every evaluation); change search.range "
                          "instead",
                          search.parameter, at->location().file_name(), at->location().line,
                          at->location().column));
}

/// A swept key with a null value removes the key in those cases: it must be a config key.
void check_swept_null_keys(const std::vector<Group>& groups, Diagnostics& d) {
  for (const auto& g : groups)
    for (const auto& a : g.axes)
      if (!is_config_key(a.key) &&
          std::any_of(a.values.begin(), a.values.end(), [](const Value& x) { return x.is_null(); }))
        report_unknown_null_key(a.key, a.key_location, d);
}

void expand_study(Study& s, const Value& file, const Value& base,
                  const std::vector<std::string>& sets, Diagnostics& d) {
  const Value* sweep = file.find("sweep");
  const std::vector<Group> groups = read_sweep(sweep, d);
  if (sweep) check_count(groups, *sweep, d);
  const auto overrides = parse_overrides(sets);
  check_overrides(overrides, groups, d);
  check_swept_null_keys(groups, d);
  d.throw_if_any();
  for (const auto& g : groups)
    for (const auto& a : g.axes) s.swept_keys.push_back(a.key);
  const Expander expander(groups, base, overrides);
  const std::size_t n = expander.count();
  std::vector<std::string> ids;
  for (std::size_t i = 0; i < n; ++i) {
    s.cases.push_back(expander.make(i));
    s.cases.back().index = static_cast<int>(i);
    ids.push_back(n == 1 ? sanitize_id(s.name) : s.cases.back().id);
  }
  ids = unique_ids(ids);
  for (std::size_t i = 0; i < n; ++i) s.cases[i].id = ids[i];
}

}  // namespace

// ---- public entry points -------------------------------------------------------------------

Value resolve_config_file(const std::string& path, std::vector<std::string>* files_read) {
  Diagnostics d;
  Resolver r(d, files_read);
  Value tree = r.layers(r.load_top(path), path);
  d.throw_if_any();
  return tree;
}

std::string sanitize_id(const std::string& text) {
  std::string id;
  for (const char ch : text) {
    const bool ok = std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '.' ||
                    ch == '=' || ch == '+' || ch == '-';
    id += ok ? ch : '_';
  }
  // "" , "." and ".." are not usable HDF5 group names
  if (id.find_first_not_of('.') == std::string::npos) id = "case" + id;
  return id;
}

std::vector<std::string> unique_ids(const std::vector<std::string>& ids) {
  const std::set<std::string> natural(ids.begin(), ids.end());
  std::set<std::string> used;
  std::vector<std::string> out;
  for (const auto& id : ids) {
    std::string chosen = id;
    for (int k = 2; used.count(chosen); ++k) {
      chosen = fmt::format("{}_{}", id, k);
      if (natural.count(chosen)) chosen = id;  // someone's own id: keep looking
    }
    used.insert(chosen);
    out.push_back(chosen);
  }
  return out;
}

Study load_study(const std::string& path, const std::vector<std::string>& set_overrides) {
  Study s;
  s.path = path;
  Diagnostics d;
  Resolver r(d, &s.input_files);
  // Read once: what is parsed is what is stored (/dev/stdin or a pipe cannot be read twice).
  const Value file = r.load_top(path, &s.source_text);  // InputError if missing or unreadable
  s.name = fs::path(path).stem().string();
  if (s.name.empty() || s.name.front() == '.') s.name = "study" + s.name;
  if (!file.is_map() || !file.find("study")) {
    Value tree = r.layers(file, path);
    d.throw_if_any();
    for (const auto& [key, v] : parse_overrides(set_overrides)) {
      check_override_key(key, v, d);
      set_path(tree, key, v);
    }
    d.throw_if_any();
    StudyCase c;
    c.id = sanitize_id(s.name);
    c.tree = std::move(tree);
    s.cases.push_back(std::move(c));
    return s;
  }
  s.is_study = true;
  const Value base = r.layers(file, path);  // checks the study keys, merges bases, applies set
  if (const Value* name = file.find("study"); name->is_scalar() && !name->text().empty())
    s.name = name->text();
  if (const Value* x = file.find("description"); x && x->is_scalar()) s.description = x->text();
  expand_study(s, file, base, set_overrides, d);
  s.adaptive = read_adaptive_spec(file, s, d);  // search: / refine: (study/adaptive.hpp)
  if (s.adaptive && s.adaptive->search) check_search_overrides(file, *s.adaptive->search, set_overrides, d);
  d.throw_if_any();
  return s;
}

}  // namespace ccflutter::study
