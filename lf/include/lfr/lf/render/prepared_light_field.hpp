#pragma once
// What both light-field renderers derive from a light field before their first frame, made
// in one place: the settings checked, the icosphere, the maps decoded once (raw maps used in
// place where they are aligned), the min/max depth pyramid and the ray-cast geometry (camera
// frames, depth scale, the object's box), and the warp's levels' texel tables. Shared, read-only,
// by every renderer made from it: a block-codec light field is decoded once even when the GLES
// renderer falls back to the CPU's, and two renderers of one light field hold one copy of its maps.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "lfr/lf/error.hpp"
#include "lfr/lf/geometry/icosphere.hpp"
#include "lfr/lf/geometry/parabolic_map.hpp"
#include "lfr/lf/render/depth_pyramid.hpp"
#include "lfr/lf/render/render_settings.hpp"
#include "lfr/lf/render/warp_levels.hpp"
#include "lfr/lf/storage/light_field_file.hpp"
#include "lfr/platform/expected.hpp"
#include "lfr/platform/large_buffer.hpp"

namespace lfr::lf {

namespace detail {
struct RayCastGeometry;
}  // namespace detail

// An axis-aligned box, model frame, metres; empty (min > max) when it holds nothing.
struct Bounds {
  glm::vec3 min{1.0f};
  glm::vec3 max{-1.0f};
  [[nodiscard]] bool empty() const noexcept { return min.x > max.x; }
};

// Which maps a preparation decodes: a renderer that samples the file's colour blocks itself
// (the GLES renderer, where the driver has the codec's format) needs only the depth codes,
// and is spared the decoded colour (3 bytes a texel) and the time to make it. `blocks` keeps
// bc1_bc4's and etc2_eac's maps where the file holds them, 1 byte a texel against the decoded
// 5, for a renderer that decodes the texels it fetches (CpuRenderer; GLES reads bc1_bc4's); raw is
// read in place and dxt3 decoded as colour_and_depth.
enum class PreparedMaps : std::uint8_t { colour_and_depth, depth_only, blocks };

class PreparedLightField {
 public:
  // `lf` must outlive every renderer made from the result (raw maps are read in place).
  // invalid_argument for settings out of range (step, tolerance > 0; discard_factor >= 1;
  // threads 1 to 256). Block codecs are decoded on `settings.threads` threads. `depth_only`
  // leaves a block-coded light field's colour undecoded (has_colour() false; raw maps always
  // have theirs, in place). Depth is decoded for the pyramid and the geometry either way; kept
  // as blocks, the decoded copy is let go once they are made.
  static expected<std::shared_ptr<const PreparedLightField>, Error> create(
      const LightFieldFile& lf, const RenderSettings& settings = {},
      PreparedMaps maps = PreparedMaps::colour_and_depth);

  PreparedLightField(const PreparedLightField&) = delete;
  PreparedLightField& operator=(const PreparedLightField&) = delete;
  ~PreparedLightField();

  [[nodiscard]] const LightFieldFile& file() const noexcept { return *file_; }
  [[nodiscard]] const LightFieldInfo& info() const noexcept { return info_; }
  [[nodiscard]] const RenderSettings& settings() const noexcept { return settings_; }
  [[nodiscard]] const Icosphere& sphere() const noexcept { return sphere_; }
  [[nodiscard]] const ParabolicMap& map() const noexcept { return map_; }
  [[nodiscard]] const DepthPyramid& pyramid() const noexcept { return pyramid_; }
  [[nodiscard]] const detail::RayCastGeometry& geometry() const noexcept { return *geometry_; }
  // Where the maps see the object: the bounds of every object texel's surface point, exactly.
  [[nodiscard]] Bounds surface_bounds() const noexcept;
  // The maps' levels of detail, as RenderMode::warp reads them (empty unless settings().warp):
  // their texel tables; a camera's coarser maps are made as the warp needs them.
  [[nodiscard]] const WarpLevels& warp_levels() const noexcept { return warp_levels_; }
  // Every camera's maps, camera after camera: RGB8 colour and uint16 depth codes. The colour
  // is null (its maps empty) where the preparation was made depth_only for a block codec, and
  // both are where it keeps blocks().
  [[nodiscard]] bool has_colour() const noexcept { return colour_ != nullptr; }
  [[nodiscard]] const std::uint8_t* colour() const noexcept { return colour_; }
  [[nodiscard]] const std::uint16_t* depth() const noexcept { return depth_; }
  [[nodiscard]] std::span<const std::uint8_t> colour_map(std::uint32_t cam) const noexcept;
  [[nodiscard]] std::span<const std::uint16_t> depth_map(std::uint32_t cam) const noexcept;
  // Whether the maps are the file's own bytes (raw, aligned, or blocks) rather than a decoded copy.
  [[nodiscard]] bool in_place() const noexcept { return depth_copy_.empty(); }
  // Whether the maps are blocks as the file holds them (PreparedMaps::blocks; bc1_bc4 or
  // etc2_eac, info().codec says which): then colour() and depth() are null, and a renderer
  // reads texels through block_texels.hpp (bc1_bc4) or etc_texels.hpp (etc2_eac).
  [[nodiscard]] bool blocks() const noexcept { return depth_blocks_ != nullptr; }
  [[nodiscard]] const std::byte* colour_blocks() const noexcept { return colour_blocks_; }
  [[nodiscard]] const std::byte* depth_blocks() const noexcept { return depth_blocks_; }

 private:
  PreparedLightField(const LightFieldFile& lf, const RenderSettings& settings, Icosphere sphere);

  const LightFieldFile* file_;
  LightFieldInfo info_;
  RenderSettings settings_;
  Icosphere sphere_;
  ParabolicMap map_;
  const std::uint8_t* colour_ = nullptr;
  const std::uint16_t* depth_ = nullptr;
  const std::byte* colour_blocks_ = nullptr;  // PreparedMaps::blocks: the file's sections
  const std::byte* depth_blocks_ = nullptr;
  // Decoded maps, for block codecs (and a misaligned raw section); empty when used in place.
  LargeBuffer<std::uint8_t> colour_copy_;
  LargeBuffer<std::uint16_t> depth_copy_;
  DepthPyramid pyramid_;
  std::unique_ptr<const detail::RayCastGeometry> geometry_;
  WarpLevels warp_levels_;
};

}  // namespace lfr::lf
