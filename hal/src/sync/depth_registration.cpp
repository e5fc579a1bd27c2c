#include "lfr/hal/sync/depth_registration.hpp"

#include <algorithm>
#include <cmath>

namespace lfr::hal {
namespace {

bool valid(const RigCamera& c) noexcept {
  return c.width > 0 && c.height > 0 && c.intrinsics.fx > 0.0f && c.intrinsics.fy > 0.0f;
}

// R R^T = I and det R = +1, to a tolerance fit for calibrated floats.
bool is_rotation(const std::array<float, 9>& r) noexcept {
  const auto m = [&r](std::size_t row, std::size_t column) { return double(r[3 * row + column]); };
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) {
      const double dot = m(i, 0) * m(j, 0) + m(i, 1) * m(j, 1) + m(i, 2) * m(j, 2);
      if (std::abs(dot - (i == j ? 1.0 : 0.0)) > 1e-4) {
        return false;
      }
    }
  }
  const double det = m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1)) -
                     m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0)) +
                     m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0));
  return det > 0.0;
}

}  // namespace

DepthRegistration::Span DepthRegistration::footprint(float centre, float size) noexcept {
  // Centres inside [centre - size / 2, centre + size / 2): none when the footprint is
  // smaller than a colour pixel and falls between centres; then the nearest.
  const auto first = static_cast<long>(std::ceil(centre - size / 2.0f));
  const long last = static_cast<long>(std::ceil(centre + size / 2.0f)) - 1;
  if (last < first) {
    const long nearest = std::lround(centre);
    return {nearest, nearest};
  }
  return {first, last};
}

expected<DepthRegistration, Error> DepthRegistration::create(const RigCamera& depth,
                                                             const RigCamera& colour,
                                                             const RigExtrinsics& extrinsics) {
  if (!valid(depth) || !valid(colour) || !is_rotation(extrinsics.rotation)) {
    return unexpected(Error::invalid_configuration);
  }
  DepthRegistration r;
  r.depth_ = depth;
  r.colour_ = colour;
  r.extrinsics_ = extrinsics;
  r.scale_u_ = colour.intrinsics.fx / depth.intrinsics.fx;
  r.scale_v_ = colour.intrinsics.fy / depth.intrinsics.fy;
  r.rays_.resize(std::size_t{depth.width} * depth.height);
  const Intrinsics& k = depth.intrinsics;
  for (std::uint32_t v = 0; v < depth.height; ++v) {
    for (std::uint32_t u = 0; u < depth.width; ++u) {
      r.rays_[std::size_t{v} * depth.width + u] = {(float(u) - k.cx) / k.fx,
                                                   (float(v) - k.cy) / k.fy};
    }
  }
  return r;
}

expected<RegistrationStats, Error> DepthRegistration::register_depth(
    std::span<const float> depth_m, std::span<float> out) const noexcept {
  if (depth_m.size() != rays_.size() || out.size() != std::size_t{colour_.width} * colour_.height) {
    return unexpected(Error::invalid_configuration);
  }
  for (float& z : out) {
    z = 0.0f;
  }
  RegistrationStats stats;
  const auto& R = extrinsics_.rotation;
  const auto& t = extrinsics_.translation;
  const Intrinsics& k = colour_.intrinsics;
  const Distortion& d = colour_.distortion;
  const bool distorted = !d.none();
  for (std::size_t i = 0; i < rays_.size(); ++i) {
    const float z = depth_m[i];
    if (!(z > 0.0f)) {
      continue;
    }
    ++stats.valid_in;
    const float x = rays_[i][0] * z;
    const float y = rays_[i][1] * z;
    const float xc = R[0] * x + R[1] * y + R[2] * z + t[0];
    const float yc = R[3] * x + R[4] * y + R[5] * z + t[1];
    const float zc = R[6] * x + R[7] * y + R[8] * z + t[2];
    if (!(zc > 0.0f)) {
      continue;  // behind the colour camera
    }
    float xn = xc / zc;
    float yn = yc / zc;
    if (distorted) {
      const auto [xd, yd] = distort(d, xn, yn);
      xn = static_cast<float>(xd);
      yn = static_cast<float>(yd);
    }
    const float uc = xn * k.fx + k.cx;
    const float vc = yn * k.fy + k.cy;
    // The depth pixel's footprint in the colour image: the colour pixels whose centres it
    // covers, at least the nearest one (a finer colour image would otherwise get holes).
    const float scale = z / zc;
    const Span su = footprint(uc, scale_u_ * scale);
    const Span sv = footprint(vc, scale_v_ * scale);
    if (su.last < 0 || sv.last < 0 || su.first >= long(colour_.width) ||
        sv.first >= long(colour_.height)) {
      continue;
    }
    ++stats.projected;
    for (long v = std::max(0L, sv.first); v <= std::min(sv.last, long(colour_.height) - 1); ++v) {
      for (long u = std::max(0L, su.first); u <= std::min(su.last, long(colour_.width) - 1); ++u) {
        float& dst = out[static_cast<std::size_t>(v) * colour_.width + static_cast<std::size_t>(u)];
        if (dst == 0.0f) {
          ++stats.written;
          dst = zc;
        } else if (zc < dst) {
          dst = zc;  // the nearer surface hides the farther
        }
      }
    }
  }
  return stats;
}

}  // namespace lfr::hal
