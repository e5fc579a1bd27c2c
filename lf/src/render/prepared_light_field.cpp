#include "lfr/lf/render/prepared_light_field.hpp"

#include <algorithm>
#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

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

// Runs body(camera, lane) for every camera, on `threads` threads (lanes 0 .. threads - 1)
// where there are more than one (a pool that cannot start leaves it to this thread alone).
template <class Body>
void for_each_camera(std::uint32_t cameras, unsigned threads, Body&& body) {
  std::unique_ptr<WorkerPool> pool;
  if (threads > 1) {
    if (auto started = WorkerPool::create(threads, "lfr-prepare")) {
      pool = std::move(*started);
    }
  }
  auto task = [&](std::size_t cam, std::size_t lane) noexcept {
    body(static_cast<std::uint32_t>(cam), lane);
  };
  if (pool) {
    pool->run(cameras, task);
    return;
  }
  for (std::size_t cam = 0; cam < cameras; ++cam) {
    task(cam, 0);
  }
}

}  // namespace

expected<std::shared_ptr<const PreparedLightField>, Error> PreparedLightField::create(
    const LightFieldFile& lf, const RenderSettings& settings, PreparedMaps maps) {
  if (!(settings.step > 0.0f) || !(settings.tolerance > 0.0f) ||
      !(settings.discard_factor >= 1.0f) || settings.threads < 1 || settings.threads > 256) {
    return unexpected(Error::invalid_argument);
  }
  auto sphere = Icosphere::create(lf.info().level);
  if (!sphere) {
    return unexpected(sphere.error());
  }
  // make_shared cannot reach the private constructor.
  std::shared_ptr<PreparedLightField> p(new PreparedLightField(lf, settings, std::move(*sphere)));
  const LightFieldInfo& info = p->info_;
  const std::uint32_t res = info.resolution;
  const std::size_t texels = std::size_t{res} * res;
  const std::size_t all_texels = texels * info.cameras;
  const auto depth = lf.depth();
  // Maps kept in their blocks are decoded camera by camera into a lane's scratch map, only
  // for the pyramid and the geometry; decoded maps are decoded into their copies.
  bool scratch = false;
  bool colour_wanted = false;
  if (info.codec == Codec::raw &&
      reinterpret_cast<std::uintptr_t>(depth.data()) % alignof(std::uint16_t) == 0) {
    p->colour_ = reinterpret_cast<const std::uint8_t*>(lf.colour().data());
    p->depth_ = reinterpret_cast<const std::uint16_t*>(depth.data());
  } else if (maps == PreparedMaps::blocks &&
             (info.codec == Codec::bc1_bc4 || info.codec == Codec::etc2_eac)) {
    scratch = true;
    p->colour_blocks_ = lf.colour().data();
    p->depth_blocks_ = depth.data();
  } else {
    colour_wanted = maps != PreparedMaps::depth_only || info.codec == Codec::raw;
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
    p->colour_ = colour_wanted ? p->colour_copy_.data() : nullptr;
    p->depth_ = p->depth_copy_.data();
  }
  auto pyramid = DepthPyramid::create(res, info.cameras);
  if (!pyramid) {
    return unexpected(pyramid.error());
  }
  p->pyramid_ = std::move(*pyramid);
  detail::RayCastGeometry geometry = detail::ray_cast_frame(info, p->sphere_, p->map_, settings);
  const detail::SurfaceBox surface(info, p->map_, p->pyramid_);
  // Per lane: its bounds of the surface, the pyramid's scratch columns, and with blocks a
  // decoded map.
  const std::size_t lanes = std::max<unsigned>(settings.threads, 1);
  std::vector<detail::SurfaceBox::Bounds> bounds(lanes);
  std::vector<std::uint16_t> columns(lanes * 2 * res);
  std::vector<std::uint16_t> decoded(scratch ? lanes * texels : 0);
  // Camera by camera: its maps decoded (a block codec's, or raw maps the file holds
  // misaligned), its pyramid cells, its part of the surface's box. Decoding (and the first
  // touch of a copy's pages) is most of a block-coded light field's start.
  for_each_camera(info.cameras, settings.threads, [&](std::uint32_t cam, std::size_t lane) {
    std::uint16_t* out = scratch                            ? decoded.data() + lane * texels
                         : p->depth_copy_.data() != nullptr ? p->depth_copy_.data() + cam * texels
                                                            : nullptr;
    if (out != nullptr) {
      decode_maps(info.codec, res, lf.colour_map(cam), lf.depth_map(cam),
                  colour_wanted ? p->colour_copy_.span().subspan(cam * texels * 3, texels * 3)
                                : std::span<std::uint8_t>{},
                  std::span(out, texels));
    }
    const std::uint16_t* map = out != nullptr ? out : p->depth_ + cam * texels;
    p->pyramid_.fill_map(cam, std::span(map, texels),
                         std::span(columns).subspan(lane * 2 * res, std::size_t{2} * res));
    surface.grow(geometry, cam, map, p->pyramid_, bounds[lane]);
  });
  for (std::size_t l = 1; l < lanes; ++l) {
    bounds[0].merge(bounds[l]);
  }
  detail::set_surface_box(geometry, info, p->map_, bounds[0]);
  p->geometry_ = std::make_unique<const detail::RayCastGeometry>(std::move(geometry));
  if (colour_wanted) {
    lf.release_resident();  // every map decoded: the file's pages are not read again
  }
  if (settings.warp) {
    p->warp_levels_ = WarpLevels(p->map_, res);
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
