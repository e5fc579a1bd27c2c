#pragma once
// How far two renderings of the same view are apart, in the terms of the GLES renderer's
// parity targets: mean absolute colour difference over the pixels both cover, IoU of the
// coverage masks, and depth differences where both cover.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "mesh_support.hpp"

namespace lfr::testing {

struct ViewParity {
  std::size_t covered = 0;        // pixels both cover
  double mean_abs_colour = 0.0;   // 0..1, over the channels of the pixels both cover
  double iou = 1.0;               // both / either (1 when neither covers anything)
  double mean_depth_error = 0.0;  // metres, where both cover
  double depth_error_p99 = 0.0;   // metres: 99 % of the pixels both cover are within this
};

inline ViewParity view_parity(const Image& a, const Image& b) {
  ViewParity p;
  std::size_t either = 0;
  double colour = 0.0;
  std::vector<double> depth;
  for (std::size_t i = 0; i < a.mask.size(); ++i) {
    const bool ca = a.mask[i] != 0;
    const bool cb = b.mask[i] != 0;
    either += (ca || cb) ? 1 : 0;
    if (!ca || !cb) {
      continue;
    }
    ++p.covered;
    for (std::size_t c = 0; c < 3; ++c) {
      colour += std::abs(double(a.rgb[i * 3 + c]) - double(b.rgb[i * 3 + c]));
    }
    depth.push_back(std::abs(double(a.depth[i]) - double(b.depth[i])));
  }
  if (p.covered > 0) {
    p.mean_abs_colour = colour / (255.0 * 3.0 * double(p.covered));
    double sum = 0.0;
    for (const double d : depth) {
      sum += d;
    }
    p.mean_depth_error = sum / double(depth.size());
    const auto k = static_cast<std::ptrdiff_t>(0.99 * double(depth.size() - 1));
    std::nth_element(depth.begin(), depth.begin() + k, depth.end());
    p.depth_error_p99 = depth[static_cast<std::size_t>(k)];
  }
  if (either > 0) {
    p.iou = double(p.covered) / double(either);
  }
  return p;
}

}  // namespace lfr::testing
