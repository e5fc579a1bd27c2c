#pragma once
// Four floats (or int32s) as one value, written with GCC's vector extensions so that the same
// source becomes SSE on x86-64 (the baseline ISA) and NEON on aarch64: the width both have.
// Operators work lane by lane, comparisons give lane masks (-1 or 0), `c ? a : b` selects.
// Loads and stores go through the unaligned variant: rows start anywhere.

#include <cmath>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#elif defined(__ARM_NEON)
#include <arm_neon.h>
#endif

namespace lfr {

using f32x4 = float __attribute__((vector_size(16)));
using i32x4 = std::int32_t __attribute__((vector_size(16)));
using f32x4_unaligned = float __attribute__((vector_size(16), aligned(4)));
using i32x4_unaligned = std::int32_t __attribute__((vector_size(16), aligned(4)));

inline constexpr int kLanes = 4;

inline f32x4 load4(const float* p) noexcept {
  return *reinterpret_cast<const f32x4_unaligned*>(p);
}
inline i32x4 load4(const std::int32_t* p) noexcept {
  return *reinterpret_cast<const i32x4_unaligned*>(p);
}

inline void store4(float* p, f32x4 v) noexcept {
  *reinterpret_cast<f32x4_unaligned*>(p) = v;
}
inline void store4(std::int32_t* p, i32x4 v) noexcept {
  *reinterpret_cast<i32x4_unaligned*>(p) = v;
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

inline f32x4 min4(f32x4 a, f32x4 b) noexcept {
  return b < a ? b : a;  // std::min's choice: a unless b is less
}
inline f32x4 max4(f32x4 a, f32x4 b) noexcept {
  return a < b ? b : a;  // std::max's choice: a unless it is less than b
}

}  // namespace lfr
