#include "lfr/lf/render/depth_pyramid.hpp"

#include <algorithm>
#include <bit>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#elif defined(__ARM_NEON) && defined(__aarch64__)
#include <arm_neon.h>
#endif

#include "lfr/lf/storage/codec.hpp"

namespace lfr::lf {
namespace {

constexpr DepthPyramid::Range kEmpty{0xFFFF, 0};

DepthPyramid::Range merge(DepthPyramid::Range a, DepthPyramid::Range b) noexcept {
  return {std::min(a.min, b.min), std::max(a.max, b.max)};
}

// lo[x] = min(lo[x], codes[x]) and hi[x] = max(hi[x], codes[x]) over the object's codes, for
// x < n. The empty code is the largest, so a minimum passes over it, and a maximum over it
// read as 0. Eight columns a step where the CPU has vectors (the compiler at -O2 keeps the
// loop scalar, SSE2 having no unsigned 16-bit min or max), the scalar twin for the rest.
void merge_columns(const std::uint16_t* codes, std::uint16_t* lo, std::uint16_t* hi,
                   std::uint32_t n) noexcept {
  static_assert(kDepthEmpty == 0xFFFF && kEmpty.min == kDepthEmpty && kEmpty.max == 0);
  std::uint32_t x = 0;
#if defined(__SSE2__)
  // Unsigned order through signed compares: flip the sign bit of both sides.
  const __m128i sign = _mm_set1_epi16(static_cast<short>(0x8000));
  const __m128i empty = _mm_set1_epi16(static_cast<short>(0xFFFF));
  for (; x + 8 <= n; x += 8) {
    const __m128i c = _mm_loadu_si128(reinterpret_cast<const __m128i*>(codes + x));
    const __m128i seen = _mm_andnot_si128(_mm_cmpeq_epi16(c, empty), c);
    __m128i* l = reinterpret_cast<__m128i*>(lo + x);
    __m128i* h = reinterpret_cast<__m128i*>(hi + x);
    const __m128i l0 = _mm_xor_si128(_mm_loadu_si128(l), sign);
    const __m128i h0 = _mm_xor_si128(_mm_loadu_si128(h), sign);
    _mm_storeu_si128(l, _mm_xor_si128(_mm_min_epi16(l0, _mm_xor_si128(c, sign)), sign));
    _mm_storeu_si128(h, _mm_xor_si128(_mm_max_epi16(h0, _mm_xor_si128(seen, sign)), sign));
  }
#elif defined(__ARM_NEON) && defined(__aarch64__)
  const uint16x8_t empty = vdupq_n_u16(0xFFFF);
  for (; x + 8 <= n; x += 8) {
    const uint16x8_t c = vld1q_u16(codes + x);
    const uint16x8_t seen = vbicq_u16(c, vceqq_u16(c, empty));
    vst1q_u16(lo + x, vminq_u16(vld1q_u16(lo + x), c));
    vst1q_u16(hi + x, vmaxq_u16(vld1q_u16(hi + x), seen));
  }
#endif
  for (; x < n; ++x) {
    lo[x] = std::min(lo[x], codes[x]);
    hi[x] = std::max(hi[x], codes[x] == kDepthEmpty ? std::uint16_t{0} : codes[x]);
  }
}

}  // namespace

expected<DepthPyramid, Error> DepthPyramid::create(std::uint32_t resolution, std::uint32_t maps) {
  if (resolution < 1 || resolution > 8192) {
    return unexpected(Error::invalid_argument);
  }
  DepthPyramid p;
  p.resolution_ = resolution;
  for (unsigned level = kFirstLevel;; ++level) {
    const std::uint32_t size = 1U << level;
    const std::uint32_t cells = (resolution + size - 1) / size;
    p.levels_.push_back({cells, p.per_map_});
    p.per_map_ += cells * cells;
    if (cells == 1) {
      break;
    }
  }
  p.cells_.assign(std::size_t{p.per_map_} * maps, kEmpty);
  return p;
}

expected<DepthPyramid, Error> DepthPyramid::create(std::span<const std::uint16_t> depth,
                                                   std::uint32_t resolution, std::uint32_t maps) {
  const std::size_t texels = std::size_t{resolution} * resolution;
  auto p = create(resolution, maps);
  if (!p || depth.size() != texels * maps) {
    return unexpected(Error::invalid_argument);
  }
  std::vector<std::uint16_t> columns(std::size_t{2} * resolution);
  for (std::uint32_t m = 0; m < maps; ++m) {
    p->fill_map(m, depth.subspan(m * texels, texels), columns);
  }
  return p;
}

void DepthPyramid::fill_map(std::uint32_t m, std::span<const std::uint16_t> map,
                            std::span<std::uint16_t> columns) noexcept {
  const std::uint32_t resolution = resolution_;
  const std::uint32_t first = 1U << kFirstLevel;
  std::uint16_t* column_lo = columns.data();
  std::uint16_t* column_hi = columns.data() + resolution;
  Range* block = cells_.data() + std::size_t{m} * per_map_;
  const Level& l0 = levels_[0];
  // A band of `first` rows at a time: their texels merged column by column first (eight at a
  // time), then each cell's columns.
  for (std::uint32_t y0 = 0; y0 < resolution; y0 += first) {
    std::fill_n(column_lo, resolution, kDepthEmpty);
    std::fill_n(column_hi, resolution, std::uint16_t{0});
    for (std::uint32_t y = y0; y < std::min(y0 + first, resolution); ++y) {
      merge_columns(map.data() + std::size_t{y} * resolution, column_lo, column_hi, resolution);
    }
    Range* row = block + l0.offset + std::size_t{y0 / first} * l0.cells;
    for (std::uint32_t x = 0; x < resolution; ++x) {
      row[x / first] = merge(row[x / first], {column_lo[x], column_hi[x]});
    }
  }
  for (std::size_t li = 1; li < levels_.size(); ++li) {
    const Level& fine = levels_[li - 1];
    const Level& coarse = levels_[li];
    for (std::uint32_t y = 0; y < fine.cells; ++y) {
      for (std::uint32_t x = 0; x < fine.cells; ++x) {
        Range& c = block[coarse.offset + (y / 2) * coarse.cells + x / 2];
        c = merge(c, block[fine.offset + y * fine.cells + x]);
      }
    }
  }
}

DepthPyramid::Range DepthPyramid::bounds(std::uint32_t map, int x0, int y0, int x1,
                                         int y1) const noexcept {
  const int last = static_cast<int>(resolution_) - 1;
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, last);
  y1 = std::min(y1, last);
  if (x0 > x1 || y0 > y1) {
    return kEmpty;
  }
  // The finest level at which the rectangle spans at most two cells per side.
  const auto span = static_cast<std::uint32_t>(std::max(x1 - x0, y1 - y0) + 1);
  unsigned level = std::max<unsigned>(kFirstLevel, static_cast<unsigned>(std::bit_width(span - 1)));
  while (level - kFirstLevel + 1 < levels_.size() &&
         ((x0 >> level) + 1 < (x1 >> level) || (y0 >> level) + 1 < (y1 >> level))) {
    ++level;
  }
  level = std::min<unsigned>(level, kFirstLevel + static_cast<unsigned>(levels_.size()) - 1);
  const Level& l = levels_[level - kFirstLevel];
  const Range* block = cells_.data() + std::size_t{map} * per_map_ + l.offset;
  const auto cx0 = static_cast<std::uint32_t>(x0 >> level);
  const auto cy0 = static_cast<std::uint32_t>(y0 >> level);
  const auto cx1 = static_cast<std::uint32_t>(x1 >> level);
  const auto cy1 = static_cast<std::uint32_t>(y1 >> level);
  Range r = kEmpty;
  for (std::uint32_t cy = cy0; cy <= cy1; ++cy) {
    for (std::uint32_t cx = cx0; cx <= cx1; ++cx) {
      r = merge(r, block[cy * l.cells + cx]);
    }
  }
  return r;
}

}  // namespace lfr::lf
