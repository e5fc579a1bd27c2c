#include "lfr/recog/prestage/colour_histogram.hpp"

#include <algorithm>
#include <cmath>

namespace lfr::recog {
namespace {

// Per channel value: the two bins around it (centres at 32 i + 16) and the upper one's
// weight; values beyond the outer centres go wholly to the outer bin.
struct Split {
  std::uint8_t lo;
  std::uint8_t hi;
  float w_hi;
};

constexpr std::array<Split, 256> make_split() {
  std::array<Split, 256> t{};
  for (int v = 0; v < 256; ++v) {
    const float f = (static_cast<float>(v) + 0.5f) / 32.0f - 0.5f;
    const int lo = f < 0.0f ? 0 : static_cast<int>(f);
    const int hi = std::min(lo + 1, ColourHistogram::kBinsPerChannel - 1);
    const float w = f < 0.0f || hi == lo ? 0.0f : f - static_cast<float>(lo);
    t[static_cast<std::size_t>(v)] = {static_cast<std::uint8_t>(lo), static_cast<std::uint8_t>(hi),
                                      w};
  }
  return t;
}

constexpr std::array<Split, 256> kSplit = make_split();

}  // namespace

expected<ColourHistogram, Error> ColourHistogram::compute(const std::uint8_t* rgb,
                                                          std::uint32_t width, std::uint32_t height,
                                                          std::size_t stride) noexcept {
  if (rgb == nullptr || width < 1 || height < 1 || stride < std::size_t{width} * 3) {
    return unexpected(Error::invalid_input);
  }
  // Soft binning: each pixel votes into the 2 x 2 x 2 bins around its colour, weighted by
  // closeness (trilinear), so a colour near a bin edge does not flip bins between views.
  std::array<float, kBins> counts{};
  std::uint32_t n = 0;
  for (std::uint32_t y = 0; y < height; y += kStep) {
    const std::uint8_t* row = rgb + y * stride;
    for (std::uint32_t x = 0; x < width; x += kStep) {
      const std::uint8_t* px = row + std::size_t{x} * 3;
      const unsigned r = px[0];
      const unsigned g = px[1];
      const unsigned b = px[2];
      if (r + g + b < static_cast<unsigned>(kBackgroundSum)) {
        continue;
      }
      float* into = counts.data();
      ++n;
      const Split& sr = kSplit[r];
      const Split& sg = kSplit[g];
      const Split& sb = kSplit[b];
      const float wr[2] = {1.0f - sr.w_hi, sr.w_hi};
      const float wg[2] = {1.0f - sg.w_hi, sg.w_hi};
      const float wb0 = 1.0f - sb.w_hi;
      const float wb1 = sb.w_hi;
      const unsigned ir[2] = {sr.lo, sr.hi};
      const unsigned ig[2] = {sg.lo, sg.hi};
      for (int i = 0; i < 2; ++i) {
        for (int j = 0; j < 2; ++j) {
          const float wrg = wr[i] * wg[j];
          const unsigned base = (ir[i] << 6) | (ig[j] << 3);
          into[base | sb.lo] += wrg * wb0;
          into[base | sb.hi] += wrg * wb1;
        }
      }
    }
  }
  ColourHistogram h;
  h.pixels = n;
  if (n == 0) {
    return h;  // nothing but background: similar to nothing
  }
  const float inv = 1.0f / static_cast<float>(n);
  for (int i = 0; i < kBins; ++i) {
    const float count = counts[static_cast<std::size_t>(i)];
    if (count > 0.0f) {
      h.root[static_cast<std::size_t>(i)] = std::sqrt(count * inv);
      h.used[h.used_count++] = static_cast<std::uint16_t>(i);
    }
  }
  return h;
}

float ColourHistogram::similarity(const ColourHistogram& other) const noexcept {
  float s = 0.0f;
  for (std::uint16_t i = 0; i < used_count; ++i) {
    s += root[used[i]] * other.root[used[i]];
  }
  return s;
}

}  // namespace lfr::recog
