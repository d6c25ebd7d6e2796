#pragma once
// Case keys (docs/DESIGN.md §4): a hash of what determines a case's results, so that a rerun can
// skip cases whose key is cached and recompute exactly the cases whose physics changed.

#include <string>

#include "ccflutter/study/config.hpp"
#include "ccflutter/study/value.hpp"

namespace ccflutter::study {

/// The physical content of a resolved config, as hashed: `description` dropped, every
/// `airfoil.file` replaced by "sha256:<content hash>" of the file it names (so renaming or
/// moving a table keeps the key, editing it changes it), booleans spelled true/false.
/// Throws InputError if a referenced file cannot be read.
Value physical_config(const Value& resolved_tree, InputCache& cache);

/// Hex SHA-256 of the numerics hash and canonical(physical_config(resolved_tree)): numbers in
/// shortest round-trip form and map keys sorted, so that key order, 3 vs 3.0, flow vs block
/// style and base vs set do not matter. `numerics` is the hash of the sources that can change a
/// result (ccflutter::numerics_hash(), computed at build time by cmake/numerics_hash.cmake), so a
/// change to any of them gives every case a new key. Throws InputError if a referenced file
/// cannot be read.
std::string case_key(const Value& resolved_tree, InputCache& cache, const std::string& numerics);
/// The key under this build's numerics hash.
std::string case_key(const Value& resolved_tree, InputCache& cache);

}  // namespace ccflutter::study
