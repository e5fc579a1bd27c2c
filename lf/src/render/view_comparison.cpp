#include "lfr/lf/render/view_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lfr::lf {
namespace {

// Below this a luma variance is flat (8-bit quantisation alone gives about 1e-6): NCC of a
// constant is undefined, and near it only noise.
constexpr double kMinLumaVariance = 1e-8;

double luma(const std::uint8_t* rgb) noexcept {
  // BT.601, as OpenCV's RGB -> grey; 0..1.
  return (0.299 * rgb[0] + 0.587 * rgb[1] + 0.114 * rgb[2]) / 255.0;
}

double count(std::uint64_t n) noexcept {
  return static_cast<double>(n);
}

void add_moments(Dissimilarity& d, double r, double o) noexcept {
  ++d.correlated;
  d.sum_r += r;
  d.sum_o += o;
  d.sum_rr += r * r;
  d.sum_oo += o * o;
  d.sum_ro += r * o;
}

// One compared pixel's depths (zr 0 where the candidate does not cover it). Branches, not
// selects: masks and depth holes come in runs, so they predict well, and measured with
// cachegrind a branch-free form ran more instructions for the same mispredictions.
void add_depth(Dissimilarity& d, float zr, float zo, double tau2) noexcept {
  if (zr > 0.0f && zo > 0.0f) {
    const double dz = static_cast<double>(zr) - static_cast<double>(zo);
    d.depth_ssd += dz * dz;
    d.depth_robust += std::min(dz * dz, tau2);
    ++d.depth_pixels;
  } else if (zr > 0.0f || zo > 0.0f) {
    ++d.depth_missing;
  }
}

bool sizes_fit(const Intrinsics& k, const ViewBuffers& rendered,
               const ObservedImage& observed) noexcept {
  const std::size_t n = k.pixels();
  const bool depth = !observed.depth.empty();
  // Written as !(tau > 0) so that NaN is refused too.
  const bool bad_tau = depth && !(observed.depth_truncation_m > 0.0f);
  return k.valid() && rendered.rgb.size() == 3 * n && rendered.mask.size() == n &&
         observed.rgb.size() == 3 * n && (!depth || observed.depth.size() == n) &&
         (!depth || rendered.depth.size() == n) &&
         (observed.mask.empty() || observed.mask.size() == n) && !bad_tau;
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

double Dissimilarity::ncc() const noexcept {
  if (correlated < 2) {
    return 0.0;
  }
  // Population moments from the sums (the sums are what partial results can add).
  const double n = count(correlated);
  const double mean_r = sum_r / n;
  const double mean_o = sum_o / n;
  const double var_r = sum_rr / n - mean_r * mean_r;
  const double var_o = sum_oo / n - mean_o * mean_o;
  if (var_r < kMinLumaVariance || var_o < kMinLumaVariance) {
    return 0.0;
  }
  const double cov = sum_ro / n - mean_r * mean_o;
  // Rounding in the sums (floats on the GPU) may step just outside.
  return std::clamp(cov / std::sqrt(var_r * var_o), -1.0, 1.0);
}

double Dissimilarity::appearance_term() const noexcept {
  return 1.0 - ncc();
}

double Dissimilarity::silhouette_term() const noexcept {
  const double disagree = count(only_rendered) + count(only_observed);
  return disagree / std::max(1.0, count(covered) + count(only_observed));
}

double Dissimilarity::depth_term(double depth_truncation_m) const noexcept {
  const double tau2 = depth_truncation_m * depth_truncation_m;
  const double n = count(depth_pixels) + count(depth_missing);
  if (n == 0.0 || !(tau2 > 0.0)) {
    return 0.0;
  }
  return (depth_robust + count(depth_missing) * tau2) / (tau2 * n);
}

double Dissimilarity::robust_score(const SimilarityWeights& w,
                                   double depth_truncation_m) const noexcept {
  if (covered == 0) {
    return std::numeric_limits<double>::infinity();
  }
  return w.appearance * appearance_term() + w.silhouette * silhouette_term() +
         w.depth * depth_term(depth_truncation_m);
}

Dissimilarity& Dissimilarity::operator+=(const Dissimilarity& o) noexcept {
  intensity_ssd += o.intensity_ssd;
  depth_ssd += o.depth_ssd;
  pixels += o.pixels;
  depth_pixels += o.depth_pixels;
  depth_missing += o.depth_missing;
  covered += o.covered;
  correlated += o.correlated;
  sum_r += o.sum_r;
  sum_o += o.sum_o;
  sum_rr += o.sum_rr;
  sum_oo += o.sum_oo;
  sum_ro += o.sum_ro;
  only_rendered += o.only_rendered;
  only_observed += o.only_observed;
  depth_robust += o.depth_robust;
  return *this;
}

expected<Dissimilarity, Error> compare_view(const Intrinsics& k, const ViewBuffers& rendered,
                                            const ObservedImage& observed) noexcept {
  if (!sizes_fit(k, rendered, observed)) {
    return unexpected(Error::invalid_argument);
  }
  const std::size_t n = k.pixels();
  const bool depth = !observed.depth.empty();
  const bool has_mask = !observed.mask.empty();
  const double tau = observed.depth_truncation_m;
  const double tau2 = tau * tau;
  Dissimilarity d;
  for (std::size_t i = 0; i < n; ++i) {
    const bool covered = rendered.mask[i] != 0;
    const bool marked = has_mask && observed.mask[i] != 0;
    if (!covered && !marked) {
      continue;
    }
    ++d.pixels;
    const double o = luma(&observed.rgb[3 * i]);
    double e = -o;  // an uncovered rendered pixel is background, luma 0
    if (covered) {
      const double r = luma(&rendered.rgb[3 * i]);
      ++d.covered;
      if (marked || !has_mask) {
        add_moments(d, r, o);
      }
      d.only_rendered += has_mask && !marked ? 1 : 0;
      e = r - o;
    } else {
      ++d.only_observed;
    }
    d.intensity_ssd += e * e;
    if (depth) {
      add_depth(d, covered ? rendered.depth[i] : 0.0f, observed.depth[i], tau2);
    }
  }
  return d;
}

}  // namespace lfr::lf
