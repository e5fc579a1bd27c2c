#pragma once
// Test scenes for the 6-DoF recogniser (lfr eval pose): camera frames rendered directly
// from meshes by the ground-truth rasteriser, never from light fields, so that what is
// measured is the recogniser and not the light field's interpolation.
//
// A scene is one object at a random pose (rotation uniform on SO(3), distance uniform in
// [min, max] object radii, its whole bounding sphere inside the frame, anywhere in it), on
// black or on a crop of a photograph, optionally partly hidden by occluders in front of it,
// with a random global lighting change and sensor noise. Everything is deterministic for a
// seed, and each ingredient draws from its own random stream, so switching one on or off
// (lighting, noise, depth) keeps the pose, the background and the occluders of the same
// seed: the tests compare a scene with and without an effect.

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "lfr/lf/geometry/view.hpp"
#include "lfr/lf/offline/mesh.hpp"
#include "lfr/lf/offline/mesh_rasteriser.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr::tools {

struct SceneOptions {
  std::uint32_t width = 640;
  std::uint32_t height = 480;
  // The camera; its width and height are replaced by the two above.
  lf::Intrinsics k{525.0f, 525.0f, 319.5f, 239.5f, 640, 480};
  // Distance of the camera to the bounding sphere's centre, in bounding-sphere radii.
  float min_distance_radii = 4.0f;
  float max_distance_radii = 10.0f;
  bool clutter = false;    // a photograph behind the object (else black)
  float occlusion = 0.0f;  // fraction of the object's pixels hidden by occluders, 0 .. 0.9
  bool lighting = false;   // random gain, gamma and colour cast over the whole frame
  bool noise = false;      // Gaussian noise on RGB, ToF-like noise on depth
  bool depth = false;      // also return a depth image
  std::uint64_t seed = 1;
};

// One object to draw. The generator keeps its own copy of the mesh.
struct SceneObject {
  lf::Mesh mesh;
  std::string name;
  lf::BoundingSphere sphere;  // usually mesh.bounding_sphere()
};

struct PoseScene {
  std::uint16_t class_id = 0;  // index into the generator's objects
  lf::Pose truth;              // model to camera, metres
  lf::Intrinsics k;
  std::vector<std::uint8_t> rgb;  // RGB8, width * height * 3, row-major
  std::vector<float> depth;       // camera z in metres, 0 = invalid; empty unless options.depth
  // 255 where the object is seen: its silhouette less what the occluders cover.
  std::vector<std::uint8_t> mask;
  // x, y, w, h of the object's FULL silhouette (occluded pixels included, clipped to the
  // frame): the box a detector that sees through occlusion would give, and what a
  // pre-stage crop around the object would be asked to cover.
  std::array<int, 4> roi{};
  float occluded_fraction = 0.0f;  // of the silhouette's pixels
};

class PoseSceneGenerator {
 public:
  // Errors (messages for people): no objects, an unreadable photograph, clutter without
  // photographs, options out of range (a minimum distance at which the bounding sphere
  // cannot fit in the frame included).
  [[nodiscard]] static expected<PoseSceneGenerator, std::string> create(
      std::vector<SceneObject> objects, const std::vector<std::string>& backgrounds,
      const SceneOptions& options);

  // The next scene of the sequence the seed defines.
  [[nodiscard]] expected<PoseScene, std::string> next();

  [[nodiscard]] const std::vector<SceneObject>& objects() const noexcept { return *objects_; }
  [[nodiscard]] const SceneOptions& options() const noexcept { return options_; }

  // Internals shared with pose_scene.cpp's helpers; not part of the interface.
  struct Photo;
  PoseSceneGenerator(PoseSceneGenerator&&) noexcept;
  PoseSceneGenerator& operator=(PoseSceneGenerator&&) noexcept;
  ~PoseSceneGenerator();

 private:
  PoseSceneGenerator(std::unique_ptr<std::vector<SceneObject>> objects, std::vector<Photo> photos,
                     const SceneOptions& options);

  // The rasterisers point into *objects_, which is held by pointer so that it never moves.
  std::unique_ptr<std::vector<SceneObject>> objects_;
  std::vector<lf::MeshRasteriser> rasterisers_;
  std::vector<Photo> photos_;
  SceneOptions options_;
  std::uint64_t index_ = 0;  // scenes made so far
};

// The noise model of a ToF camera on a depth image (width * height, metres, 0 = invalid),
// in place: Gaussian with sigma 1 mm * z^2 (z in metres), then a 1-pixel band on the far
// side of each depth discontinuity made invalid (the flying pixels a camera's filter
// removes), then 1 % of the pixels dropped at random.
void add_depth_noise(std::span<float> depth, std::uint32_t width, std::uint32_t height,
                     std::uint64_t seed);

}  // namespace lfr::tools
