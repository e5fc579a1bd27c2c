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

// The blur's two passes, each over rows [y0, y1) so that row bands can run on different
// threads: blur_rows filters rows of `in` horizontally into `tmp` (both width wide) using
// `line` (width + 2 * (radius + 8) floats) as its padded row; once every row of `tmp` is
// done, blur_columns filters them vertically into `out` (which may be `in`).
void blur_rows(const float* in, float* tmp, std::uint32_t width, std::uint32_t y0, std::uint32_t y1,
               std::span<const float> taps, float* line, bool simd) noexcept;
void blur_columns(const float* tmp, float* out, std::uint32_t width, std::uint32_t height,
                  std::uint32_t y0, std::uint32_t y1, std::span<const float> taps,
                  bool simd) noexcept;

// Index i reflected into [0, n) (BORDER_REFLECT_101, repeated for i far outside).
std::int64_t reflect101(std::int64_t i, std::int64_t n) noexcept;

}  // namespace lfr::recog::detail
