#include <algorithm>
#include <cmath>

#include "pose/recogniser_state.hpp"

namespace lfr::recog::detail {
namespace {

// Depths within this much beyond the largest object's diameter of the nearest are foreground.
constexpr float kDepthBandMargin = 0.02f;  // metres
// The nearest depth is a low percentile, not the minimum: ToF noise and flying pixels.
constexpr float kNearPercentile = 0.02f;
// The foreground's box spans these percentiles of its rows and columns (stray pixels).
constexpr float kBoxPercentile = 0.01f;

Roi clip(const Roi& r, std::uint32_t width, std::uint32_t height) noexcept {
  const std::int32_t x0 = std::clamp(r.x, 0, static_cast<std::int32_t>(width));
  const std::int32_t y0 = std::clamp(r.y, 0, static_cast<std::int32_t>(height));
  const std::int32_t x1 = std::clamp(r.x + r.width, 0, static_cast<std::int32_t>(width));
  const std::int32_t y1 = std::clamp(r.y + r.height, 0, static_cast<std::int32_t>(height));
  return {x0, y0, x1 - x0, y1 - y0};
}

// The value at share q of the n values in `v` (reorders them).
float percentile(std::span<float> v, std::size_t n, float q) noexcept {
  const auto at = static_cast<std::size_t>(q * static_cast<float>(n - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(at),
                   v.begin() + static_cast<std::ptrdiff_t>(n));
  return v[at];
}

// The first index at which the running sum of counts passes `target`.
std::int32_t passing(std::span<const std::uint32_t> counts, std::uint64_t target) noexcept {
  std::uint64_t sum = 0;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    sum += counts[i];
    if (sum > target) {
      return static_cast<std::int32_t>(i);
    }
  }
  return static_cast<std::int32_t>(counts.size()) - 1;
}

// The box of the foreground's rows and columns between kBoxPercentile and its complement.
Roi foreground_box(std::span<const std::uint8_t> fg, std::uint32_t width, std::uint32_t height,
                   std::span<std::uint32_t> counts) noexcept {
  const auto cols = counts.first(width);
  const auto rows = counts.subspan(width, height);
  std::fill(cols.begin(), cols.end(), 0U);
  std::fill(rows.begin(), rows.end(), 0U);
  std::uint64_t total = 0;
  for (std::uint32_t y = 0; y < height; ++y) {
    for (std::uint32_t x = 0; x < width; ++x) {
      if (fg[std::size_t{y} * width + x] != 0) {
        ++cols[x];
        ++rows[y];
        ++total;
      }
    }
  }
  if (total == 0) {
    return {0, 0, static_cast<std::int32_t>(width), static_cast<std::int32_t>(height)};
  }
  const auto lo = static_cast<std::uint64_t>(kBoxPercentile * static_cast<float>(total));
  const std::uint64_t hi = total - 1 - lo;
  const std::int32_t x0 = passing(cols, lo);
  const std::int32_t x1 = passing(cols, hi);
  const std::int32_t y0 = passing(rows, lo);
  const std::int32_t y1 = passing(rows, hi);
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

}  // namespace

Found find_object(const RecogniserFrame& f, float max_radius, std::span<float> scratch,
                  std::span<std::uint32_t> counts, std::span<std::uint8_t> foreground) noexcept {
  const std::uint32_t w = f.k.width;
  const std::uint32_t h = f.k.height;
  const Roi whole{0, 0, static_cast<std::int32_t>(w), static_cast<std::int32_t>(h)};
  Found found;
  found.roi = f.roi ? clip(*f.roi, w, h) : whole;
  const Roi& r = found.roi;
  if (!f.mask.empty()) {
    std::copy(f.mask.begin(), f.mask.end(), foreground.begin());
    found.has_mask = true;
  } else if (!f.depth.empty()) {
    // The nearest depths of the region, from every second pixel of every second row.
    std::size_t n = 0;
    for (std::int32_t y = r.y; y < r.y + r.height; y += 2) {
      for (std::int32_t x = r.x; x < r.x + r.width && n < scratch.size(); x += 2) {
        const float z = f.depth[static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x)];
        if (z > 0.0f) {
          scratch[n++] = z;
        }
      }
    }
    if (n == 0) {
      return found;
    }
    const float far =
        percentile(scratch, n, kNearPercentile) + 2.0f * max_radius + kDepthBandMargin;
    std::fill(foreground.begin(), foreground.end(), std::uint8_t{0});
    for (std::int32_t y = r.y; y < r.y + r.height; ++y) {
      for (std::int32_t x = r.x; x < r.x + r.width; ++x) {
        const std::size_t p = static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x);
        foreground[p] = f.depth[p] > 0.0f && f.depth[p] <= far ? 255 : 0;
      }
    }
    found.has_mask = true;
  }
  if (!found.has_mask) {
    return found;
  }
  if (!f.roi) {
    found.roi = foreground_box(foreground.first(std::size_t{w} * h), w, h, counts);
  }
  if (!f.depth.empty()) {
    std::size_t n = 0;
    for (std::int32_t y = found.roi.y; y < found.roi.y + found.roi.height; y += 2) {
      for (std::int32_t x = found.roi.x; x < found.roi.x + found.roi.width && n < scratch.size();
           x += 2) {
        const std::size_t p = static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x);
        if (foreground[p] != 0 && f.depth[p] > 0.0f) {
          scratch[n++] = f.depth[p];
        }
      }
    }
    found.median_depth = n == 0 ? 0.0f : percentile(scratch, n, 0.5f);
  }
  return found;
}

}  // namespace lfr::recog::detail
