#pragma once
// Depth registered into the colour camera, for RGBz frames: every valid depth pixel (z along
// the ToF camera's optical axis, undistorted image) is lifted to a 3-D point, moved into the
// colour camera by the rig's extrinsics (x_rgb = R x_tof + t, metres) and projected with the
// colour camera's intrinsics and distortion; where several land on one colour pixel the
// nearest wins. Each depth pixel's ray is precomputed at create(); registering a frame is a
// multiply-add and a projection per pixel and allocates nothing.
//
// Nearest-pixel splatting: where the colour image is finer than the depth image, the
// registered depth has holes between samples (0, like every invalid pixel).

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "lfr/hal/core/lens.hpp"
#include "lfr/hal/error.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr::hal {

struct RigCamera {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  Intrinsics intrinsics;
  Distortion distortion;  // of the colour camera (the depth image is already undistorted)
};

struct RigExtrinsics {
  std::array<float, 9> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};  // row-major, ToF -> colour
  std::array<float, 3> translation{0, 0, 0};                 // metres
};

struct RegistrationStats {
  std::size_t valid_in = 0;   // depth pixels with a depth
  std::size_t projected = 0;  // of those, landing inside the colour image in front of it
  std::size_t written = 0;    // colour pixels that got a depth
};

class DepthRegistration {
 public:
  // invalid_configuration for empty images, zero focal lengths, or a rotation that is not one.
  static expected<DepthRegistration, Error> create(const RigCamera& depth, const RigCamera& colour,
                                                   const RigExtrinsics& extrinsics);

  // depth_m: the depth image (width x height of `depth`, z in metres, 0 invalid); out: the
  // colour camera's size, z in its frame, 0 where nothing landed.
  expected<RegistrationStats, Error> register_depth(std::span<const float> depth_m,
                                                    std::span<float> out) const noexcept;

 private:
  DepthRegistration() = default;

  RigCamera depth_;
  RigCamera colour_;
  RigExtrinsics extrinsics_;
  std::vector<std::array<float, 2>> rays_;  // per depth pixel: (x / z, y / z)
};

}  // namespace lfr::hal
