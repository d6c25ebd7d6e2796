#pragma once
// Provenance of this build (docs/DESIGN.md §5): recorded in every result file and per case.

namespace ccflutter {
/// Semantic version of this build, e.g. "0.1.0".
const char* software_version();
/// Git commit the build was configured from, with "-dirty" when tracked files differed from it;
/// "unknown" outside a checkout.
const char* git_commit();
/// SHA-256 (hex) of the numerics sources and the toolchain, computed at build time by
/// cmake/numerics_hash.cmake; part of every case key (docs/DESIGN.md §4).
const char* numerics_hash();
}  // namespace ccflutter
