#include "render_backend.hpp"

#include <utility>

namespace lfr::tools {

expected<RenderBackend, std::string> RenderBackend::open(
    const lf::LightFieldFile& lf, std::string_view backend, const lf::RenderSettings& settings,
    const lf::GlesRendererOptions& capacity, std::string_view who, std::ostream& notes) {
  if (backend != "cpu" && backend != "gles") {
    return unexpected(std::string("--backend must be cpu or gles"));
  }
  RenderBackend b;
  if (backend == "gles") {
    auto context = lf::EglContext::create();
    if (!context) {
      b.fallback_ = std::string(lf::message(context.error()));
    } else {
      b.context_ = std::make_unique<lf::EglContext>(std::move(*context));
      auto gles = lf::GlesRenderer::create(*b.context_, lf, settings, capacity);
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
  auto cpu = lf::CpuRenderer::create(lf, settings);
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

}  // namespace lfr::tools
