#pragma once
// The separable, symmetric Gaussian blur of the SIFT scale space. Taps are folded
// (w0 * p + sum_k w_k * (left_k + right_k)) and summed in the same order by the vector and
// the scalar paths, so both give the same floats where the compiler does not contract to
// FMA (x86-64); elsewhere they agree within rounding. Borders reflect without repeating the
// edge pixel (OpenCV's BORDER_REFLECT_101), so a flat image stays flat.

#include <cstddef>
#include <cstdint>
#include <span>

namespace lfr::recog::detail {

// Taps w_0 .. w_r of a Gaussian of `sigma` truncated at 4 sigma and normalised; returns r.
// `taps` must hold kMaxTaps.
inline constexpr int kMaxTaps = 64;
int gaussian_taps(float sigma, std::span<float> taps) noexcept;

// out = blur(in), both width x height, rows `width` apart. `scratch` holds width * height
// + 2 * (radius + 8) floats. `in` and `out` may be the same buffer.
void gaussian_blur(const float* in, float* out, std::uint32_t width, std::uint32_t height,
                   std::span<const float> taps, float* scratch, bool simd) noexcept;

// Index i reflected into [0, n) (BORDER_REFLECT_101, repeated for i far outside).
std::int64_t reflect101(std::int64_t i, std::int64_t n) noexcept;

}  // namespace lfr::recog::detail
