#include "lfr/recog/pose/view_synthesiser.hpp"

namespace lfr::recog {

CpuSynthesiser::CpuSynthesiser(const lf::CpuRenderer& renderer, std::size_t max_pixels,
                               lf::RenderMode mode, std::size_t max_batch)
    : renderer_(&renderer), scratch_(max_pixels), mode_(mode), max_batch_(max_batch) {}

expected<CpuSynthesiser, Error> CpuSynthesiser::create(const lf::CpuRenderer& renderer,
                                                       std::size_t max_pixels, lf::RenderMode mode,
                                                       std::size_t max_batch) {
  if (max_pixels == 0 || max_pixels > std::size_t{4096} * 4096 || max_batch == 0) {
    return unexpected(Error::invalid_input);
  }
  return CpuSynthesiser(renderer, max_pixels, mode, max_batch);
}

const lf::LightFieldInfo& CpuSynthesiser::info() const noexcept {
  return renderer_->info();
}

expected<void, Error> CpuSynthesiser::compare(const lf::Intrinsics& k,
                                              std::span<const lf::Pose> poses,
                                              const lf::ObservedImage& observed,
                                              std::span<lf::Dissimilarity> out) noexcept {
  const std::size_t n = k.pixels();
  if (n > scratch_.mask.size() || poses.size() > max_batch_) {
    return unexpected(Error::capacity_exceeded);
  }
  const lf::ViewBuffers scratch{std::span(scratch_.rgb).first(3 * n),
                                std::span(scratch_.depth).first(n),
                                std::span(scratch_.mask).first(n)};
  if (!renderer_->render_and_compare(k, poses, mode_, observed, scratch, out)) {
    return unexpected(Error::invalid_input);
  }
  return {};
}

expected<void, Error> CpuSynthesiser::render(const lf::Intrinsics& k, const lf::Pose& pose,
                                             const lf::ViewBuffers& out) noexcept {
  if (!renderer_->render(k, pose, mode_, out)) {
    return unexpected(Error::invalid_input);
  }
  return {};
}

const lf::LightFieldInfo& GlesSynthesiser::info() const noexcept {
  return renderer_->info();
}

std::size_t GlesSynthesiser::max_batch() const noexcept {
  return renderer_->options().max_batch;
}

expected<void, Error> GlesSynthesiser::compare(const lf::Intrinsics& k,
                                               std::span<const lf::Pose> poses,
                                               const lf::ObservedImage& observed,
                                               std::span<lf::Dissimilarity> out) noexcept {
  if (!renderer_->render_and_compare(k, poses, mode_, observed, out)) {
    return unexpected(Error::invalid_input);
  }
  return {};
}

expected<void, Error> GlesSynthesiser::render(const lf::Intrinsics& k, const lf::Pose& pose,
                                              const lf::ViewBuffers& out) noexcept {
  if (!renderer_->render(k, pose, mode_, out)) {
    return unexpected(Error::invalid_input);
  }
  return {};
}

}  // namespace lfr::recog
