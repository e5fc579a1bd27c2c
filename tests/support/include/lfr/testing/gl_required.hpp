#pragma once
// Whether the tests must have a GLES 3 context: in CI (CI=true) a missing GL stack is a
// failure, not a skip, since CI runs on llvmpipe; elsewhere a machine without EGL skips.

#include <cstdlib>
#include <string_view>

namespace lfr::testing {

[[nodiscard]] inline bool gl_required() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string_view(ci) == "true";
}

}  // namespace lfr::testing
