#pragma once
// What analysis by synthesis asks of a light-field renderer: render candidate poses of one
// object and say how far each is from the observed image (paper, section 3), or render one
// view for a person to look at. One interface over the CPU and the GLES renderer, so the
// recogniser and its optimiser serve either backend alike; one synthesiser per object (each
// object's light field has its own renderer).
//
// Batches are capped at create(): the recogniser sizes its candidate batches to fit, and a
// GPU renders a batch in one go. Calls allocate nothing.

#include <cstdint>
#include <span>

#include "lfr/lf/geometry/view.hpp"
#include "lfr/lf/gles/gles_renderer.hpp"
#include "lfr/lf/render/cpu_renderer.hpp"
#include "lfr/lf/render/view_comparison.hpp"
#include "lfr/lf/render/view_image.hpp"
#include "lfr/lf/storage/light_field_file.hpp"
#include "lfr/platform/expected.hpp"
#include "lfr/recog/error.hpp"

namespace lfr::recog {

class ViewSynthesiser {
 public:
  ViewSynthesiser() = default;
  ViewSynthesiser(const ViewSynthesiser&) = delete;
  ViewSynthesiser& operator=(const ViewSynthesiser&) = delete;
  virtual ~ViewSynthesiser() = default;

  [[nodiscard]] virtual const lf::LightFieldInfo& info() const noexcept = 0;
  // The most poses one compare() takes.
  [[nodiscard]] virtual std::size_t max_batch() const noexcept = 0;
  // out[i]: poses[i] rendered at k and compared with `observed` (k's size).
  virtual expected<void, Error> compare(const lf::Intrinsics& k, std::span<const lf::Pose> poses,
                                        const lf::ObservedImage& observed,
                                        std::span<lf::Dissimilarity> out) noexcept = 0;
  virtual expected<void, Error> render(const lf::Intrinsics& k, const lf::Pose& pose,
                                       const lf::ViewBuffers& out) noexcept = 0;

 protected:
  ViewSynthesiser(ViewSynthesiser&&) noexcept = default;
  ViewSynthesiser& operator=(ViewSynthesiser&&) noexcept = default;
};

// Over a CpuRenderer (which must outlive it), with a scratch view of up to max_pixels.
class CpuSynthesiser final : public ViewSynthesiser {
 public:
  static expected<CpuSynthesiser, Error> create(const lf::CpuRenderer& renderer,
                                                std::size_t max_pixels,
                                                lf::RenderMode mode = lf::RenderMode::fast,
                                                std::size_t max_batch = 16);
  CpuSynthesiser(CpuSynthesiser&&) noexcept = default;
  CpuSynthesiser& operator=(CpuSynthesiser&&) noexcept = default;
  ~CpuSynthesiser() override = default;

  [[nodiscard]] const lf::LightFieldInfo& info() const noexcept override;
  [[nodiscard]] std::size_t max_batch() const noexcept override { return max_batch_; }
  expected<void, Error> compare(const lf::Intrinsics& k, std::span<const lf::Pose> poses,
                                const lf::ObservedImage& observed,
                                std::span<lf::Dissimilarity> out) noexcept override;
  expected<void, Error> render(const lf::Intrinsics& k, const lf::Pose& pose,
                               const lf::ViewBuffers& out) noexcept override;

 private:
  CpuSynthesiser(const lf::CpuRenderer& renderer, std::size_t max_pixels, lf::RenderMode mode,
                 std::size_t max_batch);
  const lf::CpuRenderer* renderer_;
  lf::ViewImage scratch_;
  lf::RenderMode mode_;
  std::size_t max_batch_;
};

// Over a GlesRenderer (which must outlive it; calls from its context's thread only).
class GlesSynthesiser final : public ViewSynthesiser {
 public:
  explicit GlesSynthesiser(lf::GlesRenderer& renderer,
                           lf::RenderMode mode = lf::RenderMode::fast) noexcept
      : renderer_(&renderer), mode_(mode) {}
  GlesSynthesiser(GlesSynthesiser&&) noexcept = default;
  GlesSynthesiser& operator=(GlesSynthesiser&&) noexcept = default;
  ~GlesSynthesiser() override = default;

  [[nodiscard]] const lf::LightFieldInfo& info() const noexcept override;
  [[nodiscard]] std::size_t max_batch() const noexcept override;
  expected<void, Error> compare(const lf::Intrinsics& k, std::span<const lf::Pose> poses,
                                const lf::ObservedImage& observed,
                                std::span<lf::Dissimilarity> out) noexcept override;
  expected<void, Error> render(const lf::Intrinsics& k, const lf::Pose& pose,
                               const lf::ViewBuffers& out) noexcept override;

 private:
  lf::GlesRenderer* renderer_;
  lf::RenderMode mode_;
};

}  // namespace lfr::recog
