#pragma once
// A camera's pinhole intrinsics and lens distortion (OpenCV's Brown-Conrady model: radial
// k1, k2, k3 and tangential p1, p2), and the mapping between distorted and undistorted
// normalised image points. The inverse is for configure time (it iterates); the forward model
// is a handful of multiply-adds, cheap enough per point where no table can serve (depth
// registration projects points whose depth is only known per frame).

#include <array>

namespace lfr::hal {

struct Intrinsics {
  float fx = 0.0f;  // pixels
  float fy = 0.0f;
  float cx = 0.0f;  // principal point, pixels (centre of pixel (0,0) at 0)
  float cy = 0.0f;
};

struct Distortion {
  float k1 = 0.0f;
  float k2 = 0.0f;
  float p1 = 0.0f;
  float p2 = 0.0f;
  float k3 = 0.0f;

  [[nodiscard]] bool none() const noexcept {
    return k1 == 0.0f && k2 == 0.0f && p1 == 0.0f && p2 == 0.0f && k3 == 0.0f;
  }
};

// The normalised point (x, y) = ((u - cx) / fx, (v - cy) / fy) of an ideal pinhole, where the
// lens puts it.
[[nodiscard]] std::array<double, 2> distort(const Distortion& d, double x, double y) noexcept;

// The inverse, by fixed-point iteration (OpenCV's undistortPoints): exact to ~1e-9 within
// the lens's usable field.
[[nodiscard]] std::array<double, 2> undistort(const Distortion& d, double xd, double yd) noexcept;

}  // namespace lfr::hal
