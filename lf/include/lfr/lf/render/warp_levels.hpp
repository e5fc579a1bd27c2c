#pragma once
// The light field's maps as the forward-warping renderer reads them: per camera a chain of
// levels of detail (level l has resolution >> l texels per side), so that a view warps the
// texels it can show and no more: a 64-pixel view of an object needs ~64 texels across it,
// not the 256 or 512 of the full map.
//
// A coarser texel is made from the 2x2 texels under it by the nearest-surface rule
// (coarsen()): with fewer than two of them on the object it is empty (the silhouette stays
// where the finer level's coverage crosses one half); else the nearest depth code and the
// texels within the tolerance of it are averaged, so that depths are never averaged across a
// silhouette or an occlusion edge. Only depth is made coarser: the warp finds surfaces with
// it, and their colours are shaded from the full-resolution maps.
//
// This holds what every camera shares: per level a table of every texel's camera-local unit
// direction and the angle it spans. A camera's coarser depth maps are not held: the warp
// makes those it needs into a fixed cache as it renders (2562 cameras' levels would cost a
// third more than the maps themselves, and a view uses a handful of cameras).

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "lfr/lf/geometry/parabolic_map.hpp"

namespace lfr::lf {

class WarpLevels {
 public:
  // Coarsest level kept: maps of at least this many texels per side.
  static constexpr std::uint32_t kSmallestResolution = 8;

  struct Texel {
    glm::vec3 direction;  // camera-local unit direction of the texel's centre
    float angle;          // radians the texel spans there (along either axis)
  };
  // Texels [first, last) of a row hold the object; first == last when none does.
  struct Span {
    std::uint16_t first;
    std::uint16_t last;
  };

  WarpLevels() = default;
  // The levels of maps of `resolution` texels per side.
  WarpLevels(const ParabolicMap& map, std::uint32_t resolution);

  [[nodiscard]] std::uint32_t level_count() const noexcept {
    return static_cast<std::uint32_t>(levels_.size());
  }
  [[nodiscard]] std::uint32_t resolution(std::uint32_t level) const noexcept {
    return levels_[level].resolution;
  }
  [[nodiscard]] std::span<const Texel> texels(std::uint32_t level) const noexcept {
    return levels_[level].texels;
  }
  // Bytes held.
  [[nodiscard]] std::size_t bytes() const noexcept;

  // Texels [x0, x1) x [y0, y1) of a map.
  struct Rect {
    std::uint32_t x0, y0, x1, y1;
  };
  // One camera's depth codes at `fine_resolution`^2 made a level coarser, into `coarse`
  // ((fine_resolution / 2)^2), the coarse texels of `rect` alone (from the fine texels under
  // them). `tolerance_codes`: how far (in depth codes) texels may lie behind the nearest one
  // and still be averaged with it. The mean is rounded half up.
  static void coarsen(std::span<const std::uint16_t> fine, std::uint32_t fine_resolution,
                      std::span<std::uint16_t> coarse, std::uint32_t tolerance_codes,
                      const Rect& rect) noexcept;
  // One coarser texel from the 2x2 under it (a, b above c, d): coarsen()'s rule.
  [[nodiscard]] static std::uint16_t coarse_texel(unsigned a, unsigned b, unsigned c, unsigned d,
                                                  std::uint32_t tolerance_codes) noexcept;
  // A 4x4 block of codes (row-major) made a level coarser: its 2x2 texels, row-major.
  static void coarsen_block(const std::uint16_t block[16], std::uint32_t tolerance_codes,
                            std::uint16_t out[4]) noexcept;
  // The texels of each row of `rect` in a `resolution`^2 map of depth codes that hold the
  // object (rows[y] for the rect's rows y).
  static void row_spans(std::span<const std::uint16_t> depth, std::uint32_t resolution,
                        std::span<Span> rows, const Rect& rect) noexcept;

 private:
  struct Level {
    std::uint32_t resolution = 0;
    std::vector<Texel> texels;
  };
  std::vector<Level> levels_;
};

}  // namespace lfr::lf
