#include "ccflutter/io/summary.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "ccflutter/io/outcome_table.hpp"

namespace ccflutter::io {

namespace {

using nlohmann::json;
using stability::CaseStatus;

json parameters_json(const ResultCase& c) {
  json p = json::object();
  for (const auto& [key, text] : c.parameters) {
    if (auto x = plain_number(text))
      p[key] = *x;
    else
      p[key] = text;
  }
  return p;
}

// Equivalent airspeed of a true airspeed of case c (null when its density is unknown).
json eas_json(const ResultCase& c, double tas) {
  const double eas = equivalent_airspeed(tas, c.conditions.density, c.result.units);
  return std::isnan(eas) ? json() : json(eas);
}

json crossings_json(const ResultCase& c) {
  const auto& r = c.result;
  json out = json::array();
  for (const auto& x : r.crossings) {
    json j = {{"mode", x.mode},         {"kind", stability::to_string(x.kind)},
              {"velocity", x.velocity}, {"frequency", x.frequency},
              {"mach", x.mach},         {"damping_threshold", x.damping_threshold},
              {"velocity_eas", eas_json(c, x.velocity)}};
    if (x.at_sweep_start) j["at_sweep_start"] = true;  // DESIGN §3: present only when true
    // The mode there (DESIGN §5 crossing_modes): share of each retained mode.
    const auto row = static_cast<int>(out.size());
    for (const auto& m : r.crossing_modes)
      if (m.crossing == row) {
        json share = json::object();
        for (std::size_t i = 0; i < m.coordinate.size(); ++i)
          share[m.coordinate[i]] = m.participation(static_cast<int>(i));
        j["participation"] = share;
      }
    out.push_back(j);
  }
  return out;
}

/// analysis.sensitivities (SENSITIVITIES.md); NaN (undefined: see status) is written as null.
json sensitivities_json(const stability::CaseResult& r) {
  json out = json::array();
  for (const auto& x : r.sensitivities)
    out.push_back({{"parameter", x.parameter},
                   {"parameter_units", x.parameter_units},
                   {"parameter_value", x.parameter_value},
                   {"step", x.step},
                   {"quantity", x.quantity},
                   {"mode", x.mode},
                   {"event_velocity", x.event_velocity},
                   {"quantity_value", x.quantity_value},
                   {"derivative", x.derivative},
                   {"normalised", x.normalised},
                   {"status", x.status}});
  return out;
}

/// Whether a case was computed by another build than the file's (a cached case, DESIGN §5).
bool other_build(const ResultFile& file, const ResultCase& c) {
  return (!c.software_version.empty() && c.software_version != file.software_version) ||
         (!c.git_commit.empty() && c.git_commit != file.git_commit);
}

json case_json(const ResultFile& file, const ResultCase& c) {
  const auto& r = c.result;
  json modes = json::array();
  for (std::size_t j = 0; j < r.mode_label.size(); ++j)
    modes.push_back({{"label", r.mode_label[j]},
                     {"natural_frequency",
                      j < r.natural_frequency.size() ? json(r.natural_frequency[j]) : json()}});
  json min_damping = json::array();
  for (const auto& m : r.min_damping)
    min_damping.push_back({{"mode", m.mode},
                           {"damping", m.damping},
                           {"velocity", m.velocity},
                           {"required_structural_damping", m.required_structural_damping},
                           {"velocity_eas", eas_json(c, m.velocity)}});
  json j = {{"id", c.id},
            {"index", c.index},
            {"key", c.key},
            {"status", stability::to_string(r.status)},
            {"parameters", parameters_json(c)},
            {"units", {{"velocity", unit_names(r.units).velocity}, {"frequency", "rad/s"}}},
            {"modes", modes},
            {"crossings", crossings_json(c)},
            {"min_damping", min_damping}};
  if (r.status == CaseStatus::Failed) j["message"] = r.message;
  if (std::isfinite(c.conditions.density)) j["density"] = c.conditions.density;
  if (!r.sensitivities.empty()) j["sensitivities"] = sensitivities_json(r);  // added key
  if (other_build(file, c))  // added key: present only where the case's build is not the file's
    j["computed_by"] = {{"software_version", c.software_version}, {"git_commit", c.git_commit}};
  return j;
}

std::string header_line(const ResultCase& c) {
  std::string line =
      fmt::format("case {} '{}': {}", c.index, c.id, stability::to_string(c.result.status));
  for (const auto& [key, text] : c.parameters) line += fmt::format("  {}={}", key, text);
  return line + fmt::format("  (units {})\n", to_string(c.result.units));
}

std::string modes_text(const stability::CaseResult& r) {
  if (r.mode_label.empty()) return "";
  std::string out = "  modes (natural frequency [rad/s]):";
  for (std::size_t j = 0; j < r.mode_label.size(); ++j)
    out += fmt::format(" {} {:.4g}", r.mode_label[j],
                       j < r.natural_frequency.size() ? r.natural_frequency[j] : 0.0);
  return out + "\n";
}

// EAS column text: 7 digits, "-" when the density is unknown.
std::string eas_text(const ResultCase& c, double tas) {
  const double eas = equivalent_airspeed(tas, c.conditions.density, c.result.units);
  return std::isnan(eas) ? "-" : fmt::format("{:.7g}", eas);
}

/// The retained modes with at least 5 % of the mode's energy at crossing k, largest first
/// ("1B 80% 1T 20%"); "" when no shape is stored.
std::string shape_text(const stability::CaseResult& r, int k) {
  for (const auto& m : r.crossing_modes) {
    if (m.crossing != k) continue;
    std::vector<std::pair<double, std::string>> shares;
    for (std::size_t i = 0; i < m.coordinate.size(); ++i)
      shares.emplace_back(m.participation(static_cast<int>(i)), m.coordinate[i]);
    std::stable_sort(shares.begin(), shares.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    std::string text;
    for (const auto& [share, label] : shares)
      if (share >= 0.05) text += fmt::format("{}{} {:.0f}%", text.empty() ? "" : " ", label, 100 * share);
    return m.rigid_body_known ? text : text + " (elastic part)";
  }
  return "";
}

std::string crossings_text(const ResultCase& c, const std::string& v) {
  const auto& r = c.result;
  if (r.crossings.empty()) return "  crossings: none\n";
  std::string out =
      fmt::format("  crossings\n    {:<6} {:<20} {:>16} {:>17} {:>8} {:>10} {:>14}  {}\n", "mode", "kind",
                  "velocity [" + v + "]", "frequency [rad/s]", "mach", "threshold",
                  "EAS [" + v + "]", "mode shape");
  bool at_start = false;
  for (std::size_t k = 0; k < r.crossings.size(); ++k) {
    const auto& x = r.crossings[k];
    // velocities to 7 digits: crossings are refined to 1e-6 relative; + 0.0 shows -0 as 0
    out += fmt::format("    {:<6} {:<20} {:>15.7g}{} {:>17.6g} {:>8.4f} {:>10.4g} {:>14}  {}\n", x.mode,
                       stability::to_string(x.kind), x.velocity, x.at_sweep_start ? "*" : " ",
                       x.frequency, x.mach, x.damping_threshold + 0.0, eas_text(c, x.velocity),
                       shape_text(r, static_cast<int>(k)));
    at_start = at_start || x.at_sweep_start;
  }
  if (at_start) out += "    * unstable at the first airspeed of the sweep\n";
  return out;
}

std::string min_damping_text(const ResultCase& c, const std::string& v) {
  const auto& r = c.result;
  if (r.min_damping.empty()) return "";
  std::string out = fmt::format("  least damping\n    {:<6} {:>12} {:>16} {:>21} {:>14}\n", "mode",
                                "zeta min", "velocity [" + v + "]", "required zeta_s",
                                "EAS [" + v + "]");
  for (const auto& m : r.min_damping)
    out += fmt::format("    {:<6} {:>12.5g} {:>16.7g} {:>21.5g} {:>14}\n", m.mode, m.damping,
                       m.velocity, m.required_structural_damping + 0.0, eas_text(c, m.velocity));
  return out;
}

std::string sensitivities_text(const stability::CaseResult& r, const std::string& v) {
  if (r.sensitivities.empty()) return "";
  std::string out = fmt::format(
      "  sensitivities (normalised = theta/y dy/dtheta; derivative in y units per parameter unit)\n"
      "    {:<6} {:<28} {:>16} {:<24} {:>14} {:>11}  {}\n",
      "mode", "quantity y", "at [" + v + "]", "parameter theta", "derivative", "normalised", "status");
  for (const auto& x : r.sensitivities) {
    const std::string theta = x.parameter_units.empty()
                                  ? x.parameter
                                  : fmt::format("{} [{}]", x.parameter, x.parameter_units);
    // No number where there is none (NaN: undefined, the status says why).
    const auto number = [](double y, int digits) {
      return std::isfinite(y) ? fmt::format("{:.{}g}", y + 0.0, digits) : std::string("-");
    };
    out += fmt::format("    {:<6} {:<28} {:>16.7g} {:<24} {:>14} {:>11}  {}\n", x.mode, x.quantity,
                       x.event_velocity, theta, number(x.derivative, 6), number(x.normalised, 4),
                       x.status);
  }
  return out;
}

}  // namespace

nlohmann::json summary_json(const ResultFile& file) {
  json cases = json::array();
  for (const auto& c : file.cases) cases.push_back(case_json(file, c));
  return {{"schema", "ccflutter-summary"},
          {"version", 1},
          {"study", file.study_name},
          {"complete", file.complete},
          {"cases", cases}};
}

std::string summary_text(const ResultFile& file) {
  std::string out =
      fmt::format("study '{}': {} case(s){}; ccflutter {} ({}), created {}\n", file.study_name,
                  file.cases.size(), file.complete ? "" : " (INCOMPLETE)", file.software_version,
                  file.git_commit, file.created_utc);
  for (const auto& c : file.cases) {
    const auto& r = c.result;
    out += "\n" + header_line(c);
    if (r.status == CaseStatus::Failed) out += "  failed: " + r.message + "\n";
    if (other_build(file, c))
      out += fmt::format("  computed by ccflutter {} ({}), not the file's build (from the cache)\n",
                         c.software_version, c.git_commit);
    const std::string v = unit_names(r.units).velocity;
    out += modes_text(r);
    if (r.status == CaseStatus::Ok || !r.crossings.empty()) out += crossings_text(c, v);
    out += min_damping_text(c, v);
    out += sensitivities_text(r, v);
    for (const auto& note : r.notes) out += "  note: " + note + "\n";
  }
  return out;
}

}  // namespace ccflutter::io
