// The GLES renderer in a build without EGL/GLES (LFR_WITH_GLES=OFF): there is no context to
// render with, so create() says so and callers fall back to the CPU renderer.
#include "lfr/lf/gles/gles_renderer.hpp"

namespace lfr::lf {

struct GlesRenderer::State {
  LightFieldInfo info;
  GlesRendererOptions options;
};

expected<GlesRenderer, GlShaderFailure> GlesRenderer::create(const EglContext& /*context*/,
                                                             const LightFieldFile& /*lf*/,
                                                             RenderSettings /*settings*/,
                                                             GlesRendererOptions /*options*/) {
  return unexpected(GlShaderFailure{Error::gl_unavailable, "", "built without GLES"});
}

expected<GlesRenderer, GlShaderFailure> GlesRenderer::create(const EglContext& /*context*/,
                                                             const PreparedLightField& /*prepared*/,
                                                             GlesRendererOptions /*options*/) {
  return unexpected(GlShaderFailure{Error::gl_unavailable, "", "built without GLES"});
}

PreparedMaps GlesRenderer::maps_needed(const EglContext& /*context*/, Codec /*codec*/,
                                       const GlesRendererOptions& /*options*/) noexcept {
  return PreparedMaps::colour_and_depth;
}

GlesRenderer::GlesRenderer(std::unique_ptr<State> state) : state_(std::move(state)) {}
GlesRenderer::GlesRenderer(GlesRenderer&&) noexcept = default;
GlesRenderer& GlesRenderer::operator=(GlesRenderer&&) noexcept = default;
GlesRenderer::~GlesRenderer() = default;

const LightFieldInfo& GlesRenderer::info() const noexcept {
  return state_->info;
}
const GlesRendererOptions& GlesRenderer::options() const noexcept {
  return state_->options;
}
bool GlesRenderer::samples_codec_natively() const noexcept {
  return false;
}
bool GlesRenderer::samples_depth_natively() const noexcept {
  return false;
}
std::uint32_t GlesRenderer::maps_per_layer() const noexcept {
  return 0;
}

expected<void, Error> GlesRenderer::render(const Intrinsics& /*k*/, const Pose& /*pose*/,
                                           RenderMode /*mode*/,
                                           const ViewBuffers& /*out*/) noexcept {
  return unexpected(Error::gl_unavailable);
}

expected<void, Error> GlesRenderer::submit(const Intrinsics& /*k*/, const Pose& /*pose*/,
                                           RenderMode /*mode*/) noexcept {
  return unexpected(Error::gl_unavailable);
}

expected<void, Error> GlesRenderer::collect(const ViewBuffers& /*out*/) noexcept {
  return unexpected(Error::gl_unavailable);
}

expected<void, Error> GlesRenderer::render_and_compare(const Intrinsics& /*k*/,
                                                       std::span<const Pose> /*poses*/,
                                                       RenderMode /*mode*/,
                                                       const ObservedImage& /*observed*/,
                                                       std::span<Dissimilarity> /*out*/) noexcept {
  return unexpected(Error::gl_unavailable);
}

}  // namespace lfr::lf
