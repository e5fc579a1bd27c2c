#include "lfr/hal/tof/tof_decoder.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace lfr::hal {
namespace {

constexpr std::uint32_t kOutside = std::numeric_limits<std::uint32_t>::max();

bool valid(const TofDecoderConfig& c) noexcept {
  return c.width >= 1 && c.width <= kTofMaxSide && c.height >= 1 && c.height <= kTofMaxSide &&
         c.intrinsics.fx > 0.0f && c.intrinsics.fy > 0.0f && std::isfinite(c.intrinsics.cx) &&
         std::isfinite(c.intrinsics.cy) && c.min_amplitude >= 0.0f &&
         c.flying_pixel_ratio >= 0.0f && c.flying_pixel_ratio < 1.0f && c.saturation >= 1;
}

// Whether d differs from both a and b by more than `limit` (neighbours without depth never
// count as different: a pixel beside a hole is not flying for that).
bool unlike_both(float d, float a, float b, float limit) noexcept {
  return a > 0.0f && b > 0.0f && std::fabs(d - a) > limit && std::fabs(d - b) > limit;
}

}  // namespace

expected<TofDecoder, Error> TofDecoder::create(const TofDecoderConfig& config) {
  if (!valid(config)) {
    return unexpected(Error::invalid_configuration);
  }
  TofDecoder dec(config);
  const std::size_t n = std::size_t{config.width} * config.height;
  dec.source_.resize(n);
  dec.z_per_radial_.resize(n);
  dec.scratch_.resize(n);
  const Intrinsics& k = config.intrinsics;
  for (std::uint32_t v = 0; v < config.height; ++v) {
    for (std::uint32_t u = 0; u < config.width; ++u) {
      const std::size_t i = std::size_t{v} * config.width + u;
      // The output pixel's ray: a pinhole ray when undistorting (the image is remapped to
      // the ideal camera), else the sensor pixel's true ray, which passes through its
      // distorted position.
      const double xu = (u - double(k.cx)) / k.fx;
      const double yu = (v - double(k.cy)) / k.fy;
      const auto [x, y] =
          config.undistort ? std::array{xu, yu} : hal::undistort(config.distortion, xu, yu);
      dec.z_per_radial_[i] = static_cast<float>(1.0 / std::sqrt(x * x + y * y + 1.0));
      if (!config.undistort || config.distortion.none()) {
        dec.source_[i] = static_cast<std::uint32_t>(i);
        continue;
      }
      // Where the lens images the ideal ray on the sensor; the nearest sensor pixel, since
      // depth must not be interpolated across edges.
      const auto [xd, yd] = distort(config.distortion, x, y);
      const long su = std::lround(xd * k.fx + k.cx);
      const long sv = std::lround(yd * k.fy + k.cy);
      dec.source_[i] = su < 0 || sv < 0 || su >= long(config.width) || sv >= long(config.height)
                           ? kOutside
                           : static_cast<std::uint32_t>(sv * long(config.width) + su);
    }
  }
  return dec;
}

expected<TofDecodeStats, Error> TofDecoder::decode(const TofFrameView& frame,
                                                   TofImages out) noexcept {
  const std::size_t n = source_.size();
  const auto fits = [n](std::span<float> s) { return s.empty() || s.size() == n; };
  if (frame.payload == nullptr || frame.header.width != config_.width ||
      frame.header.height != config_.height || frame.header.modulation_hz == 0 ||
      out.depth_m.size() != n || !fits(out.amplitude) || !fits(out.intensity)) {
    return unexpected(Error::invalid_configuration);
  }
  TofDecodeStats stats;
  const float to_metres = static_cast<float>(
      kSpeedOfLight / (4.0 * std::numbers::pi * double(frame.header.modulation_hz)));
  constexpr float kTwoPi = 2.0f * std::numbers::pi_v<float>;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t s = source_[i];
    float depth = 0.0f;
    float amplitude = 0.0f;
    float intensity = 0.0f;
    if (s == kOutside) {
      ++stats.outside;
    } else {
      const int a0 = frame.sample(0, s);
      const int a1 = frame.sample(1, s);
      const int a2 = frame.sample(2, s);
      const int a3 = frame.sample(3, s);
      const auto i_part = static_cast<float>(a0 - a2);
      const auto q_part = static_cast<float>(a3 - a1);
      amplitude = 0.5f * std::sqrt(i_part * i_part + q_part * q_part);
      intensity = 0.25f * static_cast<float>(a0 + a1 + a2 + a3);
      if (std::max({a0, a1, a2, a3}) >= config_.saturation) {
        ++stats.saturated;
      } else if (amplitude < config_.min_amplitude) {
        ++stats.low_amplitude;
      } else {
        float phase = std::atan2(q_part, i_part);
        phase = phase < 0.0f ? phase + kTwoPi : phase;
        depth = phase * to_metres * z_per_radial_[i];
      }
    }
    out.depth_m[i] = depth;
    if (!out.amplitude.empty()) {
      out.amplitude[i] = amplitude;
    }
    if (!out.intensity.empty()) {
      out.intensity[i] = intensity;
    }
  }
  if (config_.flying_pixel_ratio > 0.0f) {
    stats.flying = filter_flying_pixels(out.depth_m, config_.width, config_.height,
                                        config_.flying_pixel_ratio, scratch_);
  }
  stats.valid = n - stats.outside - stats.saturated - stats.low_amplitude - stats.flying;
  return stats;
}

expected<std::size_t, Error> TofDecoder::unwrap(std::span<const float> depth_f1, std::uint32_t f1,
                                                std::span<const float> depth_f2, std::uint32_t f2,
                                                float max_range_m, float tolerance_m,
                                                std::span<float> out) const noexcept {
  const std::size_t n = z_per_radial_.size();
  if (depth_f1.size() != n || depth_f2.size() != n || out.size() != n || f1 == 0 || f2 == 0 ||
      f1 == f2 || !(max_range_m > 0.0f) || !(tolerance_m > 0.0f)) {
    return unexpected(Error::invalid_configuration);
  }
  const auto r1 = static_cast<float>(unambiguous_range_m(f1));
  const auto r2 = static_cast<float>(unambiguous_range_m(f2));
  const int wraps1 = static_cast<int>(std::ceil(max_range_m / r1));
  const int wraps2 = static_cast<int>(std::ceil(max_range_m / r2));
  std::size_t unwrapped = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const float k = z_per_radial_[i];
    const float a = depth_f1[i] / k;  // radial distances
    const float b = depth_f2[i] / k;
    float best = 0.0f;
    if (depth_f1[i] > 0.0f && depth_f2[i] > 0.0f) {
      float best_gap = tolerance_m;
      for (int m = 0; m < wraps1; ++m) {
        const float da = a + static_cast<float>(m) * r1;
        for (int l = 0; l < wraps2; ++l) {
          const float db = b + static_cast<float>(l) * r2;
          const float gap = std::fabs(da - db);
          if (gap < best_gap && 0.5f * (da + db) <= max_range_m) {
            best_gap = gap;
            best = 0.5f * (da + db);
          }
        }
      }
    }
    out[i] = best * k;
    unwrapped += best > 0.0f ? 1U : 0U;
  }
  return unwrapped;
}

std::size_t filter_flying_pixels(std::span<float> depth, std::uint16_t width, std::uint16_t height,
                                 float ratio, std::span<float> before) noexcept {
  std::copy(depth.begin(), depth.end(), before.begin());
  std::size_t marked = 0;
  const std::size_t w = width;
  for (std::size_t y = 0; y < height; ++y) {
    for (std::size_t x = 0; x < w; ++x) {
      const std::size_t i = y * w + x;
      const float d = before[i];
      if (d <= 0.0f) {
        continue;
      }
      const float limit = ratio * d;
      const bool row = x > 0 && x + 1 < w && unlike_both(d, before[i - 1], before[i + 1], limit);
      const bool column =
          y > 0 && y + 1 < height && unlike_both(d, before[i - w], before[i + w], limit);
      if (row || column) {
        depth[i] = 0.0f;
        ++marked;
      }
    }
  }
  return marked;
}

}  // namespace lfr::hal
