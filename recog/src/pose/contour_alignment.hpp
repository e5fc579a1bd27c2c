#pragma once
// Aligning a model's outline to a silhouette (private to the recogniser): the colour-only
// analogue of the depth alignment. The model's surface points that the view sees edge-on
// (its occluding contour) are projected, each paired with the nearest boundary pixel of the
// observed silhouette, and the pose moved by Levenberg-Marquardt on those reprojection
// errors; repeated with a shrinking reach. The outline's size pins the distance, which the
// box's size and a rendered comparison at 32-64 pixels pin only loosely.

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "lfr/lf/geometry/view.hpp"
#include "lfr/recog/pose/recogniser.hpp"
#include "pose/surface_model.hpp"

namespace lfr::recog::detail {

// For every pixel of a window of the frame, the nearest boundary pixel of a mask (a mask
// pixel with an unmasked 4-neighbour): two raster sweeps, 8-connected. Sized at
// construction; build() allocates nothing.
class ContourField {
 public:
  explicit ContourField(std::size_t max_pixels);
  // False when the window holds no boundary.
  bool build(std::span<const std::uint8_t> mask, std::uint32_t frame_width,
             std::uint32_t frame_height, const Roi& window) noexcept;
  // The nearest boundary pixel's centre (frame edge coordinates) to frame point (u, v); false
  // outside the window.
  [[nodiscard]] bool nearest(float u, float v, glm::vec2& out) const noexcept;

 private:
  std::vector<std::int32_t> nearest_;  // window index of the nearest boundary pixel, -1 none
  Roi window_;
};

struct ContourScratch {
  std::vector<glm::vec3> object;
  std::vector<glm::vec2> image;
  explicit ContourScratch(std::size_t n) : object(n), image(n) {}
};

// `start` moved so that the model's outline at k lies on the field's boundary; `start`
// itself when too few outline points land in the window.
[[nodiscard]] lf::Pose align_to_contour(const SurfaceModel& model, const ContourField& field,
                                        const lf::Intrinsics& k, const lf::Pose& start,
                                        float window_size, ContourScratch& scratch,
                                        std::uint32_t iterations) noexcept;

}  // namespace lfr::recog::detail
