#include "render_backend.hpp"

#include <chrono>
#include <iostream>
#include <utility>

#include "cli_options.hpp"
#include "resident_memory.hpp"

namespace lfr::tools {

LFR_DEFINE_NAMED_ENUM(Backend, LFR_TOOLS_BACKENDS)

expected<RenderBackend, std::string> RenderBackend::open(
    const lf::LightFieldFile& lf, Backend backend, const lf::RenderSettings& settings,
    const lf::GlesRendererOptions& capacity, std::string_view who, std::ostream& notes) {
  // One preparation (a block codec decoded once) for GLES and, should it fail, the CPU; for
  // GLES only the depth where the driver samples the colour blocks and never the warp's levels
  // (the CPU, should GLES then fail, prepares again with what it needs).
  RenderBackend b;
  std::shared_ptr<const lf::PreparedLightField> prepared;
  if (backend == Backend::gles) {
    const double before_context = resident_mb();
    auto context = lf::EglContext::create();
    b.gl_context_mb_ = resident_mb() - before_context;
    if (!context) {
      b.fallback_ = std::string(lf::message(context.error()));
    } else {
      b.context_ = std::make_unique<lf::EglContext>(std::move(*context));
      // GLES warps its depth maps as they are: the CPU warp's levels are not made for it.
      lf::RenderSettings for_gles = settings;
      for_gles.warp = false;
      auto p = lf::PreparedLightField::create(
          lf, for_gles, lf::GlesRenderer::maps_needed(*b.context_, lf.info().codec, capacity));
      if (!p) {
        return unexpected(std::string(lf::message(p.error())));
      }
      prepared = std::move(*p);
      auto gles = lf::GlesRenderer::create(*b.context_, *prepared, capacity);
      if (gles) {
        b.gl_ = b.context_->describe();
        b.gles_.emplace(std::move(*gles));
        return b;
      }
      b.fallback_ = std::string(lf::message(gles.error().error));
      if (!gles.error().log.empty()) {
        b.fallback_ += " (" + gles.error().stage + ": " + gles.error().log + ")";
      }
      b.context_.reset();
    }
    notes << who << ": GLES unavailable (" << b.fallback_ << "); rendering on the CPU\n";
  }
  if (!prepared || !(prepared->has_colour() || prepared->blocks()) ||
      prepared->settings().warp != settings.warp ||
      prepared->settings().warp_interior != settings.warp_interior || !capacity.depth_blocks) {
    // capacity.depth_blocks false: the maps decoded on the CPU as well (--decoded-maps).
    auto p = lf::PreparedLightField::create(lf, settings,
                                            capacity.depth_blocks
                                                ? lf::CpuRenderer::maps_needed(settings)
                                                : lf::PreparedMaps::colour_and_depth);
    if (!p) {
      return unexpected(std::string(lf::message(p.error())));
    }
    prepared = std::move(*p);
  }
  auto cpu = lf::CpuRenderer::create(std::move(prepared));
  if (!cpu) {
    return unexpected(std::string(lf::message(cpu.error())));
  }
  b.cpu_.emplace(std::move(*cpu));
  return b;
}

expected<void, lf::Error> RenderBackend::render(const lf::Intrinsics& k, const lf::Pose& pose,
                                                lf::RenderMode mode, const lf::ViewBuffers& out) {
  return gles_ ? gles_->render(k, pose, mode, out) : cpu_->render(k, pose, mode, out);
}

expected<void, lf::Error> RenderBackend::render_and_compare(const lf::Intrinsics& k,
                                                            std::span<const lf::Pose> poses,
                                                            lf::RenderMode mode,
                                                            const lf::ObservedImage& observed,
                                                            std::span<lf::Dissimilarity> out) {
  if (gles_) {
    return gles_->render_and_compare(k, poses, mode, observed, out);
  }
  rgb_.resize(k.pixels() * 3);
  depth_.resize(k.pixels());
  mask_.resize(k.pixels());
  return cpu_->render_and_compare(k, poses, mode, observed, {rgb_, depth_, mask_}, out);
}

std::optional<OpenedLightField> open_light_field(const std::string& path, Backend backend,
                                                 const lf::RenderSettings& settings,
                                                 const lf::GlesRendererOptions& capacity,
                                                 std::string_view who) {
  using Clock = std::chrono::steady_clock;
  const double resident_before = resident_mb();
  const auto t0 = Clock::now();
  auto file = lf::LightFieldFile::open(path);
  if (!file) {
    std::cerr << who << ": " << path << ": " << lf::message(file.error()) << '\n';
    return std::nullopt;
  }
  auto held = std::make_unique<lf::LightFieldFile>(std::move(*file));
  const auto t1 = Clock::now();
  auto renderer = RenderBackend::open(*held, backend, settings, capacity, who, std::cerr);
  if (!renderer) {
    std::cerr << who << ": " << renderer.error() << '\n';
    return std::nullopt;
  }
  const auto t2 = Clock::now();
  return OpenedLightField{std::move(held),
                          std::move(*renderer),
                          std::chrono::duration<double>(t1 - t0).count(),
                          std::chrono::duration<double>(t2 - t1).count(),
                          resident_before,
                          resident_mb()};
}

CLI::Option* add_backend_option(CLI::App& app, Backend& backend) {
  return add_enum_option(app, "--backend", backend, "Light-field renderer");
}

}  // namespace lfr::tools
