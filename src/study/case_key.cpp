#include "ccflutter/study/case_key.hpp"

#include <fmt/format.h>

#include "ccflutter/core/version.hpp"

namespace ccflutter::study {

namespace {

// Keys that document a config but do not change its results.
const char* const kNonPhysicalKeys[] = {"description"};

void normalise(Value& v, InputCache& cache) {
  if (v.is_sequence()) {
    for (auto& item : v.items()) normalise(item, cache);
    return;
  }
  if (v.is_scalar()) {
    // "True" and "true" are the same boolean; canonical() would keep the spelling.
    if (const auto b = v.as_bool()) v = Value::scalar(*b ? "true" : "false", v.location());
    return;
  }
  if (!v.is_map()) return;
  for (auto& e : v.entries()) {
    Value* file = e.key == "airfoil" && e.value.is_map() ? e.value.find("file") : nullptr;
    if (file && file->is_scalar()) {
      const std::string path = resolve_relative(file->text(), file->location());
      *file = Value::scalar("sha256:" + cache.content_hash(path), file->location(), true);
    }
    normalise(e.value, cache);
  }
}

}  // namespace

Value physical_config(const Value& resolved_tree, InputCache& cache) {
  Value v = resolved_tree;
  if (v.is_map())
    for (const char* key : kNonPhysicalKeys) v.erase(key);
  normalise(v, cache);
  return v;
}

std::string case_key(const Value& resolved_tree, InputCache& cache, const std::string& numerics) {
  const std::string text = fmt::format("ccflutter case key\nnumerics {}\n{}", numerics,
                                       canonical(physical_config(resolved_tree, cache)));
  return sha256_hex(text);
}

std::string case_key(const Value& resolved_tree, InputCache& cache) {
  return case_key(resolved_tree, cache, numerics_hash());
}

}  // namespace ccflutter::study
