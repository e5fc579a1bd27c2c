#pragma once
// A colour channel in [0, 1] as the byte a map or a view stores. Internal to lf.

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace lfr::lf::detail {

[[nodiscard]] inline std::uint8_t to_u8(float c) noexcept {
  return static_cast<std::uint8_t>(std::lround(std::clamp(c, 0.0f, 1.0f) * 255.0f));
}

}  // namespace lfr::lf::detail
