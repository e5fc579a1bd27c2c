#include <algorithm>
#include <cmath>

#include "lfr/recog/luma.hpp"
#include "pose/recogniser_state.hpp"

namespace lfr::recog::detail {
namespace {

// The frame pixels [first, last) under crop pixel i of a window starting at `origin`.
struct Span1 {
  std::int32_t first;
  std::int32_t last;
};

Span1 under(float origin, float scale, std::uint32_t i, std::uint32_t limit) noexcept {
  // Edge coordinates: frame pixel p spans [p, p + 1), crop pixel i spans [a, b).
  const float a = origin + static_cast<float>(i) / scale;
  const float b = origin + static_cast<float>(i + 1) / scale;
  std::int32_t first = 0;
  std::int32_t last = 0;
  if (b - a < 1.0f) {  // upsampling: the frame pixel under the crop pixel's centre
    first = static_cast<std::int32_t>(std::floor(0.5f * (a + b)));
    last = first + 1;
  } else {  // downsampling: the whole pixels nearest its edges
    first = static_cast<std::int32_t>(std::floor(a + 0.5f));
    last = std::max(first + 1, static_cast<std::int32_t>(std::floor(b + 0.5f)));
  }
  const auto n = static_cast<std::int32_t>(limit);
  return {std::clamp(first, 0, n), std::clamp(last, 0, n)};
}

template <typename Body>
void for_each_crop_pixel(const CropWindow& w, std::uint32_t frame_width, std::uint32_t frame_height,
                         Body&& body) noexcept {
  for (std::uint32_t j = 0; j < w.height; ++j) {
    const Span1 ys = under(w.y0, w.scale, j, frame_height);
    for (std::uint32_t i = 0; i < w.width; ++i) {
      const Span1 xs = under(w.x0, w.scale, i, frame_width);
      body(std::size_t{j} * w.width + i, xs, ys);
    }
  }
}

}  // namespace

lf::Intrinsics CropWindow::intrinsics(const lf::Intrinsics& k) const noexcept {
  lf::Intrinsics c;
  c.fx = k.fx * scale;
  c.fy = k.fy * scale;
  // Edge coordinates (pixel i spans [i, i + 1)), as the renderers project.
  c.cx = (k.cx - x0) * scale;
  c.cy = (k.cy - y0) * scale;
  c.width = width;
  c.height = height;
  return c;
}

CropWindow crop_window(const Roi& roi, float margin, std::uint32_t size) noexcept {
  const float w = static_cast<float>(std::max(roi.width, 1));
  const float h = static_cast<float>(std::max(roi.height, 1));
  const float pad = margin * std::max(w, h);
  CropWindow c;
  c.x0 = static_cast<float>(roi.x) - pad;
  c.y0 = static_cast<float>(roi.y) - pad;
  const float big_w = w + 2.0f * pad;
  const float big_h = h + 2.0f * pad;
  c.scale = static_cast<float>(size) / std::max(big_w, big_h);
  c.width = std::clamp(static_cast<std::uint32_t>(std::lround(big_w * c.scale)), 1U, size);
  c.height = std::clamp(static_cast<std::uint32_t>(std::lround(big_h * c.scale)), 1U, size);
  return c;
}

void crop_rgb(const RecogniserFrame& f, std::span<const std::uint8_t> mask, const CropWindow& w,
              MaskedColour masked, std::span<std::uint8_t> out) noexcept {
  const std::uint32_t fw = f.k.width;
  for_each_crop_pixel(w, fw, f.k.height, [&](std::size_t o, Span1 xs, Span1 ys) {
    // [0]: every pixel (black where masked out, for black_outside); [1]: the masked ones.
    std::array<std::array<std::uint32_t, 3>, 2> sum{};
    std::array<std::uint32_t, 2> n{};
    for (std::int32_t y = ys.first; y < ys.last; ++y) {
      for (std::int32_t x = xs.first; x < xs.last; ++x) {
        const std::size_t p = static_cast<std::size_t>(y) * fw + static_cast<std::size_t>(x);
        const bool in = mask.empty() || mask[p] != 0;
        ++n[0];
        n[1] += in ? 1U : 0U;
        for (std::size_t c = 0; c < 3; ++c) {
          const std::uint32_t v = f.rgb[3 * p + c];
          sum[0][c] += in || masked != MaskedColour::black_outside ? v : 0U;
          sum[1][c] += in ? v : 0U;
        }
      }
    }
    const std::size_t use = masked == MaskedColour::object_first && n[1] > 0 ? 1 : 0;
    for (std::size_t c = 0; c < 3; ++c) {
      out[3 * o + c] = n[use] == 0 ? std::uint8_t{0}
                                   : static_cast<std::uint8_t>((sum[use][c] + n[use] / 2) / n[use]);
    }
  });
}

void crop_grey(const RecogniserFrame& f, const CropWindow& w,
               std::span<std::uint8_t> out) noexcept {
  const std::uint32_t fw = f.k.width;
  for_each_crop_pixel(w, fw, f.k.height, [&](std::size_t o, Span1 xs, Span1 ys) {
    std::uint32_t sum = 0;
    std::uint32_t n = 0;
    for (std::int32_t y = ys.first; y < ys.last; ++y) {
      for (std::int32_t x = xs.first; x < xs.last; ++x) {
        sum += luma(&f.rgb[3 * (static_cast<std::size_t>(y) * fw + static_cast<std::size_t>(x))]);
        ++n;
      }
    }
    out[o] = n == 0 ? std::uint8_t{0} : static_cast<std::uint8_t>((sum + n / 2) / n);
  });
}

void crop_depth(const RecogniserFrame& f, std::span<const std::uint8_t> mask, const CropWindow& w,
                std::span<float> out) noexcept {
  const std::uint32_t fw = f.k.width;
  for_each_crop_pixel(w, fw, f.k.height, [&](std::size_t o, Span1 xs, Span1 ys) {
    float sum = 0.0f;
    std::uint32_t n = 0;
    for (std::int32_t y = ys.first; y < ys.last; ++y) {
      for (std::int32_t x = xs.first; x < xs.last; ++x) {
        const std::size_t p = static_cast<std::size_t>(y) * fw + static_cast<std::size_t>(x);
        if (f.depth[p] > 0.0f && (mask.empty() || mask[p] != 0)) {
          sum += f.depth[p];
          ++n;
        }
      }
    }
    out[o] = n == 0 ? 0.0f : sum / static_cast<float>(n);
  });
}

void crop_mask(std::span<const std::uint8_t> mask, std::uint32_t frame_width,
               std::uint32_t frame_height, const CropWindow& w,
               std::span<std::uint8_t> out) noexcept {
  for_each_crop_pixel(w, frame_width, frame_height, [&](std::size_t o, Span1 xs, Span1 ys) {
    std::uint32_t set = 0;
    std::uint32_t n = 0;
    for (std::int32_t y = ys.first; y < ys.last; ++y) {
      for (std::int32_t x = xs.first; x < xs.last; ++x) {
        set += mask[static_cast<std::size_t>(y) * frame_width + static_cast<std::size_t>(x)] != 0
                   ? 1U
                   : 0U;
        ++n;
      }
    }
    out[o] = n != 0 && 2 * set >= n ? 255 : 0;
  });
}

}  // namespace lfr::recog::detail
