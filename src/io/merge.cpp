#include "ccflutter/io/merge.hpp"

#include <algorithm>
#include <map>

#include <fmt/format.h>

#include "ccflutter/io/outcome_table.hpp"

namespace ccflutter::io {

namespace {

std::string name_of(const std::vector<std::string>& names, std::size_t k) {
  return k < names.size() ? names[k] : fmt::format("shard {}", k + 1);
}

[[noreturn]] void refuse(const std::string& file, const std::string& message) {
  Diagnostic d;
  d.file = file;
  d.message = message;
  throw InputError(d);
}

// Every shard must come from the same study as the first.
void check_same_study(const std::vector<ResultFile>& shards,
                      const std::vector<std::string>& names) {
  const ResultFile& first = shards.front();
  for (std::size_t k = 1; k < shards.size(); ++k) {
    const ResultFile& s = shards[k];
    const std::string other = name_of(names, 0);
    if (s.study_yaml != first.study_yaml)
      refuse(name_of(names, k),
             fmt::format("not a shard of the same study as '{}' (study_yaml differs)", other));
    if (!s.study_key.empty() && !first.study_key.empty() && s.study_key != first.study_key)
      refuse(name_of(names, k),
             fmt::format("its cases differ from those of '{}' (study_key {} against {}): the "
                         "shards were run with other --set overrides, bases or tables",
                         other, s.study_key.substr(0, 12), first.study_key.substr(0, 12)));
    if (s.swept_keys != first.swept_keys)
      refuse(name_of(names, k),
             fmt::format("swept keys [{}] differ from [{}] of '{}'", fmt::join(s.swept_keys, ", "),
                         fmt::join(first.swept_keys, ", "), other));
  }
  int known = 0;  // study_cases: 0 = not recorded; recorded values must agree
  for (std::size_t k = 0; k < shards.size(); ++k) {
    const int n = shards[k].study_cases;
    if (n > 0 && known > 0 && n != known)
      refuse(name_of(names, k),
             fmt::format("a study of {} cases, but an earlier shard says {}", n, known));
    if (n > 0) known = n;
  }
}

}  // namespace

ResultFile merge_shards(std::vector<ResultFile> shards, const std::vector<std::string>& names) {
  if (shards.empty()) refuse("", "merge: no shard files given");
  check_same_study(shards, names);
  ResultFile out = shards.front();
  out.cases.clear();
  for (const auto& s : shards) out.study_cases = std::max(out.study_cases, s.study_cases);
  std::map<int, std::size_t> index_from;       // case index -> shard
  std::map<std::string, std::size_t> id_from;  // case id -> shard
  for (std::size_t k = 0; k < shards.size(); ++k) {
    out.complete = out.complete && shards[k].complete;
    out.created_utc = std::max(out.created_utc, shards[k].created_utc);  // ISO 8601 sorts as time
    for (auto& c : shards[k].cases) {
      if (auto [it, fresh] = index_from.emplace(c.index, k); !fresh)
        refuse(name_of(names, k), fmt::format("case index {} ('{}') is also in '{}'", c.index, c.id,
                                              name_of(names, it->second)));
      if (auto [it, fresh] = id_from.emplace(c.id, k); !fresh)
        refuse(name_of(names, k),
               fmt::format("case id '{}' is also in '{}'", c.id, name_of(names, it->second)));
      out.cases.push_back(std::move(c));
    }
  }
  std::stable_sort(out.cases.begin(), out.cases.end(),
                   [](const ResultCase& a, const ResultCase& b) { return a.index < b.index; });
  const int n =
      out.study_cases > 0 ? out.study_cases : (out.cases.empty() ? 0 : out.cases.back().index + 1);
  std::vector<std::vector<OutcomeTable>> design;
  for (const auto& s : shards) design.push_back(s.design_tables);
  out.design_tables = merge_design_tables(design);
  if (!out.design_tables.empty())  // search/refine: case indices are sparse (study/adaptive.hpp)
    out.complete = out.complete && design_tables_complete(out.design_tables);
  else
    for (int i = 0; i < n && out.complete; ++i) out.complete = index_from.count(i) > 0;
  return out;
}

}  // namespace ccflutter::io
