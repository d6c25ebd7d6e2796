#include "ccflutter/study/loader.hpp"

#include <map>

#include <fmt/format.h>

namespace ccflutter::study {

namespace {

/// " (case a)", " (cases a, b, c and 5 more)" or " (all 24 cases)".
std::string which_cases(const std::vector<std::string>& ids, std::size_t total) {
  if (ids.size() == 1) return fmt::format(" (case {})", ids.front());
  if (ids.size() == total) return fmt::format(" (all {} cases)", total);
  std::string s = " (cases ";
  const std::size_t shown = std::min<std::size_t>(ids.size(), 3);
  for (std::size_t i = 0; i < shown; ++i) s += (i ? ", " : "") + ids[i];
  if (ids.size() > shown) s += fmt::format(" and {} more", ids.size() - shown);
  return s + ")";
}

}  // namespace

LoadedStudy load_and_validate(const std::string& path, const std::vector<std::string>& sets,
                              InputCache& cache) {
  LoadedStudy out{load_study(path, sets), {}};
  // A problem in a shared base shows in many cases: report it once, naming the cases.
  std::vector<Diagnostic> problems;
  std::map<std::string, std::vector<std::string>> cases_of;  // problem text -> case ids
  for (const auto& c : out.study.cases) {
    try {
      out.configs.push_back(parse_case_config(c.tree, cache));
    } catch (const InputError& e) {
      for (const auto& d : e.diagnostics()) {
        auto& ids = cases_of[d.str()];
        if (ids.empty()) problems.push_back(d);
        if (ids.empty() || ids.back() != c.id) ids.push_back(c.id);
      }
    }
  }
  if (problems.empty()) return out;
  if (out.study.cases.size() > 1)
    for (auto& d : problems) {
      const std::string suffix = which_cases(cases_of[d.str()], out.study.cases.size());
      d.message += suffix;
    }
  throw InputError(problems);
}

}  // namespace ccflutter::study
