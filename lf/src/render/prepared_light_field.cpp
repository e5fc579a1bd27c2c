#include "lfr/lf/render/prepared_light_field.hpp"

#include <cstdint>
#include <memory>
#include <span>
#include <utility>

#include "lfr/lf/storage/codec.hpp"
#include "lfr/platform/worker_pool.hpp"
#include "render/ray_cast_geometry.hpp"

namespace lfr::lf {

PreparedLightField::PreparedLightField(const LightFieldFile& lf, const RenderSettings& settings,
                                       Icosphere sphere)
    : file_(&lf),
      info_(lf.info()),
      settings_(settings),
      sphere_(std::move(sphere)),
      map_(info_.max_angle) {}

PreparedLightField::~PreparedLightField() = default;

namespace {

// Every camera's maps decoded into `rgb` (may be empty: depth alone) and `codes`, camera by
// camera on `threads` threads where there are more than one. Decoding (and the first touch of
// the copy's pages) is most of a block-coded light field's start. (A pool that cannot start
// leaves it to this thread alone.)
void decode_all(const LightFieldFile& lf, unsigned threads, std::span<std::uint8_t> rgb,
                std::span<std::uint16_t> codes) {
  const LightFieldInfo& info = lf.info();
  const std::size_t texels = std::size_t{info.resolution} * info.resolution;
  auto decode = [&](std::size_t cam, std::size_t /*lane*/) noexcept {
    const auto c = static_cast<std::uint32_t>(cam);
    decode_maps(info.codec, info.resolution, lf.colour_map(c), lf.depth_map(c),
                rgb.empty() ? rgb : rgb.subspan(cam * texels * 3, texels * 3),
                codes.subspan(cam * texels, texels));
  };
  std::unique_ptr<WorkerPool> pool;
  if (threads > 1) {
    if (auto started = WorkerPool::create(threads, "lfr-decode")) {
      pool = std::move(*started);
    }
  }
  if (pool) {
    pool->run(info.cameras, decode);
  } else {
    for (std::size_t cam = 0; cam < info.cameras; ++cam) {
      decode(cam, 0);
    }
  }
}

}  // namespace

expected<std::shared_ptr<const PreparedLightField>, Error> PreparedLightField::create(
    const LightFieldFile& lf, const RenderSettings& settings, PreparedMaps maps) {
  if (!(settings.step > 0.0f) || !(settings.tolerance > 0.0f) ||
      !(settings.discard_factor >= 1.0f) || settings.threads < 1 || settings.threads > 256 ||
      (settings.warp && maps != PreparedMaps::colour_and_depth)) {  // the levels need colour
    return unexpected(Error::invalid_argument);
  }
  auto sphere = Icosphere::create(lf.info().level);
  if (!sphere) {
    return unexpected(sphere.error());
  }
  // make_shared cannot reach the private constructor.
  std::shared_ptr<PreparedLightField> p(new PreparedLightField(lf, settings, std::move(*sphere)));
  const std::uint32_t res = p->info_.resolution;
  const std::size_t all_texels = std::size_t{res} * res * p->info_.cameras;
  const auto depth = lf.depth();
  // Depth decoded only for the pyramid and the geometry, when the maps stay blocks.
  LargeBuffer<std::uint16_t> depth_for_start;
  if (p->info_.codec == Codec::raw &&
      reinterpret_cast<std::uintptr_t>(depth.data()) % alignof(std::uint16_t) == 0) {
    p->colour_ = reinterpret_cast<const std::uint8_t*>(lf.colour().data());
    p->depth_ = reinterpret_cast<const std::uint16_t*>(depth.data());
  } else if (maps == PreparedMaps::blocks &&
             (p->info_.codec == Codec::bc1_bc4 || p->info_.codec == Codec::etc2_eac)) {
    auto codes = LargeBuffer<std::uint16_t>::create(all_texels);
    if (!codes) {
      return unexpected(Error::out_of_memory);
    }
    depth_for_start = std::move(*codes);
    decode_all(lf, settings.threads, {}, depth_for_start.span());
    p->colour_blocks_ = lf.colour().data();
    p->depth_blocks_ = depth.data();
  } else {
    const bool colour_wanted = maps != PreparedMaps::depth_only || p->info_.codec == Codec::raw;
    if (colour_wanted) {
      auto colour = LargeBuffer<std::uint8_t>::create(all_texels * 3);
      if (!colour) {
        return unexpected(Error::out_of_memory);
      }
      p->colour_copy_ = std::move(*colour);
    }
    auto depth_codes = LargeBuffer<std::uint16_t>::create(all_texels);
    if (!depth_codes) {
      return unexpected(Error::out_of_memory);
    }
    p->depth_copy_ = std::move(*depth_codes);
    decode_all(lf, settings.threads,
               colour_wanted ? p->colour_copy_.span() : std::span<std::uint8_t>{},
               p->depth_copy_.span());
    p->colour_ = colour_wanted ? p->colour_copy_.data() : nullptr;
    p->depth_ = p->depth_copy_.data();
    if (colour_wanted) {
      lf.release_resident();  // every map decoded: the file's pages are not read again
    }
  }
  const std::uint16_t* codes = p->depth_ != nullptr ? p->depth_ : depth_for_start.data();
  auto pyramid = DepthPyramid::create(std::span(codes, all_texels), res, p->info_.cameras);
  if (!pyramid) {
    return unexpected(pyramid.error());
  }
  p->pyramid_ = std::move(*pyramid);
  p->geometry_ = std::make_unique<const detail::RayCastGeometry>(
      detail::ray_cast_geometry(p->info_, p->sphere_, p->map_, codes, p->pyramid_, settings));
  if (settings.warp) {
    p->warp_levels_ = WarpLevels(p->map_, res, p->info_.cameras, p->colour_, p->depth_,
                                 p->geometry_->tolerance / p->geometry_->depth_scale);
  }
  return std::shared_ptr<const PreparedLightField>(std::move(p));
}

Bounds PreparedLightField::surface_bounds() const noexcept {
  return {geometry_->surface_min, geometry_->surface_max};
}

std::span<const std::uint8_t> PreparedLightField::colour_map(std::uint32_t cam) const noexcept {
  if (colour_ == nullptr) {
    return {};
  }
  const std::size_t texels = std::size_t{info_.resolution} * info_.resolution;
  return {colour_ + cam * texels * 3, texels * 3};
}

std::span<const std::uint16_t> PreparedLightField::depth_map(std::uint32_t cam) const noexcept {
  if (depth_ == nullptr) {
    return {};
  }
  const std::size_t texels = std::size_t{info_.resolution} * info_.resolution;
  return {depth_ + cam * texels, texels};
}

}  // namespace lfr::lf
