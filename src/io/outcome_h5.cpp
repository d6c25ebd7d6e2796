#include "outcome_h5.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace ccflutter::io {

namespace outcome_h5_impl {

const char* kind_name(TableColumn::Kind k) {
  switch (k) {
    case TableColumn::Kind::Number: return "number";
    case TableColumn::Kind::Integer: return "integer";
    case TableColumn::Kind::Text: return "text";
  }
  return "?";
}

TableColumn::Kind kind_of(const h5::Dataset& d, const std::string& name) {
  if (name == "number") return TableColumn::Kind::Number;
  if (name == "integer") return TableColumn::Kind::Integer;
  if (name == "text") return TableColumn::Kind::Text;
  d.fail("unknown column kind '" + name + "'");
}

void write_table(const h5::Group& g, const OutcomeTable& t) {
  h5::Table columns;
  std::vector<std::string> names, units, kinds, keys, values, readable;
  for (const auto& c : t.columns) {
    if (c.size() != t.rows())
      throw Error(fmt::format("outcome table '{}': column '{}' has {} rows, not {}", t.name, c.name,
                              c.size(), t.rows()));
    columns.push_back(c.kind == TableColumn::Kind::Text ? h5::Column::of_strings(c.name, c.texts)
                                                        : h5::Column::of_doubles(c.name, c.numbers));
    names.push_back(c.name);
    units.push_back(c.units);
    kinds.push_back(kind_name(c.kind));
    readable.push_back(c.units.empty() ? c.name : fmt::format("{} [{}]", c.name, c.units));
  }
  for (const auto& [k, v] : t.attributes) {
    keys.push_back(k);
    values.push_back(v);
  }
  h5::Dataset d = g.write_table(t.name, columns);
  d.write_attribute("units", fmt::format("{}", fmt::join(readable, ", ")));
  d.write_attribute("column_names", names);
  d.write_attribute("column_units", units);
  d.write_attribute("column_kinds", kinds);
  d.write_attribute("attribute_keys", keys);
  d.write_attribute("attribute_values", values);
}

OutcomeTable read_table(const h5::Group& g, const std::string& name) {
  h5::Dataset d = g.open_dataset(name);
  const h5::Table columns = d.read_table();
  const auto names = d.read_strings_attribute("column_names");
  const auto units = d.read_strings_attribute("column_units");
  const auto kinds = d.read_strings_attribute("column_kinds");
  const auto keys = d.read_strings_attribute("attribute_keys");
  const auto values = d.read_strings_attribute("attribute_values");
  if (names.size() != columns.size() || units.size() != names.size() ||
      kinds.size() != names.size() || keys.size() != values.size())
    d.fail("column_names, column_units, column_kinds and the members do not agree");
  OutcomeTable t;
  t.name = name;
  for (std::size_t k = 0; k < columns.size(); ++k) {
    const h5::Column& c = columns[k];
    if (c.name != names[k]) d.fail(fmt::format("member {} is '{}', not '{}'", k, c.name, names[k]));
    TableColumn out{c.name, units[k], kind_of(d, kinds[k]), {}, {}};
    const bool text = out.kind == TableColumn::Kind::Text;
    if (text != (c.kind == h5::Column::Kind::String))
      d.fail(fmt::format("member '{}' does not hold {}", c.name, kinds[k]));
    if (text) out.texts = c.strings;
    else if (c.kind == h5::Column::Kind::Double) out.numbers = c.doubles;
    else
      for (auto x : c.int8s) out.numbers.push_back(x);
    t.columns.push_back(std::move(out));
  }
  for (std::size_t k = 0; k < keys.size(); ++k) t.attributes.emplace_back(keys[k], values[k]);
  return t;
}

}  // namespace outcome_h5_impl

bool is_computed_table(const std::string& name) {
  return name == "modes" || name == "cases" || name == "events" || name == "sensitivities";
}

void write_outcome_group(const h5::Group& study, const std::vector<OutcomeTable>& tables) {
  h5::Group g = study.create_group("outcomes");
  std::vector<std::string> names;
  for (const auto& t : tables) {
    if (std::find(names.begin(), names.end(), t.name) != names.end())
      throw Error(fmt::format("outcome table '{}' twice", t.name));
    names.push_back(t.name);
    outcome_h5_impl::write_table(g, t);
  }
  g.write_attribute("tables", names);
}

std::vector<OutcomeTable> read_outcome_group(const h5::Group& outcomes) {
  std::vector<OutcomeTable> out;
  for (const auto& name : outcomes.read_strings_attribute("tables"))
    out.push_back(outcome_h5_impl::read_table(outcomes, name));
  return out;
}

}  // namespace ccflutter::io
