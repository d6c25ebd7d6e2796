#include "ccflutter/study/loader.hpp"

#include <set>

namespace ccflutter::study {

LoadedStudy load_and_validate(const std::string& path, const std::vector<std::string>& sets,
                              InputCache& cache) {
  LoadedStudy out{load_study(path, sets), {}};
  std::vector<Diagnostic> problems;
  std::set<std::string> seen;  // a problem in a shared base shows in every case: report it once
  for (const auto& c : out.study.cases) {
    try {
      out.configs.push_back(parse_case_config(c.tree, cache));
    } catch (const InputError& e) {
      for (auto d : e.diagnostics()) {
        if (out.study.cases.size() > 1) d.message += " (case " + c.id + ")";
        if (seen.insert(d.str()).second) problems.push_back(d);
      }
    }
  }
  if (!problems.empty()) throw InputError(problems);
  return out;
}

}  // namespace ccflutter::study
