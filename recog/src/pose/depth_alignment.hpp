#pragma once
// Aligning a model's surface to the points a depth camera saw (private to the recogniser):
// point-to-plane ICP, Gauss-Newton on the six pose parameters.
//
// Each observed point (camera frame) is paired with the model's surface point nearest it
// (SurfaceModel's grid, in the model's frame) when that point is within the step's reach and
// faces the camera; the residual is the distance along the model's normal. The reach shrinks
// from `start_reach` to `end_reach` (shares of the radius) over the first half of the
// iterations: wide at first, to pull in a start that is tens of degrees off, narrow at the
// end, where an occluder or clutter beside the object would bend the fit. Residuals beyond a
// third of the reach count less (Huber). Allocation-free; the observed points are the
// caller's.
//
// What it cannot do: turn a start that faces the wrong way (a flipped view of a shape that
// looks alike from both sides), or judge colour. The recogniser renders and compares what it
// returns.

#include <cstdint>
#include <span>

#include <glm/vec3.hpp>

#include "lfr/lf/geometry/view.hpp"
#include "pose/surface_model.hpp"

namespace lfr::recog::detail {

struct AlignOptions {
  std::uint32_t iterations = 8;
  float start_reach = 0.3f;  // radii
  float end_reach = 0.05f;   // radii
  // Added to the normal equations' diagonal, a share of its mean. Next to nothing pulls a
  // distant start in fastest; a tenth keeps what the points leave open (the turn about a
  // symmetric shape's axis, the slide along a flat patch) where it was instead of wandering
  // with the pairing's noise, at the cost of slower steps: for polishing a refined pose.
  double damping = 1e-6;
};

struct Alignment {
  lf::Pose pose;
  float inlier_share = 0.0f;  // of the observed points within end_reach of the surface
  std::uint32_t iterations = 0;
};

// The share of the model's points facing the camera at `pose` that project outside the
// foreground (or the frame): the silhouette's overflow, without rendering. What the
// alignment cannot see (it pairs observed points only), e.g. a pose that explains the
// visible surface while the rest of the object sticks out where the frame shows none.
[[nodiscard]] float silhouette_overflow(const SurfaceModel& model, const lf::Pose& pose,
                                        const lf::Intrinsics& k,
                                        std::span<const std::uint8_t> foreground) noexcept;

[[nodiscard]] Alignment align_to_surface(const SurfaceModel& model,
                                         std::span<const glm::vec3> observed, const lf::Pose& start,
                                         const AlignOptions& o) noexcept;

}  // namespace lfr::recog::detail
