#pragma once
// An object's surface as points with normals in its own frame, gathered from the database
// views the light field renders (their depth back-projected), and a grid that answers
// "which surface point is nearest to x" in constant time: what aligning the model to a
// depth frame asks for every observed point at every step (private to the recogniser).
//
// The grid covers the object's bounding sphere (a cube of 2.5 radii); each cell holds the
// surface point nearest its centre, propagated outwards from the cells that hold points by
// two raster sweeps (exact for the seeds, within a cell's diagonal elsewhere: enough for
// point-to-plane alignment, which slides along the surface anyway).

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "lfr/lf/geometry/view.hpp"
#include "lfr/lf/render/view_image.hpp"

namespace lfr::recog::detail {

struct SurfacePoint {
  glm::vec3 position{0.0f};  // object frame, metres
  glm::vec3 normal{0.0f};    // unit, outwards (towards the camera that saw it)
};

class SurfaceModel {
 public:
  SurfaceModel() = default;
  SurfaceModel(const glm::vec3& centre, float radius);

  // The surface one rendered view shows (k its intrinsics, pose the view's model-to-camera):
  // every pixel whose four neighbours have depth on the same surface (no silhouette edge)
  // and which is not seen at a grazing angle.
  void add_view(const lf::ViewImage& image, const lf::Intrinsics& k, const lf::Pose& pose);
  // Merges the points per small cell (front and back faces apart) and builds the grid.
  void finish();

  [[nodiscard]] bool ready() const noexcept { return !grid_.empty(); }
  [[nodiscard]] float radius() const noexcept { return radius_; }
  [[nodiscard]] std::span<const SurfacePoint> points() const noexcept { return points_; }
  // The surface point nearest x (object frame); nullptr outside the grid.
  [[nodiscard]] const SurfacePoint* nearest(const glm::vec3& x) const noexcept;

 private:
  [[nodiscard]] glm::vec3 cell_centre(std::uint32_t cx, std::uint32_t cy,
                                      std::uint32_t cz) const noexcept;

  glm::vec3 origin_{0.0f};  // the grid's corner
  float radius_ = 0.0f;
  float cell_ = 1.0f;
  std::vector<SurfacePoint> points_;
  std::vector<std::uint32_t> grid_;  // side^3 indices into points_
};

}  // namespace lfr::recog::detail
