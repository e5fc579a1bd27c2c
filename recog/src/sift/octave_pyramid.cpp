#include "lfr/recog/sift/octave_pyramid.hpp"

#include <algorithm>

namespace lfr::recog {
namespace {

constexpr float kTaps[5] = {1.0f / 16, 4.0f / 16, 6.0f / 16, 4.0f / 16, 1.0f / 16};

std::uint32_t clamp_index(std::int64_t i, std::uint32_t n) noexcept {
  return static_cast<std::uint32_t>(std::clamp<std::int64_t>(i, 0, std::int64_t{n} - 1));
}

}  // namespace

OctavePyramid::OctavePyramid(std::uint32_t max_width, std::uint32_t max_height, int levels,
                             int channels)
    : max_width_(max_width), max_height_(max_height), max_levels_(levels), channels_(channels) {}

expected<OctavePyramid, Error> OctavePyramid::create(std::uint32_t max_width,
                                                     std::uint32_t max_height, int levels,
                                                     int channels) {
  if (max_width < 1 || max_height < 1 || max_width > 16384 || max_height > 16384 || levels < 1 ||
      levels > kMaxLevels || (channels != 1 && channels != 3)) {
    return unexpected(Error::invalid_input);
  }
  OctavePyramid p(max_width, max_height, levels, channels);
  std::size_t total = 0;
  std::uint32_t w = max_width;
  std::uint32_t h = max_height;
  const auto c = static_cast<std::size_t>(channels);
  for (int i = 0; i < levels && w >= 1 && h >= 1; ++i) {
    p.offsets_[i] = total;
    total += std::size_t{w} * h * c;
    w /= 2;
    h /= 2;
  }
  p.storage_.resize(total);
  p.scratch_.resize(std::size_t{max_width / 2 + 1} * max_height * c);
  return p;
}

expected<void, Error> OctavePyramid::check(std::uint32_t width, std::uint32_t height,
                                           std::size_t stride,
                                           std::size_t min_stride) const noexcept {
  if (width < 1 || height < 1 || width > max_width_ || height > max_height_ ||
      stride < min_stride) {
    return unexpected(Error::invalid_input);
  }
  return {};
}

expected<void, Error> OctavePyramid::build_rgb8(const std::uint8_t* rgb, std::uint32_t width,
                                                std::uint32_t height, std::size_t stride) noexcept {
  if (channels_ != 3 || rgb == nullptr) {
    return unexpected(Error::invalid_input);
  }
  if (auto ok = check(width, height, stride, std::size_t{width} * 3); !ok) {
    return ok;
  }
  float* out = storage_.data();
  for (std::uint32_t y = 0; y < height; ++y) {
    const std::uint8_t* row = rgb + y * stride;
    for (std::size_t i = 0; i < std::size_t{width} * 3; ++i) {
      *out++ = static_cast<float>(row[i]);
    }
  }
  widths_[0] = width;
  heights_[0] = height;
  reduce(0);
  return {};
}

expected<void, Error> OctavePyramid::build_grey(const float* grey, std::uint32_t width,
                                                std::uint32_t height, std::size_t stride) noexcept {
  if (channels_ != 1 || grey == nullptr) {
    return unexpected(Error::invalid_input);
  }
  if (auto ok = check(width, height, stride, width); !ok) {
    return ok;
  }
  for (std::uint32_t y = 0; y < height; ++y) {
    std::copy_n(grey + y * stride, width, storage_.data() + std::size_t{y} * width);
  }
  widths_[0] = width;
  heights_[0] = height;
  reduce(0);
  return {};
}

// Levels from+1 .. : filter horizontally at the even columns only (into scratch), then
// vertically at the even rows only: a quarter of the work of filtering everything.
void OctavePyramid::reduce(int from) noexcept {
  const auto c = static_cast<std::size_t>(channels_);
  built_ = from + 1;
  for (int i = from; i + 1 < max_levels_; ++i) {
    const std::uint32_t w = widths_[i];
    const std::uint32_t h = heights_[i];
    const std::uint32_t ow = w / 2;
    const std::uint32_t oh = h / 2;
    if (ow < 1 || oh < 1) {
      break;
    }
    const float* in = storage_.data() + offsets_[i];
    for (std::uint32_t y = 0; y < h; ++y) {
      const float* row = in + std::size_t{y} * w * c;
      float* s = scratch_.data() + std::size_t{y} * ow * c;
      for (std::uint32_t x = 0; x < ow; ++x) {
        for (std::size_t ch = 0; ch < c; ++ch) {
          float sum = 0.0f;
          for (int k = -2; k <= 2; ++k) {
            sum += kTaps[k + 2] * row[clamp_index(2 * std::int64_t{x} + k, w) * c + ch];
          }
          s[x * c + ch] = sum;
        }
      }
    }
    float* out = storage_.data() + offsets_[i + 1];
    for (std::uint32_t y = 0; y < oh; ++y) {
      float* o = out + std::size_t{y} * ow * c;
      for (std::size_t x = 0; x < std::size_t{ow} * c; ++x) {
        float sum = 0.0f;
        for (int k = -2; k <= 2; ++k) {
          sum += kTaps[k + 2] *
                 scratch_[std::size_t{clamp_index(2 * std::int64_t{y} + k, h)} * ow * c + x];
        }
        o[x] = sum;
      }
    }
    widths_[i + 1] = ow;
    heights_[i + 1] = oh;
    built_ = i + 2;
  }
}

PyramidLevel OctavePyramid::level(int i) const noexcept {
  if (i < 0 || i >= built_) {
    return {};
  }
  return {storage_.data() + offsets_[i], widths_[i], heights_[i], channels_};
}

}  // namespace lfr::recog
