#pragma once
// Case keys (DESIGN.md §4): a hash of what determines a case's results, so that a rerun can
// skip cases whose key is cached and recompute exactly the cases whose physics changed.

#include <string>

#include "ccflutter/study/config.hpp"
#include "ccflutter/study/value.hpp"

namespace ccflutter::study {

/// Version of the numerics that turn a config into results: bump when results change
/// (a model, solver, tolerance or default changes), so that every cached case is recomputed.
constexpr int kNumericsVersion = 1;

/// The physical content of a resolved config, as hashed: `description` dropped, every
/// `airfoil.file` replaced by "sha256:<content hash>" of the file it names (so renaming or
/// moving a table keeps the key, editing it changes it), booleans spelled true/false.
/// Throws InputError if a referenced file cannot be read.
Value physical_config(const Value& resolved_tree, InputCache& cache);

/// Hex SHA-256 of kNumericsVersion and canonical(physical_config(resolved_tree)): numbers in
/// shortest round-trip form and map keys sorted, so that key order, 3 vs 3.0, flow vs block
/// style and base vs set do not matter. Throws InputError if a referenced file cannot be read.
std::string case_key(const Value& resolved_tree, InputCache& cache);

}  // namespace ccflutter::study
