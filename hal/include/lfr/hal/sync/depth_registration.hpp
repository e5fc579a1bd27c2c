#pragma once
// Depth registered into the colour camera, for RGBz frames: every valid depth pixel (z along
// the ToF camera's optical axis, undistorted image) is lifted to a 3-D point, moved into the
// colour camera by the rig's extrinsics (x_rgb = R x_tof + t, metres) and projected with the
// colour camera's intrinsics and distortion; where several land on one colour pixel the
// nearest wins. Each depth pixel's ray is precomputed at create(); registering a frame is a
// multiply-add and a projection per pixel and allocates nothing.
//
// Footprint splatting: each depth sample covers the colour pixels whose centres fall inside
// its pixel's footprint there (the focal lengths' ratio, scaled by the depth change between
// the cameras), at least the nearest one, so a finer colour image gets no holes between
// samples; pixels nothing lands on stay 0, like every invalid pixel.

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
  struct Span {
    long first;
    long last;
  };
  static Span footprint(float centre, float size) noexcept;

  DepthRegistration() = default;

  RigCamera depth_;
  RigCamera colour_;
  RigExtrinsics extrinsics_;
  float scale_u_ = 1.0f;  // colour pixels per depth pixel
  float scale_v_ = 1.0f;
  std::vector<std::array<float, 2>> rays_;  // per depth pixel: (x / z, y / z)
};

}  // namespace lfr::hal
