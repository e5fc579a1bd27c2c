#pragma once
// Whether the tests must have a GLES 3 context: in CI (CI=true) a missing GL stack is a
// failure, not a skip, since CI runs on llvmpipe; elsewhere a machine without EGL skips.

#include <cstdlib>
#include <string_view>

namespace lfr::testing {

// Whether this runs in CI (CI=true), where the environment is complete.
[[nodiscard]] inline bool in_ci() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string_view(ci) == "true";
}

[[nodiscard]] inline bool gl_required() {
  return in_ci();
}

}  // namespace lfr::testing
