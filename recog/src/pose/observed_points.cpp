#include <algorithm>
#include <cmath>

#include "pose/recogniser_state.hpp"

namespace lfr::recog::detail {

std::size_t observed_points(const RecogniserFrame& f, std::span<const std::uint8_t> foreground,
                            const Roi& roi, std::span<glm::vec3> out) noexcept {
  if (f.depth.empty() || out.empty() || roi.width <= 0 || roi.height <= 0) {
    return 0;
  }
  const std::int32_t x0 = std::max(roi.x, 0);
  const std::int32_t y0 = std::max(roi.y, 0);
  const std::int32_t x1 = std::min(roi.x + roi.width, static_cast<std::int32_t>(f.k.width));
  const std::int32_t y1 = std::min(roi.y + roi.height, static_cast<std::int32_t>(f.k.height));
  if (x1 <= x0 || y1 <= y0) {
    return 0;
  }
  const auto usable = [&](std::int32_t x, std::int32_t y) noexcept {
    const std::size_t p = static_cast<std::size_t>(y) * f.k.width + static_cast<std::size_t>(x);
    return (foreground.empty() || foreground[p] != 0) && f.depth[p] > 0.0f;
  };
  std::size_t candidates = 0;
  for (std::int32_t y = y0; y < y1; ++y) {
    for (std::int32_t x = x0; x < x1; ++x) {
      candidates += usable(x, y) ? 1U : 0U;
    }
  }
  // The smallest stride that keeps the points within out (a regular grid over the object,
  // not the first rows of it).
  auto stride = static_cast<std::int32_t>(
      std::ceil(std::sqrt(static_cast<double>(candidates) / static_cast<double>(out.size()))));
  stride = std::max(stride, 1);
  std::size_t n = 0;
  for (std::int32_t y = y0; y < y1; y += stride) {
    for (std::int32_t x = x0; x < x1 && n < out.size(); x += stride) {
      if (!usable(x, y)) {
        continue;
      }
      const float z =
          f.depth[static_cast<std::size_t>(y) * f.k.width + static_cast<std::size_t>(x)];
      out[n++] = {(static_cast<float>(x) + 0.5f - f.k.cx) / f.k.fx * z,
                  (static_cast<float>(y) + 0.5f - f.k.cy) / f.k.fy * z, z};
    }
  }
  return n;
}

}  // namespace lfr::recog::detail
