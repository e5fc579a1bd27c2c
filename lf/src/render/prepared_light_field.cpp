#include "lfr/lf/render/prepared_light_field.hpp"

#include <cstdint>
#include <memory>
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

expected<std::shared_ptr<const PreparedLightField>, Error> PreparedLightField::create(
    const LightFieldFile& lf, const RenderSettings& settings, PreparedMaps maps) {
  if (!(settings.step > 0.0f) || !(settings.tolerance > 0.0f) ||
      !(settings.discard_factor >= 1.0f) || settings.threads < 1 || settings.threads > 256 ||
      (settings.warp && maps == PreparedMaps::depth_only)) {  // the warp's levels need colour
    return unexpected(Error::invalid_argument);
  }
  auto sphere = Icosphere::create(lf.info().level);
  if (!sphere) {
    return unexpected(sphere.error());
  }
  // make_shared cannot reach the private constructor.
  std::shared_ptr<PreparedLightField> p(new PreparedLightField(lf, settings, std::move(*sphere)));
  const std::uint32_t res = p->info_.resolution;
  const std::size_t texels = std::size_t{res} * res;
  const auto depth = lf.depth();
  if (p->info_.codec == Codec::raw &&
      reinterpret_cast<std::uintptr_t>(depth.data()) % alignof(std::uint16_t) == 0) {
    p->colour_ = reinterpret_cast<const std::uint8_t*>(lf.colour().data());
    p->depth_ = reinterpret_cast<const std::uint16_t*>(depth.data());
  } else {
    const bool colour_wanted =
        maps == PreparedMaps::colour_and_depth || p->info_.codec == Codec::raw;
    if (colour_wanted) {
      auto colour = LargeBuffer<std::uint8_t>::create(texels * 3 * p->info_.cameras);
      if (!colour) {
        return unexpected(Error::out_of_memory);
      }
      p->colour_copy_ = std::move(*colour);
    }
    auto depth_codes = LargeBuffer<std::uint16_t>::create(texels * p->info_.cameras);
    if (!depth_codes) {
      return unexpected(Error::out_of_memory);
    }
    p->depth_copy_ = std::move(*depth_codes);
    auto decode = [&](std::size_t cam, std::size_t /*lane*/) noexcept {
      const auto c = static_cast<std::uint32_t>(cam);
      decode_maps(p->info_.codec, res, lf.colour_map(c), lf.depth_map(c),
                  colour_wanted ? p->colour_copy_.span().subspan(cam * texels * 3, texels * 3)
                                : std::span<std::uint8_t>{},
                  p->depth_copy_.span().subspan(cam * texels, texels));
    };
    // Decoding (and the first touch of the copy's pages) is most of a block-coded light
    // field's start: camera by camera on the rendering threads asked for, when there are any.
    // (A pool that cannot start leaves it to this thread alone.)
    std::unique_ptr<WorkerPool> pool;
    if (settings.threads > 1) {
      if (auto started = WorkerPool::create(settings.threads, "lfr-decode")) {
        pool = std::move(*started);
      }
    }
    if (pool) {
      pool->run(p->info_.cameras, decode);
    } else {
      for (std::size_t cam = 0; cam < p->info_.cameras; ++cam) {
        decode(cam, 0);
      }
    }
    p->colour_ = colour_wanted ? p->colour_copy_.data() : nullptr;
    p->depth_ = p->depth_copy_.data();
    if (colour_wanted) {
      lf.release_resident();  // every map decoded: the file's pages are not read again
    }
  }
  auto pyramid =
      DepthPyramid::create(std::span(p->depth_, texels * p->info_.cameras), res, p->info_.cameras);
  if (!pyramid) {
    return unexpected(pyramid.error());
  }
  p->pyramid_ = std::move(*pyramid);
  p->geometry_ = std::make_unique<const detail::RayCastGeometry>(
      detail::ray_cast_geometry(p->info_, p->sphere_, p->map_, p->depth_, p->pyramid_, settings));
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
  const std::size_t texels = std::size_t{info_.resolution} * info_.resolution;
  return {depth_ + cam * texels, texels};
}

}  // namespace lfr::lf
