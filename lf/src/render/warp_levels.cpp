#include "lfr/lf/render/warp_levels.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/geometric.hpp>

#include "lfr/lf/storage/codec.hpp"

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

// The object's texels in each row of each map.
std::vector<WarpLevels::Span> row_spans(const std::uint16_t* depth, std::uint32_t res,
                                        std::uint32_t cameras) {
  std::vector<WarpLevels::Span> spans(std::size_t{cameras} * res);
  for (std::size_t row = 0; row < spans.size(); ++row) {
    const std::uint16_t* codes = depth + row * res;
    std::uint32_t first = 0;
    while (first < res && codes[first] == kDepthEmpty) {
      ++first;
    }
    std::uint32_t last = res;
    while (last > first && codes[last - 1] == kDepthEmpty) {
      --last;
    }
    spans[row] = {static_cast<std::uint16_t>(first), static_cast<std::uint16_t>(last)};
  }
  return spans;
}

}  // namespace

WarpLevels::WarpLevels(const ParabolicMap& map, std::uint32_t resolution, std::uint32_t cameras,
                       const std::uint8_t* colour, const std::uint16_t* depth,
                       float tolerance_codes) {
  Level base;
  base.resolution = resolution;
  base.colour = colour;
  base.depth = depth;
  base.texels = texel_table(map, resolution);
  base.rows = row_spans(depth, resolution, cameras);
  levels_.push_back(std::move(base));
  while (levels_.back().resolution % 2 == 0 &&
         levels_.back().resolution / 2 >= kSmallestResolution) {
    const Level& fine = levels_.back();
    const std::uint32_t fr = fine.resolution;
    Level coarse;
    coarse.resolution = fr / 2;
    const std::uint32_t cr = coarse.resolution;
    const std::size_t fine_texels = std::size_t{fr} * fr;
    const std::size_t coarse_texels = std::size_t{cr} * cr;
    coarse.colour_store.resize(coarse_texels * 3 * cameras);
    coarse.depth_store.resize(coarse_texels * cameras);
    for (std::uint32_t cam = 0; cam < cameras; ++cam) {
      const std::uint8_t* fc = fine.colour + cam * fine_texels * 3;
      const std::uint16_t* fd = fine.depth + cam * fine_texels;
      std::uint8_t* cc = coarse.colour_store.data() + cam * coarse_texels * 3;
      std::uint16_t* cd = coarse.depth_store.data() + cam * coarse_texels;
      for (std::uint32_t y = 0; y < cr; ++y) {
        for (std::uint32_t x = 0; x < cr; ++x) {
          std::array<std::size_t, 4> under{};
          std::size_t n = 0;
          std::uint16_t nearest = kDepthEmpty;
          for (std::uint32_t j = 0; j < 2; ++j) {
            for (std::uint32_t i = 0; i < 2; ++i) {
              const std::size_t t = std::size_t{2 * y + j} * fr + (2 * x + i);
              if (fd[t] != kDepthEmpty) {
                under[n++] = t;
                nearest = std::min(nearest, fd[t]);
              }
            }
          }
          const std::size_t o = std::size_t{y} * cr + x;
          if (n < 2) {
            cd[o] = kDepthEmpty;
            cc[o * 3] = cc[o * 3 + 1] = cc[o * 3 + 2] = 0;
            continue;
          }
          float code = 0.0f;
          std::array<float, 3> rgb{};
          float kept = 0.0f;
          for (std::size_t u = 0; u < n; ++u) {
            const std::size_t t = under[u];
            if (static_cast<float>(fd[t]) > static_cast<float>(nearest) + tolerance_codes) {
              continue;  // another surface behind the nearest: not averaged in
            }
            code += static_cast<float>(fd[t]);
            for (std::size_t c = 0; c < 3; ++c) {
              rgb[c] += static_cast<float>(fc[t * 3 + c]);
            }
            kept += 1.0f;
          }
          cd[o] = static_cast<std::uint16_t>(std::lround(code / kept));
          for (std::size_t c = 0; c < 3; ++c) {
            cc[o * 3 + c] = static_cast<std::uint8_t>(std::lround(rgb[c] / kept));
          }
        }
      }
    }
    coarse.colour = coarse.colour_store.data();
    coarse.depth = coarse.depth_store.data();
    coarse.texels = texel_table(map, cr);
    coarse.rows = row_spans(coarse.depth, cr, cameras);
    levels_.push_back(std::move(coarse));
  }
}

std::span<const std::uint8_t> WarpLevels::colour(std::uint32_t level,
                                                 std::uint32_t cam) const noexcept {
  const Level& l = levels_[level];
  const std::size_t texels = std::size_t{l.resolution} * l.resolution;
  return {l.colour + cam * texels * 3, texels * 3};
}

std::span<const std::uint16_t> WarpLevels::depth(std::uint32_t level,
                                                 std::uint32_t cam) const noexcept {
  const Level& l = levels_[level];
  const std::size_t texels = std::size_t{l.resolution} * l.resolution;
  return {l.depth + cam * texels, texels};
}

std::span<const WarpLevels::Span> WarpLevels::rows(std::uint32_t level,
                                                   std::uint32_t cam) const noexcept {
  const Level& l = levels_[level];
  return std::span(l.rows).subspan(std::size_t{cam} * l.resolution, l.resolution);
}

std::size_t WarpLevels::bytes() const noexcept {
  std::size_t b = 0;
  for (const Level& l : levels_) {
    b += l.colour_store.size() + l.depth_store.size() * sizeof(std::uint16_t) +
         l.texels.size() * sizeof(Texel) + l.rows.size() * sizeof(Span);
  }
  return b;
}

}  // namespace lfr::lf
