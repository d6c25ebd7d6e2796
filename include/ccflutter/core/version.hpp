#pragma once

namespace ccflutter {
/// Semantic version of this build, e.g. "0.1.0".
const char* software_version();
/// Git commit the build was configured from ("unknown" outside a checkout).
const char* git_commit();
}  // namespace ccflutter
