#pragma once
// Ground truth: the mesh itself seen by a pinhole camera, one ray per pixel (or `samples`^2
// rays, box-filtered, to remove aliasing from texture detail finer than a pixel). Used to
// measure light-field quality and to make synthetic test images.

#include "lfr/lf/error.hpp"
#include "lfr/lf/geometry/view.hpp"
#include "lfr/lf/offline/mesh.hpp"
#include "lfr/lf/offline/mesh_bvh.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr::lf {

class MeshRenderer {
 public:
  explicit MeshRenderer(const Mesh& mesh) : mesh_(mesh), bvh_(mesh) {}

  // Colour is the average of the samples that hit; depth and mask follow the pixel centre.
  expected<void, Error> render(const Intrinsics& k, const Pose& pose, const ViewBuffers& out,
                               int samples = 1) const;

 private:
  const Mesh& mesh_;
  MeshBvh bvh_;
};

}  // namespace lfr::lf
