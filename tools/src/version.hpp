#pragma once
// What `lfr --version` reports: the build's identity and the optional parts compiled in.

#include <nlohmann/json.hpp>
#include <string>

namespace lfr::tools {

[[nodiscard]] nlohmann::ordered_json version_info();
[[nodiscard]] std::string version_text();

}  // namespace lfr::tools
