#include "lfr/lf/render/depth_pyramid.hpp"

#include <algorithm>
#include <bit>

#include "lfr/lf/storage/codec.hpp"

namespace lfr::lf {
namespace {

constexpr DepthPyramid::Range kEmpty{0xFFFF, 0};

DepthPyramid::Range merge(DepthPyramid::Range a, DepthPyramid::Range b) noexcept {
  return {std::min(a.min, b.min), std::max(a.max, b.max)};
}

}  // namespace

expected<DepthPyramid, Error> DepthPyramid::create(std::span<const std::uint16_t> depth,
                                                   std::uint32_t resolution, std::uint32_t maps) {
  const std::size_t texels = std::size_t{resolution} * resolution;
  if (resolution < 1 || resolution > 8192 || depth.size() != texels * maps) {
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
  const std::uint32_t first = 1U << kFirstLevel;
  for (std::uint32_t m = 0; m < maps; ++m) {
    const std::uint16_t* map = depth.data() + m * texels;
    Range* block = p.cells_.data() + std::size_t{m} * p.per_map_;
    const Level& l0 = p.levels_[0];
    for (std::uint32_t y = 0; y < resolution; ++y) {
      Range* row = block + l0.offset + std::size_t{y / first} * l0.cells;
      for (std::uint32_t x = 0; x < resolution; ++x) {
        const std::uint16_t code = map[std::size_t{y} * resolution + x];
        if (code != kDepthEmpty) {
          row[x / first] = merge(row[x / first], {code, code});
        }
      }
    }
    for (std::size_t li = 1; li < p.levels_.size(); ++li) {
      const Level& fine = p.levels_[li - 1];
      const Level& coarse = p.levels_[li];
      for (std::uint32_t y = 0; y < fine.cells; ++y) {
        for (std::uint32_t x = 0; x < fine.cells; ++x) {
          Range& c = block[coarse.offset + (y / 2) * coarse.cells + x / 2];
          c = merge(c, block[fine.offset + y * fine.cells + x]);
        }
      }
    }
  }
  return p;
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
