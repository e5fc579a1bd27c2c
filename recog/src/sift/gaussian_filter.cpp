#include "sift/gaussian_filter.hpp"

#include <algorithm>
#include <cmath>

#include "sift/float_vector.hpp"

namespace lfr::recog::detail {

int gaussian_taps(float sigma, std::span<float> taps) noexcept {
  const int radius =
      std::clamp(static_cast<int>(std::ceil(4.0f * sigma)), 1, static_cast<int>(taps.size()) - 1);
  double sum = 0.0;
  double w[kMaxTaps];
  for (int k = 0; k <= radius; ++k) {
    w[k] = std::exp(-0.5 * k * k / (double(sigma) * sigma));
    sum += k == 0 ? w[k] : 2.0 * w[k];
  }
  for (int k = 0; k <= radius; ++k) {
    taps[static_cast<std::size_t>(k)] = static_cast<float>(w[k] / sum);
  }
  return radius;
}

std::int64_t reflect101(std::int64_t i, std::int64_t n) noexcept {
  if (n == 1) {
    return 0;
  }
  const std::int64_t period = 2 * (n - 1);
  i %= period;
  if (i < 0) {
    i += period;
  }
  return i < n ? i : period - i;
}

namespace {

// One row: out[x] = w0 * p[x] + sum_k w_k * (p[x - k] + p[x + k]), p padded by r each side.
void filter_row(const float* p, float* out, std::uint32_t width, const float* w, int r,
                bool simd) noexcept {
  std::ptrdiff_t x = 0;
  const auto n = static_cast<std::ptrdiff_t>(width);
  if (simd) {
    const f32x4 w0 = splat4(w[0]);
    for (; x + kLanes <= n; x += kLanes) {
      f32x4 acc = w0 * load4(p + x);
      for (int k = 1; k <= r; ++k) {
        acc += splat4(w[k]) * (load4(p + x - k) + load4(p + x + k));
      }
      store4(out + x, acc);
    }
  }
  for (; x < n; ++x) {
    float acc = w[0] * p[x];
    for (int k = 1; k <= r; ++k) {
      acc += w[k] * (p[x - k] + p[x + k]);
    }
    out[x] = acc;
  }
}

// One output row from the rows above and below it: rows[k] (k in -r .. r) given as pointers.
void filter_column(const float* const* rows, float* out, std::uint32_t width, const float* w, int r,
                   bool simd) noexcept {
  std::uint32_t x = 0;
  if (simd) {
    const f32x4 w0 = splat4(w[0]);
    for (; x + kLanes <= width; x += kLanes) {
      f32x4 acc = w0 * load4(rows[0] + x);
      for (int k = 1; k <= r; ++k) {
        acc += splat4(w[k]) * (load4(rows[-k] + x) + load4(rows[k] + x));
      }
      store4(out + x, acc);
    }
  }
  for (; x < width; ++x) {
    float acc = w[0] * rows[0][x];
    for (int k = 1; k <= r; ++k) {
      acc += w[k] * (rows[-k][x] + rows[k][x]);
    }
    out[x] = acc;
  }
}

}  // namespace

void blur_rows(const float* in, float* tmp, std::uint32_t width, std::uint32_t y0, std::uint32_t y1,
               std::span<const float> taps, float* line, bool simd) noexcept {
  const int r = static_cast<int>(taps.size()) - 1;
  float* padded = line + r;
  const auto n = static_cast<std::int64_t>(width);
  for (std::uint32_t y = y0; y < y1; ++y) {
    const float* src = in + std::size_t{y} * width;
    std::copy(src, src + width, padded);
    for (int k = 1; k <= r; ++k) {
      padded[-k] = src[reflect101(-k, n)];
      padded[n - 1 + k] = src[reflect101(n - 1 + k, n)];
    }
    filter_row(padded, tmp + std::size_t{y} * width, width, taps.data(), r, simd);
  }
}

void blur_columns(const float* tmp, float* out, std::uint32_t width, std::uint32_t height,
                  std::uint32_t y0, std::uint32_t y1, std::span<const float> taps,
                  bool simd) noexcept {
  const int r = static_cast<int>(taps.size()) - 1;
  const float* rows_storage[2 * kMaxTaps + 1];
  const float** rows = rows_storage + kMaxTaps;
  const auto m = static_cast<std::int64_t>(height);
  for (std::uint32_t y = y0; y < y1; ++y) {
    for (int k = -r; k <= r; ++k) {
      rows[k] = tmp + static_cast<std::size_t>(reflect101(std::int64_t{y} + k, m)) * width;
    }
    filter_column(rows, out + std::size_t{y} * width, width, taps.data(), r, simd);
  }
}

}  // namespace lfr::recog::detail
