#include "lfr/lf/render/warp_levels.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/geometric.hpp>

#include "lfr/lf/storage/codec.hpp"
#include "lfr/platform/float4.hpp"

namespace lfr::lf {
namespace {

std::vector<WarpLevels::Texel> texel_table(const ParabolicMap& map, std::uint32_t res) {
  std::vector<WarpLevels::Texel> t(std::size_t{res} * res);
  const float r = static_cast<float>(res);
  for (std::uint32_t y = 0; y < res; ++y) {
    for (std::uint32_t x = 0; x < res; ++x) {
      const glm::vec2 uv((static_cast<float>(x) + 0.5f) / r, (static_cast<float>(y) + 0.5f) / r);
      const glm::vec2 q = (uv * 2.0f - 1.0f) / map.scale();
      // dtheta = 2 dq / (1 + |q|^2), and a texel is 2 / (k res) of q.
      const float angle = 4.0f / ((1.0f + glm::dot(q, q)) * map.scale() * r);
      t[std::size_t{y} * res + x] = {map.to_direction(uv), angle};
    }
  }
  return t;
}

}  // namespace

WarpLevels::WarpLevels(const ParabolicMap& map, std::uint32_t resolution) {
  for (std::uint32_t r = resolution;; r /= 2) {
    levels_.push_back({r, texel_table(map, r)});
    if (r % 2 != 0 || r / 2 < kSmallestResolution) {
      break;
    }
  }
}

// The mean of the k texels kept is rounded half up: (2 sum + k) / (2 k).
std::uint16_t WarpLevels::coarse_texel(unsigned a, unsigned b, unsigned c, unsigned d,
                                       std::uint32_t tolerance) noexcept {
  constexpr unsigned e = kDepthEmpty;
  const unsigned n =
      (a != e ? 1u : 0u) + (b != e ? 1u : 0u) + (c != e ? 1u : 0u) + (d != e ? 1u : 0u);
  if (n < 2) {
    return kDepthEmpty;
  }
  const unsigned nearest = std::min({a, b, c, d});  // kDepthEmpty is the largest code
  unsigned sum = 0;
  unsigned kept = 0;
  for (const unsigned t : {a, b, c, d}) {
    const bool keep = t != e && t - nearest <= tolerance;
    sum += keep ? t : 0u;
    kept += keep ? 1u : 0u;
  }
  return static_cast<std::uint16_t>((2 * sum + kept) / (2 * kept));
}

namespace {

// coarse_texel() for four coarse texels at once, t[0], t[1] above t[2], t[3] (the warp makes a
// camera's coarser maps as views need them: this is most of that). The division is a float
// one, exact here: the quotient of integers below 2^20 by 2, 4, 6 or 8 is an integer or at
// least 1/8 from one, far beyond the float's rounding.
i32x4 coarse_texels(const std::array<i32x4, 4>& t, std::uint32_t tolerance_codes) noexcept {
  const i32x4 empty = i32x4{} + kDepthEmpty;
  const i32x4 tolerance = i32x4{} + static_cast<std::int32_t>(tolerance_codes);
  i32x4 nearest = empty;
  i32x4 on = i32x4{};
  for (const i32x4& v : t) {
    nearest = v < nearest ? v : nearest;
    on -= v != empty;  // a comparison is -1 where true
  }
  i32x4 sum = i32x4{};
  i32x4 kept = i32x4{};
  for (const i32x4& v : t) {
    const i32x4 keep = (v != empty) & (v - nearest <= tolerance);
    sum += v & keep;
    kept -= keep;
  }
  const f32x4 mean = __builtin_convertvector(2 * sum + kept, f32x4) /
                     __builtin_convertvector(kept > 0 ? 2 * kept : i32x4{} + 1, f32x4);
  return on >= 2 ? __builtin_convertvector(mean, i32x4) : empty;
}

}  // namespace

void WarpLevels::coarsen_block(const std::uint16_t block[16], std::uint32_t tolerance_codes,
                               std::uint16_t out[4]) noexcept {
  const std::uint16_t* b = block;
  const i32x4 code =
      coarse_texels({i32x4{b[0], b[2], b[8], b[10]}, i32x4{b[1], b[3], b[9], b[11]},
                     i32x4{b[4], b[6], b[12], b[14]}, i32x4{b[5], b[7], b[13], b[15]}},
                    tolerance_codes);
  for (int i = 0; i < kLanes; ++i) {
    out[i] = static_cast<std::uint16_t>(code[i]);
  }
}

void WarpLevels::coarsen(std::span<const std::uint16_t> fine, std::uint32_t fine_resolution,
                         std::span<std::uint16_t> coarse, std::uint32_t tolerance_codes,
                         const Rect& rect) noexcept {
  const std::uint32_t fr = fine_resolution;
  const std::uint32_t cr = fr / 2;
  for (std::uint32_t y = rect.y0; y < rect.y1; ++y) {
    const std::uint16_t* r0 = fine.data() + std::size_t{2} * y * fr;
    const std::uint16_t* r1 = r0 + fr;
    std::uint16_t* out = coarse.data() + std::size_t{y} * cr;
    std::uint32_t x = rect.x0;
    for (; x + kLanes <= rect.x1; x += kLanes) {
      const std::uint16_t* p = r0 + std::size_t{2} * x;
      const std::uint16_t* q = r1 + std::size_t{2} * x;
      const i32x4 code =
          coarse_texels({i32x4{p[0], p[2], p[4], p[6]}, i32x4{p[1], p[3], p[5], p[7]},
                         i32x4{q[0], q[2], q[4], q[6]}, i32x4{q[1], q[3], q[5], q[7]}},
                        tolerance_codes);
      for (int i = 0; i < kLanes; ++i) {
        out[x + static_cast<std::uint32_t>(i)] = static_cast<std::uint16_t>(code[i]);
      }
    }
    for (; x < rect.x1; ++x) {
      const std::size_t i = std::size_t{2} * x;
      out[x] = coarse_texel(r0[i], r0[i + 1], r1[i], r1[i + 1], tolerance_codes);
    }
  }
}

void WarpLevels::row_spans(std::span<const std::uint16_t> depth, std::uint32_t resolution,
                           std::span<Span> rows, const Rect& rect) noexcept {
  const std::uint32_t res = resolution;
  for (std::uint32_t row = rect.y0; row < rect.y1; ++row) {
    const std::uint16_t* codes = depth.data() + std::size_t{row} * res;
    std::uint32_t first = rect.x0;
    while (first < rect.x1 && codes[first] == kDepthEmpty) {
      ++first;
    }
    std::uint32_t last = rect.x1;
    while (last > first && codes[last - 1] == kDepthEmpty) {
      --last;
    }
    rows[row] = {static_cast<std::uint16_t>(first), static_cast<std::uint16_t>(last)};
  }
}

std::size_t WarpLevels::bytes() const noexcept {
  std::size_t b = 0;
  for (const Level& l : levels_) {
    b += l.texels.size() * sizeof(Texel);
  }
  return b;
}

}  // namespace lfr::lf
