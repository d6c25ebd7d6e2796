// ccflutter table FILE.h5 [--csv | --json] [--table T] [--mode M] [--where EXPR] [--columns ..]:
// the study's outcome tables (docs/OUTCOMES.md), computed from the cases of the file.
#include <iostream>
#include <set>

#include <fmt/format.h>

#include "ccflutter/io/outcome_table.hpp"
#include "ccflutter/study/conditions.hpp"
#include "commands.hpp"

namespace ccflutter::cli {

namespace {

struct TableArgs {
  std::string file, table = "modes", mode, where, columns;
  bool csv = false, json = false, list = false;
};

// What the text form shows unless --columns says otherwise (CSV and JSON have every column).
std::vector<std::string> default_columns(const io::OutcomeTable& t,
                                         const std::vector<std::string>& swept) {
  std::vector<std::string> out = {"case_id"};
  out.insert(out.end(), swept.begin(), swept.end());
  std::vector<std::string> more;
  if (t.name == "modes")
    more = {"mode", "flutter_onset_tas", "flutter_onset_eas", "flutter_recovery_tas",
            "divergence_onset_tas", "min_damping", "min_damping_tas", "required_structural_damping"};
  else if (t.name == "cases")
    more = {"status", "first_instability_kind", "first_instability_mode", "first_instability_tas",
            "first_instability_eas", "first_instability_mach", "max_required_structural_damping",
            "max_required_mode"};
  else if (t.name == "events")
    more = {"mode", "kind", "occurrence", "tas", "eas", "mach", "frequency"};
  else if (t.name == "sensitivities")
    more = {"mode", "quantity", "event_tas", "parameter", "derivative", "normalised",
            "sensitivity_status"};
  else
    return {};  // design tables: every column
  out.insert(out.end(), more.begin(), more.end());
  return out;
}

std::vector<std::string> split_names(const std::string& text) {
  std::vector<std::string> out;
  std::string part;
  for (char ch : text + ",") {
    if (ch != ',') {
      part += ch;
      continue;
    }
    if (!part.empty()) out.push_back(part);
    part.clear();
  }
  return out;
}

int print_table(const TableArgs& a) {
  io::ResultFile file;
  try {
    file = io::read_result_file(a.file);
  } catch (const io::ResultFileError& e) {
    std::cerr << "ccflutter table: " << e.what() << '\n';
    return kInvalidInput;
  }
  study::fill_missing_conditions(file);  // files written before the conditions were stored
  std::vector<io::OutcomeTable> tables = io::outcome_tables(file);
  tables.insert(tables.end(), file.design_tables.begin(), file.design_tables.end());
  const io::OutcomeTable* chosen = nullptr;
  std::vector<std::string> names;
  for (const auto& t : tables) {
    names.push_back(t.name);
    if (t.name == a.table) chosen = &t;
  }
  if (a.list) {
    for (const auto& n : names) std::cout << n << '\n';
    return kOk;
  }
  if (!chosen)
    bad_option("--table", fmt::format("'{}' is not a table of {}; it has: {}", a.table, a.file,
                                      fmt::join(names, ", ")));
  io::OutcomeTable t = *chosen;
  if (!a.mode.empty()) {
    const io::TableColumn* mode = t.find("mode");
    if (!mode || mode->kind != io::TableColumn::Kind::Text)
      bad_option("--mode", fmt::format("the {} table has no mode column (modes and events have)", t.name));
    if (a.mode.find_first_of("'\"") != std::string::npos)
      bad_option("--mode", fmt::format("'{}' is not a mode label (1B, 2B, 1T, SP, ...)", a.mode));
    const std::set<std::string> labels(mode->texts.begin(), mode->texts.end());
    if (!labels.count(a.mode))
      bad_option("--mode", fmt::format("no mode '{}' in the {} table; modes: {}", a.mode, t.name,
                                       fmt::join(labels, ", ")));
    t = io::filter_rows(t, fmt::format("mode == '{}'", a.mode));
  }
  t = io::filter_rows(t, a.where);
  if (a.csv) {
    std::cout << io::table_csv(t);
  } else if (a.json) {
    std::cout << io::table_json(t, file.study_name);
  } else {
    std::vector<std::string> columns;
    if (a.columns == "all") columns = {};
    else if (!a.columns.empty()) columns = split_names(a.columns);
    else columns = default_columns(t, file.swept_keys);
    for (const auto& c : columns)
      if (!t.find(c)) bad_option("--columns", fmt::format("no column '{}' in the {} table", c, t.name));
    std::cout << fmt::format("study '{}', {} table: {} row(s){}\n", file.study_name, t.name, t.rows(),
                             file.complete ? "" : " (INCOMPLETE file)");
    std::cout << io::table_text(t, columns);
  }
  return kOk;
}

Command add_table(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "table", "Outcome tables of a result file: per case and mode, per case, per crossing, "
               "and the results of search and refine studies");
  auto a = std::make_shared<TableArgs>();
  sub->add_option("FILE", a->file, "result file (HDF5) written by `ccflutter run` or `merge`")
      ->required();
  auto* csv = sub->add_flag("--csv", a->csv, "CSV with every column (pandas.read_csv reads it)");
  sub->add_flag("--json", a->json, "JSON {schema: ccflutter-outcomes, columns, rows}")->excludes(csv);
  sub->add_option("--table", a->table,
                  "modes (default: one row per case and mode), cases (one row per case: the first "
                  "instability of any mode), events (one row per crossing), search, refine")
      ->capture_default_str();
  sub->add_flag("--list", a->list, "print the names of the file's tables, one per line");
  sub->add_option("--mode", a->mode, "only rows of this mode label (1B, 2B, 1T, SP, ...)");
  sub->add_option("--where", a->where,
                  "only rows where EXPR holds, e.g. \"wing.sweep == 45 and "
                  "required_structural_damping > 0.03\" (docs/OUTCOMES.md)");
  sub->add_option("--columns", a->columns,
                  "text form: comma-separated column names, or 'all' (default: the main ones)");
  sub->footer(
      "Units: TAS/EAS in ft/s (units US) or m/s (SI), frequencies in rad/s, damping ratios\n"
      "dimensionless; EAS = TAS sqrt(rho/rho_SL). Empty (CSV), null (JSON) or '-' (text) = the\n"
      "event does not occur in the airspeed range. Exit codes: 0 printed; 2 FILE unreadable, an\n"
      "unknown table, column or mode, or an invalid --where expression (with its position);\n"
      "3 internal error.");
  return {sub, [a] { return print_table(*a); }};
}

}  // namespace

const bool table_registered = register_command(65, add_table);

}  // namespace ccflutter::cli
