// CSV, JSON and text renderings of outcome tables (docs/OUTCOMES.md).
#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "ccflutter/io/outcome_table.hpp"

namespace ccflutter::io {

namespace table_format_impl {

using Kind = TableColumn::Kind;

/// Shortest round-trip text of a number; integers without a fraction; NaN as "".
std::string number_text(const TableColumn& c, std::size_t row) {
  const double x = c.numbers[row];
  if (std::isnan(x)) return "";
  if (c.kind == Kind::Integer && std::abs(x) < 9e15) return fmt::format("{}", static_cast<long long>(x));
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return fmt::format("{}", x + 0.0);  // + 0.0: -0 prints as 0
}

std::string csv_field(const std::string& s) {
  const bool quote = s.find_first_of(",\"\r\n") != std::string::npos ||
                     (!s.empty() && (s.front() == ' ' || s.back() == ' '));
  if (!quote) return s;
  std::string out = "\"";
  for (char ch : s) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

std::string cell(const TableColumn& c, std::size_t row) {
  return c.kind == Kind::Text ? c.texts[row] : number_text(c, row);
}

}  // namespace table_format_impl

std::string table_csv(const OutcomeTable& table) {
  using namespace table_format_impl;
  std::string out;
  for (std::size_t k = 0; k < table.columns.size(); ++k)
    out += (k ? "," : "") + csv_field(table.columns[k].name);
  out += "\n";
  for (std::size_t r = 0; r < table.rows(); ++r) {
    for (std::size_t k = 0; k < table.columns.size(); ++k) {
      const TableColumn& c = table.columns[k];
      // A text cell that is empty would read as NaN in pandas: keep it empty (no mode, no kind).
      out += (k ? "," : "") + (c.kind == Kind::Text ? csv_field(c.texts[r]) : number_text(c, r));
    }
    out += "\n";
  }
  return out;
}

std::string table_json(const OutcomeTable& table, const std::string& study) {
  using namespace table_format_impl;
  using nlohmann::json;
  json columns = json::array();
  for (const auto& c : table.columns)
    columns.push_back({{"name", c.name},
                       {"units", c.units},
                       {"kind", c.kind == Kind::Text      ? "text"
                                : c.kind == Kind::Integer ? "integer"
                                                          : "number"}});
  json rows = json::array();
  for (std::size_t r = 0; r < table.rows(); ++r) {
    json row = json::object();
    for (const auto& c : table.columns) {
      if (c.kind == Kind::Text) row[c.name] = c.texts[r];
      else if (std::isnan(c.numbers[r])) row[c.name] = nullptr;
      else if (c.kind == Kind::Integer) row[c.name] = static_cast<long long>(c.numbers[r]);
      else row[c.name] = c.numbers[r];
    }
    rows.push_back(std::move(row));
  }
  json attributes = json::object();
  for (const auto& [k, v] : table.attributes) attributes[k] = v;
  const json j = {{"schema", "ccflutter-outcomes"}, {"version", 1},           {"study", study},
                  {"table", table.name},            {"attributes", attributes}, {"columns", columns},
                  {"rows", rows}};
  return j.dump(1) + "\n";
}

std::string table_text(const OutcomeTable& table, const std::vector<std::string>& names) {
  using namespace table_format_impl;
  std::vector<const TableColumn*> shown;
  if (names.empty())
    for (const auto& c : table.columns) shown.push_back(&c);
  for (const auto& n : names)
    if (const TableColumn* c = table.find(n)) shown.push_back(c);
  std::vector<std::vector<std::string>> cells(shown.size());
  std::vector<std::size_t> width(shown.size());
  for (std::size_t k = 0; k < shown.size(); ++k) {
    const TableColumn& c = *shown[k];
    cells[k].push_back(c.name);
    cells[k].push_back(c.units.empty() || c.units == "1" ? "" : "[" + c.units + "]");
    for (std::size_t r = 0; r < table.rows(); ++r) {
      std::string s;
      if (c.kind == Kind::Text) s = c.texts[r].empty() ? "-" : c.texts[r];
      else if (std::isnan(c.numbers[r])) s = "-";
      else if (c.kind == Kind::Integer) s = number_text(c, r);
      else s = fmt::format("{:.7g}", c.numbers[r] + 0.0);
      cells[k].push_back(s);
    }
    for (const auto& s : cells[k]) width[k] = std::max(width[k], s.size());
  }
  std::string out;
  const std::size_t lines = table.rows() + 2;
  for (std::size_t r = 0; r < lines; ++r) {
    std::string line;
    for (std::size_t k = 0; k < shown.size(); ++k) {
      const bool left = shown[k]->kind == Kind::Text || r < 2;
      const std::string& s = cells[k][r];
      const std::string pad(width[k] - s.size(), ' ');
      line += (k ? "  " : "") + (left ? s + pad : pad + s);
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + "\n";
  }
  return out;
}

std::vector<OutcomeTable> merge_design_tables(const std::vector<std::vector<OutcomeTable>>& shards) {
  using namespace table_format_impl;
  if (shards.empty()) return {};
  std::vector<OutcomeTable> out = shards.front();
  for (std::size_t k = 1; k < shards.size(); ++k) {
    const auto& tables = shards[k];
    const auto refuse = [&](const std::string& what) {
      throw InputError(Diagnostic{"", 0, 0, "", fmt::format("shard {}: {}", k + 1, what)});
    };
    if (tables.size() != out.size()) refuse("its search/refine tables differ from the first shard's");
    for (std::size_t t = 0; t < tables.size(); ++t) {
      OutcomeTable& into = out[t];
      const OutcomeTable& from = tables[t];
      if (from.name != into.name || from.attributes != into.attributes ||
          from.columns.size() != into.columns.size())
        refuse(fmt::format("its '{}' table is not of the same search or refinement as the first "
                           "shard's (attributes or columns differ)", from.name));
      for (std::size_t c = 0; c < from.columns.size(); ++c) {
        TableColumn& a = into.columns[c];
        const TableColumn& b = from.columns[c];
        if (a.name != b.name || a.kind != b.kind)
          refuse(fmt::format("column {} of '{}' differs", c + 1, from.name));
        if (a.units != b.units) a.units = a.units + "|" + b.units;
        a.numbers.insert(a.numbers.end(), b.numbers.begin(), b.numbers.end());
        a.texts.insert(a.texts.end(), b.texts.begin(), b.texts.end());
      }
    }
  }
  for (auto& t : out) {  // rows by task (the first column), stable
    if (t.columns.empty() || t.columns.front().kind == Kind::Text) continue;
    std::vector<std::size_t> order(t.rows());
    for (std::size_t r = 0; r < order.size(); ++r) order[r] = r;
    const auto& task = t.columns.front().numbers;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return task[a] < task[b]; });
    for (auto& c : t.columns) {
      if (c.kind == Kind::Text) {
        std::vector<std::string> v;
        for (auto r : order) v.push_back(c.texts[r]);
        c.texts = std::move(v);
      } else {
        std::vector<double> v;
        for (auto r : order) v.push_back(c.numbers[r]);
        c.numbers = std::move(v);
      }
    }
  }
  return out;
}

bool design_tables_complete(const std::vector<OutcomeTable>& tables) {
  for (const auto& t : tables) {
    if (t.name != "tasks") continue;
    const std::string count = t.attribute("tasks");
    const TableColumn* task = t.find("task");
    if (count.empty() || !task) return false;
    const long long n = std::stoll(count);
    std::vector<bool> seen(static_cast<std::size_t>(std::max(0LL, n)), false);
    for (double x : task->numbers)
      if (x >= 0 && x < static_cast<double>(n)) seen[static_cast<std::size_t>(x)] = true;
    return std::all_of(seen.begin(), seen.end(), [](bool b) { return b; });
  }
  return tables.empty();
}

}  // namespace ccflutter::io
