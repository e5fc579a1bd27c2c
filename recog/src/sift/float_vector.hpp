#pragma once
// Four floats as one value, written with GCC's vector extensions so that the same source
// becomes SSE on x86-64 (the baseline ISA) and NEON on aarch64: the width both have. Loads and
// stores go through the unaligned variant: image rows start anywhere.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>

#if defined(__SSE2__)
#include <emmintrin.h>
#elif defined(__ARM_NEON)
#include <arm_neon.h>
#endif

namespace lfr::recog::detail {

using f32x4 = float __attribute__((vector_size(16)));
using i32x4 = std::int32_t __attribute__((vector_size(16)));
using f32x4_unaligned = float __attribute__((vector_size(16), aligned(4)));

inline constexpr int kLanes = 4;

inline f32x4 load4(const float* p) noexcept {
  return *reinterpret_cast<const f32x4_unaligned*>(p);
}

inline void store4(float* p, f32x4 v) noexcept {
  *reinterpret_cast<f32x4_unaligned*>(p) = v;
}

inline f32x4 splat4(float v) noexcept {
  return f32x4{v, v, v, v};
}

inline f32x4 sqrt4(f32x4 v) noexcept {
#if defined(__SSE2__)
  return _mm_sqrt_ps(v);
#elif defined(__ARM_NEON) && defined(__aarch64__)
  return vsqrtq_f32(v);
#else
  return f32x4{std::sqrt(v[0]), std::sqrt(v[1]), std::sqrt(v[2]), std::sqrt(v[3])};
#endif
}

inline f32x4 abs4(f32x4 v) noexcept {
  return v < 0.0f ? -v : v;
}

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
