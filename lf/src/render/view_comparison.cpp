#include "lfr/lf/render/view_comparison.hpp"

#include <limits>

namespace lfr::lf {
namespace {

double luma(const std::uint8_t* rgb) noexcept {
  // BT.601, as OpenCV's RGB -> grey; 0..1.
  return (0.299 * rgb[0] + 0.587 * rgb[1] + 0.114 * rgb[2]) / 255.0;
}

}  // namespace

double Dissimilarity::score(double depth_weight, double missing_m) const noexcept {
  if (pixels == 0) {
    return std::numeric_limits<double>::infinity();
  }
  const double n = static_cast<double>(pixels);
  const double depth_sum = depth_ssd + static_cast<double>(depth_missing) * missing_m * missing_m;
  return intensity_ssd / n + depth_weight * depth_sum / n;
}

Dissimilarity& Dissimilarity::operator+=(const Dissimilarity& o) noexcept {
  intensity_ssd += o.intensity_ssd;
  depth_ssd += o.depth_ssd;
  pixels += o.pixels;
  depth_pixels += o.depth_pixels;
  depth_missing += o.depth_missing;
  return *this;
}

expected<Dissimilarity, Error> compare_view(const Intrinsics& k, const ViewBuffers& rendered,
                                            const ObservedImage& observed) noexcept {
  const std::size_t n = k.pixels();
  const bool depth = !observed.depth.empty();
  if (!k.valid() || rendered.rgb.size() != 3 * n || rendered.mask.size() != n ||
      observed.rgb.size() != 3 * n || (depth && observed.depth.size() != n) ||
      (depth && rendered.depth.size() != n) ||
      (!observed.mask.empty() && observed.mask.size() != n)) {
    return unexpected(Error::invalid_argument);
  }
  Dissimilarity d;
  for (std::size_t i = 0; i < n; ++i) {
    const bool covered = rendered.mask[i] != 0;
    if (!covered && (observed.mask.empty() || observed.mask[i] == 0)) {
      continue;
    }
    ++d.pixels;
    const double rendered_luma = covered ? luma(&rendered.rgb[3 * i]) : 0.0;
    const double e = rendered_luma - luma(&observed.rgb[3 * i]);
    d.intensity_ssd += e * e;
    if (depth) {
      const float zr = covered ? rendered.depth[i] : 0.0f;
      const float zo = observed.depth[i];
      if (zr > 0.0f && zo > 0.0f) {
        const double dz = static_cast<double>(zr) - static_cast<double>(zo);
        d.depth_ssd += dz * dz;
        ++d.depth_pixels;
      } else if (zr > 0.0f || zo > 0.0f) {
        ++d.depth_missing;
      }
    }
  }
  return d;
}

}  // namespace lfr::lf
