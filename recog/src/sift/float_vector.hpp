#pragma once
// SIFT's four-float helpers: platform's f32x4 (SSE on x86-64, NEON on aarch64) and an atan2.

#include <cmath>
#include <numbers>

#include "lfr/platform/float4.hpp"

namespace lfr::recog::detail {

using lfr::abs4;
using lfr::f32x4;
using lfr::i32x4;
using lfr::kLanes;
using lfr::load4;
using lfr::splat4;
using lfr::sqrt4;
using lfr::store4;

// atan2(y, x) in [0, 2pi), to about 1e-5 rad (OpenCV's fastAtan2 polynomial), lane by lane
// with selects instead of branches. fast_atan2 below is the same arithmetic for one value.
inline constexpr float kAtanP1 = 0.9997878412794807f;
inline constexpr float kAtanP3 = -0.3258083974640975f;
inline constexpr float kAtanP5 = 0.1555786518463281f;
inline constexpr float kAtanP7 = -0.04432655554792128f;

inline f32x4 atan2_4(f32x4 y, f32x4 x) noexcept {
  constexpr float half_pi = std::numbers::pi_v<float> / 2;
  const f32x4 ax = abs4(x);
  const f32x4 ay = abs4(y);
  const auto x_major = ax >= ay;
  const f32x4 num = x_major ? ay : ax;
  const f32x4 den = (x_major ? ax : ay) + 1e-30f;
  const f32x4 c = num / den;
  const f32x4 c2 = c * c;
  const f32x4 poly = (((kAtanP7 * c2 + kAtanP5) * c2 + kAtanP3) * c2 + kAtanP1) * c;
  f32x4 a = x_major ? poly : half_pi - poly;
  a = x < 0.0f ? std::numbers::pi_v<float> - a : a;
  return y < 0.0f ? 2.0f * std::numbers::pi_v<float> - a : a;
}

inline float fast_atan2(float y, float x) noexcept {
  constexpr float half_pi = std::numbers::pi_v<float> / 2;
  const float ax = std::fabs(x);
  const float ay = std::fabs(y);
  const bool x_major = ax >= ay;
  const float c = (x_major ? ay : ax) / ((x_major ? ax : ay) + 1e-30f);
  const float c2 = c * c;
  const float poly = (((kAtanP7 * c2 + kAtanP5) * c2 + kAtanP3) * c2 + kAtanP1) * c;
  float a = x_major ? poly : half_pi - poly;
  a = x < 0.0f ? std::numbers::pi_v<float> - a : a;
  return y < 0.0f ? 2.0f * std::numbers::pi_v<float> - a : a;
}

}  // namespace lfr::recog::detail
