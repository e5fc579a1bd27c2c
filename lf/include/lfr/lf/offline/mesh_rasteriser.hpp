#pragma once
// Ground truth by rasterisation: the mesh drawn by a pinhole camera at any pose with a
// z-buffer, the way a GPU draws it. It gives the same image as MeshRenderer's ray casting
// (tested), many times faster on large images, which is what scene simulation for the
// hardware-in-the-loop runner needs.
//
// Per triangle: model -> camera (x_cam = R x + t), clipped against the near plane (a
// triangle crossing it becomes one or two), projected, and filled over its pixel bounding
// box with edge functions and the top-left rule (pixels on a shared edge are drawn once).
// Each sample keeps the nearest triangle and its perspective-correct barycentrics; shading
// (texture bilinear, vertex colour or material) happens once per visible sample afterwards.
// Two-sided, like the ray caster. Buffers for the largest image are made at create();
// render() allocates nothing.

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "lfr/lf/error.hpp"
#include "lfr/lf/geometry/view.hpp"
#include "lfr/lf/offline/mesh.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr::lf {

class MeshRasteriser {
 public:
  // Nothing nearer to the camera than this is drawn (metres).
  static constexpr float kNear = 1e-3f;

  // `mesh` must outlive the rasteriser and be consistent (Mesh::is_consistent). Images up
  // to max_width x max_height with up to max_samples^2 samples per pixel (1 .. 8).
  static expected<MeshRasteriser, Error> create(const Mesh& mesh, std::uint32_t max_width,
                                                std::uint32_t max_height, int max_samples = 1);

  // Same contract as MeshRenderer::render: colour is the average of the samples that hit
  // (samples x samples per pixel on a regular grid); depth (camera z) and mask follow the
  // pixel centre.
  expected<void, Error> render(const Intrinsics& k, const Pose& pose, const ViewBuffers& out,
                               int samples = 1);

 private:
  struct Fragment {
    float z;  // camera z of the nearest surface so far; +inf: nothing
    std::uint32_t triangle;
    float b1;  // perspective-correct barycentrics of corners 1 and 2
    float b2;
  };
  struct Vertex {
    glm::vec3 cam;   // camera frame
    glm::vec3 bary;  // weights of the original triangle's corners
  };

  MeshRasteriser(const Mesh& mesh, std::size_t capacity, int max_samples);
  void draw(std::uint32_t triangle, const Vertex* v, const Intrinsics& k, int samples) noexcept;

  const Mesh* mesh_;
  int max_samples_;
  std::size_t capacity_;
  std::uint32_t width_ = 0;  // the current frame's size in samples
  std::uint32_t height_ = 0;
  // samples x samples grid per pixel, then one more layer for the pixel centres.
  std::vector<Fragment> fragments_;
  std::vector<Fragment> centres_;
};

}  // namespace lfr::lf
