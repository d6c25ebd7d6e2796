#include "ccflutter/io/compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <numeric>
#include <optional>

#include <fmt/format.h>

namespace ccflutter::io {

namespace {

using stability::CaseResult;

// Collects the rows of one case.
struct Context {
  const CompareOptions& options;
  Comparison& out;
  std::string case_id;

  void numeric(const std::string& mode, const std::string& quantity, double velocity, double a,
               double b) {
    if (values_differ(a, b, options))
      out.differences.push_back({case_id, mode, quantity, velocity, a, b, std::abs(a - b), ""});
  }
  // A difference whatever the tolerance (counts, flags).
  void always(const std::string& mode, const std::string& quantity, double velocity, double a,
              double b) {
    out.differences.push_back({case_id, mode, quantity, velocity, a, b, std::abs(a - b), ""});
  }
  void text(const std::string& mode, const std::string& quantity, const std::string& detail) {
    Difference d;
    d.case_id = case_id;
    d.mode = mode;
    d.quantity = quantity;
    d.detail = detail;
    out.differences.push_back(d);
  }
};

// Labels with an occurrence suffix for repeats ("1B", "1B#2"), so every column has a key.
std::vector<std::string> mode_keys(const std::vector<std::string>& labels) {
  std::map<std::string, int> seen;
  std::vector<std::string> keys;
  for (const auto& l : labels) {
    const int n = ++seen[l];
    keys.push_back(n == 1 ? l : fmt::format("{}#{}", l, n));
  }
  return keys;
}

int find(const std::vector<std::string>& keys, const std::string& key) {
  const auto it = std::find(keys.begin(), keys.end(), key);
  return it == keys.end() ? -1 : static_cast<int>(it - keys.begin());
}

struct MatchedMode {
  std::string key;
  int a, b;  // columns
};

std::vector<MatchedMode> match_modes(Context& cx, const CaseResult& ra, const CaseResult& rb) {
  const auto ka = mode_keys(ra.mode_label), kb = mode_keys(rb.mode_label);
  std::vector<MatchedMode> matched;
  for (std::size_t j = 0; j < ka.size(); ++j) {
    const int jb = find(kb, ka[j]);
    if (jb < 0)
      cx.text(ka[j], "mode", "missing in B");
    else
      matched.push_back({ka[j], static_cast<int>(j), jb});
  }
  for (const auto& k : kb)
    if (find(ka, k) < 0) cx.text(k, "mode", "only in B");
  return matched;
}

// y(at) by linear interpolation on increasing x; nullopt outside [x.front(), x.back()].
std::optional<double> interpolate(const std::vector<double>& x, const std::vector<double>& y,
                                  double at) {
  if (x.empty() || at < x.front() || at > x.back()) return std::nullopt;
  const auto hi = static_cast<std::size_t>(std::lower_bound(x.begin(), x.end(), at) - x.begin());
  if (x[hi] == at || hi == 0) return y[hi];
  const double t = (at - x[hi - 1]) / (x[hi] - x[hi - 1]);
  return y[hi - 1] + t * (y[hi] - y[hi - 1]);
}

bool same_grid(const std::vector<double>& a, const std::vector<double>& b,
               const CompareOptions& o) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (values_differ(a[i], b[i], o)) return false;
  return true;
}

// B's velocity grid sorted increasing, with the row order it came from.
std::vector<std::size_t> sorted_rows(const std::vector<double>& v) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t i, std::size_t j) { return v[i] < v[j]; });
  return order;
}

// One quantity ("damping" or "frequency") of matched modes: A's points against B's.
void compare_curve(Context& cx, const std::string& quantity, const CaseResult& ra,
                   const CaseResult& rb, const Eigen::MatrixXd& ma, const Eigen::MatrixXd& mb,
                   const std::vector<MatchedMode>& modes, bool grid_equal, std::size_t& skipped) {
  const auto na = static_cast<Eigen::Index>(ra.velocity.size()),
             nb = static_cast<Eigen::Index>(rb.velocity.size());
  if (ma.rows() != na || mb.rows() != nb) {
    cx.text("", quantity,
            fmt::format("rows do not match the velocity grid (A {} of {}, B {} of {})", ma.rows(),
                        na, mb.rows(), nb));
    return;
  }
  const auto order = sorted_rows(rb.velocity);
  std::vector<double> xb;
  for (auto i : order) xb.push_back(rb.velocity[i]);
  for (const auto& m : modes) {
    if (m.a >= ma.cols() || m.b >= mb.cols()) {
      cx.text(m.key, quantity, "no column for this mode");
      continue;
    }
    std::vector<double> yb;
    for (auto i : order) yb.push_back(mb(static_cast<Eigen::Index>(i), m.b));
    for (Eigen::Index i = 0; i < na; ++i) {
      const double v = ra.velocity[static_cast<std::size_t>(i)];
      const auto b = grid_equal ? std::optional<double>(mb(i, m.b)) : interpolate(xb, yb, v);
      if (b)
        cx.numeric(m.key, quantity, v, ma(i, m.a), *b);
      else
        ++skipped;
    }
  }
}

void compare_curves(Context& cx, const CaseResult& ra, const CaseResult& rb,
                    const std::vector<MatchedMode>& modes) {
  const bool grid_equal = same_grid(ra.velocity, rb.velocity, cx.options);
  std::size_t skipped = 0;
  compare_curve(cx, "damping", ra, rb, ra.damping, rb.damping, modes, grid_equal, skipped);
  compare_curve(cx, "frequency", ra, rb, ra.frequency, rb.frequency, modes, grid_equal, skipped);
  if (grid_equal) return;
  std::string note = fmt::format(
      "case '{}': velocity grids differ ({} and {} points); B's damping and "
      "frequency interpolated linearly onto A's velocities",
      cx.case_id, ra.velocity.size(), rb.velocity.size());
  if (skipped > 0) note += fmt::format(", {} point(s) outside B's range not compared", skipped);
  cx.out.notes.push_back(note);
}

using CrossingKey = std::pair<std::string, std::string>;  // (mode, kind)

std::map<CrossingKey, std::vector<const stability::Crossing*>> group_crossings(
    const CaseResult& r, std::vector<CrossingKey>& order) {
  std::map<CrossingKey, std::vector<const stability::Crossing*>> groups;
  for (const auto& x : r.crossings) {
    const CrossingKey key{x.mode, stability::to_string(x.kind)};
    if (std::find(order.begin(), order.end(), key) == order.end()) order.push_back(key);
    groups[key].push_back(&x);
  }
  return groups;
}

void compare_crossings(Context& cx, const CaseResult& ra, const CaseResult& rb) {
  std::vector<CrossingKey> order;
  auto ga = group_crossings(ra, order);
  auto gb = group_crossings(rb, order);
  for (const auto& key : order) {
    const auto& [mode, kind] = key;
    const auto& ca = ga[key];
    const auto& cb = gb[key];
    if (ca.size() != cb.size())
      cx.always(mode, kind + " count", std::numeric_limits<double>::quiet_NaN(),
                static_cast<double>(ca.size()), static_cast<double>(cb.size()));
    for (std::size_t k = 0; k < std::min(ca.size(), cb.size()); ++k) {
      const std::string q = fmt::format("{}[{}]", kind, k);
      cx.numeric(mode, q + ".velocity", ca[k]->velocity, ca[k]->velocity, cb[k]->velocity);
      cx.numeric(mode, q + ".frequency", ca[k]->velocity, ca[k]->frequency, cb[k]->frequency);
      if (ca[k]->at_sweep_start != cb[k]->at_sweep_start)
        cx.always(mode, q + ".at_sweep_start", ca[k]->velocity, ca[k]->at_sweep_start,
                  cb[k]->at_sweep_start);
    }
  }
}

void compare_min_damping(Context& cx, const CaseResult& ra, const CaseResult& rb) {
  auto find_mode = [](const CaseResult& r,
                      const std::string& mode) -> const stability::MinDamping* {
    for (const auto& m : r.min_damping)
      if (m.mode == mode) return &m;
    return nullptr;
  };
  for (const auto& ma : ra.min_damping) {
    const auto* mb = find_mode(rb, ma.mode);
    if (!mb) {
      cx.text(ma.mode, "min_damping", "missing in B");
      continue;
    }
    cx.numeric(ma.mode, "min_damping.damping", ma.velocity, ma.damping, mb->damping);
    cx.numeric(ma.mode, "min_damping.velocity", ma.velocity, ma.velocity, mb->velocity);
    cx.numeric(ma.mode, "min_damping.required_structural_damping", ma.velocity,
               ma.required_structural_damping, mb->required_structural_damping);
  }
  for (const auto& mb : rb.min_damping)
    if (!find_mode(ra, mb.mode)) cx.text(mb.mode, "min_damping", "only in B");
}

void compare_parameters(Context& cx, const ResultCase& a, const ResultCase& b) {
  for (const auto& [key, text] : a.parameters) {
    const std::string& name = key;  // (clang 14 lambdas cannot capture structured bindings)
    const auto it = std::find_if(b.parameters.begin(), b.parameters.end(),
                                 [&](const auto& p) { return p.first == name; });
    if (it == b.parameters.end())
      cx.text("", "parameter " + key, "missing in B");
    else if (it->second != text)
      cx.text("", "parameter " + key, fmt::format("'{}' -> '{}'", text, it->second));
  }
}

void compare_case(Context& cx, const ResultCase& a, const ResultCase& b) {
  const CaseResult& ra = a.result;
  const CaseResult& rb = b.result;
  compare_parameters(cx, a, b);
  if (ra.status != rb.status) {
    cx.text("", "status", fmt::format("{} -> {}", to_string(ra.status), to_string(rb.status)));
    return;
  }
  if (ra.units != rb.units) {
    cx.text("", "units", fmt::format("{} -> {}", to_string(ra.units), to_string(rb.units)));
    return;
  }
  const auto modes = match_modes(cx, ra, rb);
  compare_crossings(cx, ra, rb);
  compare_min_damping(cx, ra, rb);
  compare_curves(cx, ra, rb, modes);
}

std::string number(double x) { return std::isnan(x) ? "" : fmt::format("{:.9g}", x); }

}  // namespace

bool values_differ(double a, double b, const CompareOptions& options) {
  if (options.rtol == 0 && options.atol == 0) return std::memcmp(&a, &b, sizeof a) != 0;
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) != std::isnan(b);
  if (a == b) return false;  // equal infinities too
  return !(std::abs(a - b) <= options.atol + options.rtol * std::abs(b));
}

Comparison compare_results(const ResultFile& a, const ResultFile& b,
                           const CompareOptions& options) {
  Comparison out;
  auto find_case = [](const ResultFile& f, const std::string& id) -> const ResultCase* {
    for (const auto& c : f.cases)
      if (c.id == id) return &c;
    return nullptr;
  };
  for (const auto& ca : a.cases) {
    Context cx{options, out, ca.id};
    if (const auto* cb = find_case(b, ca.id))
      compare_case(cx, ca, *cb);
    else
      cx.text("", "case", "missing in B");
  }
  for (const auto& cb : b.cases)
    if (!find_case(a, cb.id)) Context{options, out, cb.id}.text("", "case", "only in B");
  out.equal = out.differences.empty();
  return out;
}

std::string format_comparison(const Comparison& c, const CompareOptions& options,
                              std::size_t max_rows) {
  std::string out;
  for (const auto& note : c.notes) out += "note: " + note + "\n";
  if (!c.differences.empty())
    out += fmt::format("{:<20} {:<6} {:<42} {:>12} {:>16} {:>16} {:>11}\n", "case", "mode",
                       "quantity", "velocity", "A", "B", "|A-B|");
  const std::size_t shown = std::min(max_rows, c.differences.size());
  for (std::size_t k = 0; k < shown; ++k) {
    const auto& d = c.differences[k];
    if (!d.detail.empty())
      out += fmt::format("{:<20} {:<6} {:<42} {}\n", d.case_id, d.mode, d.quantity, d.detail);
    else
      out += fmt::format("{:<20} {:<6} {:<42} {:>12} {:>16} {:>16} {:>11}\n", d.case_id, d.mode,
                         d.quantity, number(d.velocity), number(d.a), number(d.b),
                         std::isnan(d.abs_diff) ? "" : fmt::format("{:.3g}", d.abs_diff));
  }
  if (c.differences.size() > shown)
    out += fmt::format("... and {} more\n", c.differences.size() - shown);
  if (c.equal)
    return out + fmt::format("equal within rtol={:g}, atol={:g}\n", options.rtol, options.atol);
  const auto n = c.differences.size();
  return out + fmt::format("{} difference{}\n", n, n == 1 ? "" : "s");
}

}  // namespace ccflutter::io
