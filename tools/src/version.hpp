#pragma once
// What `lfr --version` reports: the build's identity and the optional parts compiled in.

#include <nlohmann/json.hpp>
#include <string>

namespace lfr::tools {

// The GL stack a GLES renderer would get here: platform, renderer, version; or why none.
[[nodiscard]] nlohmann::ordered_json gl_info();
[[nodiscard]] nlohmann::ordered_json version_info();
[[nodiscard]] std::string version_text();

}  // namespace lfr::tools
