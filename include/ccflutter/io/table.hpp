#pragma once
// A table of named, typed columns with units: the outcome tables of a study (outcome_table.hpp)
// and the design tables of search and refine studies (study/adaptive.hpp). Plain data.

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace ccflutter::io {

/// One column of an outcome table: numbers (NaN = none) or texts, with units.
struct TableColumn {
  std::string name;
  /// "ft/s", "m/s", "rad/s", "1" (dimensionless), "" (text, counts and flags), "config" (a
  /// swept config key: the units of that key, docs/CONFIG.md), or "ft/s|m/s" when the rows of a
  /// study mix unit systems (the row's unit_system column says which).
  std::string units;
  enum class Kind { Number, Integer, Text } kind = Kind::Number;
  std::vector<double> numbers;     ///< Number and Integer (integers are exact doubles)
  std::vector<std::string> texts;  ///< Text
  std::size_t size() const { return kind == Kind::Text ? texts.size() : numbers.size(); }
};

/// A named table of equal-length columns, with text attributes (what it was computed from).
struct OutcomeTable {
  std::string name;  ///< "modes", "cases", "events", or a design table ("search", "refine")
  std::vector<TableColumn> columns;
  std::vector<std::pair<std::string, std::string>> attributes;
  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
  const TableColumn* find(const std::string& column) const;
  std::string attribute(const std::string& key) const;  ///< "" if absent
};

}  // namespace ccflutter::io
