#pragma once
#include <string>

namespace uneven {
/// Semantic version of this build, e.g. "0.1.0".
const char* version();
/// Short git commit the build was configured from, or "unknown".
const char* git_commit();
}  // namespace uneven
