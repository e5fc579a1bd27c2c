#include <algorithm>
#include <array>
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
// Colour without depth: the ring around the ROI, this share of its larger side wide (at
// least kMinRing pixels), is the background's sample; colours (8 levels per channel) that
// make up at least kBackgroundBin of it are background inside the ROI too.
constexpr float kRingShare = 0.1f;
constexpr std::int32_t kMinRing = 2;
constexpr float kBackgroundBin = 0.005f;
constexpr std::size_t kMinRingPixels = 64;
// A mask that keeps less or more of the ROI than this explains nothing (the ring's colours
// are the object's, or none of them is): no mask.
constexpr float kMinForeground = 0.1f;
constexpr float kMaxForeground = 0.95f;

std::uint32_t colour_bin(const std::uint8_t* rgb) noexcept {
  return (std::uint32_t{rgb[0]} >> 5U) << 6U | (std::uint32_t{rgb[1]} >> 5U) << 3U |
         std::uint32_t{rgb[2]} >> 5U;
}

// The ROI's pixels whose colour is rare in the ring around it, into `foreground`; false (and
// `foreground` undefined) where that says nothing.
bool colour_foreground(const RecogniserFrame& f, const Roi& r,
                       std::span<std::uint8_t> foreground) noexcept {
  const auto w = static_cast<std::int32_t>(f.k.width);
  const auto h = static_cast<std::int32_t>(f.k.height);
  const std::int32_t band = std::max(
      kMinRing,
      static_cast<std::int32_t>(kRingShare * static_cast<float>(std::max(r.width, r.height))));
  const std::int32_t x0 = std::max(r.x - band, 0);
  const std::int32_t y0 = std::max(r.y - band, 0);
  const std::int32_t x1 = std::min(r.x + r.width + band, w);
  const std::int32_t y1 = std::min(r.y + r.height + band, h);
  std::array<std::uint32_t, 512> bins{};
  std::size_t ring = 0;
  for (std::int32_t y = y0; y < y1; ++y) {
    const bool row_inside = y >= r.y && y < r.y + r.height;
    for (std::int32_t x = x0; x < x1; ++x) {
      if (row_inside && x >= r.x && x < r.x + r.width) {
        x = r.x + r.width - 1;  // skip the ROI itself
        continue;
      }
      ++bins[colour_bin(
          &f.rgb[3 * (static_cast<std::size_t>(y) * f.k.width + static_cast<std::size_t>(x))])];
      ++ring;
    }
  }
  if (ring < kMinRingPixels) {
    return false;
  }
  const auto common = static_cast<std::uint32_t>(kBackgroundBin * static_cast<float>(ring));
  std::fill(foreground.begin(), foreground.end(), std::uint8_t{0});
  std::size_t kept = 0;
  for (std::int32_t y = r.y; y < r.y + r.height; ++y) {
    for (std::int32_t x = r.x; x < r.x + r.width; ++x) {
      const std::size_t p = static_cast<std::size_t>(y) * f.k.width + static_cast<std::size_t>(x);
      const bool object = bins[colour_bin(&f.rgb[3 * p])] <= common;
      foreground[p] = object ? 255 : 0;
      kept += object ? 1U : 0U;
    }
  }
  const auto share =
      static_cast<float>(kept) / static_cast<float>(std::int64_t{r.width} * r.height);
  return share >= kMinForeground && share <= kMaxForeground;
}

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

Found find_object(const RecogniserFrame& f, float max_radius, bool colour_mask,
                  std::span<float> scratch, std::span<std::uint32_t> counts,
                  std::span<std::uint8_t> foreground) noexcept {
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
      // A depth camera that sees nothing in range sees no object: what the colour image
      // alone would offer here is the whole frame, and in an empty scene that is a guess.
      found.roi.width = 0;
      found.roi.height = 0;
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
  } else if (f.roi && colour_mask && r.width > 0 && r.height > 0) {
    found.has_mask = colour_foreground(f, r, foreground);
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
