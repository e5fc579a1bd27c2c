#pragma once
// The light field's maps as the forward-warping renderer reads them: per camera a chain of
// levels of detail (level l has resolution >> l texels per side), so that a view warps the
// texels it can show and no more: a 64-pixel view of an object needs ~64 texels across it,
// not the 256 or 512 of the full map.
//
// Level 0 is the prepared maps themselves (not copied). A coarser texel is made from the
// 2x2 texels under it by the nearest-surface rule: with fewer than two of them on the object
// it is empty (the silhouette stays where the finer level's coverage crosses one half); else
// the nearest depth code and the texels within the tolerance of it are averaged, colour and
// depth alike, so that depths are never averaged across a silhouette or an occlusion edge.
//
// Beside the maps: per level a table of every texel's camera-local unit direction and the
// angle it spans (the same in every camera), and per camera, level and row the span of
// texels that hold the object, so that a warp walks the object's texels only.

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
  // `colour` (RGB8) and `depth` (codes): `cameras` maps of `resolution`^2, map after map,
  // read in place for level 0 (they must outlive this object). `tolerance_codes`: how far
  // (in depth codes) texels may lie from the nearest one and still be averaged with it.
  WarpLevels(const ParabolicMap& map, std::uint32_t resolution, std::uint32_t cameras,
             const std::uint8_t* colour, const std::uint16_t* depth, float tolerance_codes);

  [[nodiscard]] std::uint32_t level_count() const noexcept {
    return static_cast<std::uint32_t>(levels_.size());
  }
  [[nodiscard]] std::uint32_t resolution(std::uint32_t level) const noexcept {
    return levels_[level].resolution;
  }
  [[nodiscard]] std::span<const std::uint8_t> colour(std::uint32_t level,
                                                     std::uint32_t cam) const noexcept;
  [[nodiscard]] std::span<const std::uint16_t> depth(std::uint32_t level,
                                                     std::uint32_t cam) const noexcept;
  [[nodiscard]] std::span<const Texel> texels(std::uint32_t level) const noexcept {
    return levels_[level].texels;
  }
  [[nodiscard]] std::span<const Span> rows(std::uint32_t level, std::uint32_t cam) const noexcept;
  // Bytes held beyond level 0's maps (which are the prepared light field's).
  [[nodiscard]] std::size_t bytes() const noexcept;

 private:
  struct Level {
    std::uint32_t resolution = 0;
    const std::uint8_t* colour = nullptr;  // level 0: the prepared maps; else colour_store
    const std::uint16_t* depth = nullptr;
    std::vector<std::uint8_t> colour_store;
    std::vector<std::uint16_t> depth_store;
    std::vector<Texel> texels;
    std::vector<Span> rows;  // cameras * resolution
  };
  std::vector<Level> levels_;
};

}  // namespace lfr::lf
