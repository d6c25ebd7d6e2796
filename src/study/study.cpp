#include "ccflutter/study/study.hpp"

#include <filesystem>

#include <fmt/format.h>

namespace ccflutter::study {

void apply_set(Value& tree, const std::string& assignment) {
  const auto eq = assignment.find('=');
  const std::string origin = "--set " + assignment;
  if (eq == std::string::npos || eq == 0)
    throw InputError(Diagnostic{"", 0, 0, "--set",
                                fmt::format("'{}' must have the form key.path=value", assignment)});
  const std::string key = assignment.substr(0, eq);
  Value v = parse_yaml(assignment.substr(eq + 1), origin);
  set_path(tree, key, std::move(v));
}

Study load_study(const std::string& path, const std::vector<std::string>& set_overrides) {
  Study s;
  s.path = path;
  Value tree = load_yaml_file(path);  // InputError for a missing or unreadable file
  s.source_text = read_file(path);
  s.input_files.push_back(path);
  s.name = std::filesystem::path(path).stem().string();
  for (const auto& a : set_overrides) apply_set(tree, a);
  StudyCase c;
  c.index = 0;
  c.id = s.name;
  c.tree = std::move(tree);
  s.cases.push_back(std::move(c));
  return s;
}

}  // namespace ccflutter::study
