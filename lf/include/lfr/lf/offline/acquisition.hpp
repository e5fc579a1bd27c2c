#pragma once
// Light-field acquisition from a mesh (offline; paper, section 2.2): for every camera of an
// icosphere around the object's bounding sphere, one ray per parabolic-map texel is cast
// into the mesh; the first hit gives the texel's colour and its depth (distance from the
// camera centre along the ray, metres). Rays rather than a rasteriser, because the
// parabolic projection bends the mesh's straight edges: a rasteriser would have to
// subdivide every triangle until the bend is below a texel, rays are exact as they are.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "lfr/lf/error.hpp"
#include "lfr/lf/offline/mesh.hpp"
#include "lfr/lf/storage/codec.hpp"
#include "lfr/lf/storage/light_field_file.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr::lf {

struct AcquisitionOptions {
  int level = 3;                   // 642 cameras
  std::uint32_t resolution = 256;  // map texels per side
  Codec codec = Codec::raw;
  // Camera-sphere radius as a multiple of the object's bounding radius (> 1).
  float camera_distance = 2.0f;
  // Parabolic cone half-angle in radians; 0 fits the object's cone (seen from a camera, the
  // bounding sphere subtends asin(1 / camera_distance)) with a small margin.
  float max_angle = 0.0f;
  // Time-of-flight-like depth noise: Gaussian with sigma = depth_noise * depth^2 (metres;
  // depth_noise is the sigma at 1 m). 0 = exact depth. Reproducible from `seed`.
  float depth_noise = 0.0f;
  std::uint64_t seed = 1;
  unsigned threads = 0;  // 0: one per hardware thread
  std::string name;
  float source_scale = 1.0f;  // metres per unit of the source model, recorded in the file
  // Called on the calling thread while cameras complete.
  std::function<void(std::uint32_t done, std::uint32_t total)> progress;
};

struct AcquiredLightField {
  LightFieldInfo info;
  std::vector<std::byte> colour;
  std::vector<std::byte> depth;
};

[[nodiscard]] expected<AcquiredLightField, Error> acquire(const Mesh& mesh,
                                                          const AcquisitionOptions& options);

}  // namespace lfr::lf
