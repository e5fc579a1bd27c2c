#include "lfr/hal/core/lens.hpp"

namespace lfr::hal {

std::array<double, 2> distort(const Distortion& d, double x, double y) noexcept {
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * double(d.k3)));
  return {x * radial + 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x),
          y * radial + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y};
}

std::array<double, 2> undistort(const Distortion& d, double xd, double yd) noexcept {
  double x = xd;
  double y = yd;
  constexpr int kIterations = 20;
  for (int i = 0; i < kIterations; ++i) {
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * double(d.k3)));
    const double dx = 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x);
    const double dy = d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y;
    x = (xd - dx) / radial;
    y = (yd - dy) / radial;
  }
  return {x, y};
}

}  // namespace lfr::hal
