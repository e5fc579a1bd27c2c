#pragma once
// Min/max depth codes over square cells of every depth map, in levels of 4x4, 8x8, ...
// texels up to one cell per map. The `fast` renderer asks it whether a stretch of a ray can
// hold a depth agreement at all: if every object texel that the stretch's projection can
// touch is farther (or nearer) than the stretch by more than the tolerance, the stretch is
// skipped without sampling. Built once at create; lookups read at most four cells.

#include <cstdint>
#include <span>
#include <vector>

#include "lfr/lf/error.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr::lf {

class DepthPyramid {
 public:
  // Finest level: cells of 2^kFirstLevel texels per side. A finer level would cost more
  // memory than the texels it saves sampling (the renderer samples short stretches directly).
  static constexpr unsigned kFirstLevel = 2;

  // min > max: the texels hold no object (all kDepthEmpty).
  struct Range {
    std::uint16_t min;
    std::uint16_t max;
    [[nodiscard]] bool empty() const noexcept { return min > max; }
  };

  // `depth`: `maps` square maps of `resolution`^2 codes each, map after map.
  static expected<DepthPyramid, Error> create(std::span<const std::uint16_t> depth,
                                              std::uint32_t resolution, std::uint32_t maps);
  // Every cell empty, for fill_map() to make map by map: a light field whose maps are decoded
  // one at a time (kept in their blocks) never holds all of them decoded.
  static expected<DepthPyramid, Error> create(std::uint32_t resolution, std::uint32_t maps);
  // Map `m`'s cells from its `resolution`^2 codes (`columns`: scratch of 2 x resolution).
  // Different maps may be filled on different threads at once.
  void fill_map(std::uint32_t m, std::span<const std::uint16_t> map,
                std::span<std::uint16_t> columns) noexcept;

  // A range that contains every non-empty code of map `map` in the texel rectangle
  // [x0, x1] x [y0, y1] (inclusive; clamped to the map, which may leave it empty). It may be
  // wider than the exact range: it is read from the cells that cover the rectangle.
  [[nodiscard]] Range bounds(std::uint32_t map, int x0, int y0, int x1, int y1) const noexcept;

  [[nodiscard]] std::size_t bytes() const noexcept { return cells_.size() * sizeof(Range); }

  // The levels themselves, for renderers that keep the pyramid on a GPU: level l has cells of
  // 2^(kFirstLevel + l) texels per side, level_cells(l) of them per map side.
  [[nodiscard]] std::size_t level_count() const noexcept { return levels_.size(); }
  [[nodiscard]] std::uint32_t level_cells(std::size_t level) const noexcept {
    return levels_[level].cells;
  }
  [[nodiscard]] Range cell(std::uint32_t map, std::size_t level, std::uint32_t cx,
                           std::uint32_t cy) const noexcept {
    const Level& l = levels_[level];
    return cells_[std::size_t{map} * per_map_ + l.offset + std::size_t{cy} * l.cells + cx];
  }

 private:
  struct Level {
    std::uint32_t cells;   // per side
    std::uint32_t offset;  // into one map's block
  };

  std::uint32_t resolution_ = 0;
  std::uint32_t per_map_ = 0;  // cells per map, all levels
  std::vector<Level> levels_;  // levels_[0] is kFirstLevel
  std::vector<Range> cells_;
};

}  // namespace lfr::lf
