#pragma once
// How far a rendered view is from an observed image: the objective that analysis by synthesis
// minimises over candidate poses (paper, section 3). Compared are the pixels the rendered
// object covers, together with those the observed mask marks as object when it has one (so a
// candidate that covers too little pays for what it misses): there the intensities (luma,
// 0..1; an uncovered rendered pixel is background, 0) and, where both images have depth, the
// depths. Sums, not means, so that per-tile or per-candidate partial sums simply add up (the
// GPU reduction does that); score() gives the per-pixel figure to rank by.

#include <cstdint>
#include <span>

#include "lfr/lf/error.hpp"
#include "lfr/lf/geometry/view.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr::lf {

// The camera's image of the scene; every span width * height of the view, or empty.
struct ObservedImage {
  std::span<const std::uint8_t> rgb;   // required: 3 bytes per pixel
  std::span<const float> depth;        // metres, 0 invalid; empty: no depth
  std::span<const std::uint8_t> mask;  // non-zero: object; empty: compare where rendered
};

struct Dissimilarity {
  double intensity_ssd = 0.0;       // sum of squared luma differences
  double depth_ssd = 0.0;           // sum of squared depth differences, m^2
  std::uint64_t pixels = 0;         // pixels compared
  std::uint64_t depth_pixels = 0;   // of those, with depth in both images
  std::uint64_t depth_missing = 0;  // of those, with depth in one image only

  // Mean squared luma difference plus `depth_weight` times the mean squared depth difference
  // (m^-2: 1e4 weighs 1 cm like a luma step of 1), the missing depths at `missing_m`. An
  // empty comparison (nothing rendered, nothing observed) is infinitely far.
  [[nodiscard]] double score(double depth_weight = 1e4, double missing_m = 0.05) const noexcept;
  Dissimilarity& operator+=(const Dissimilarity& o) noexcept;
};

// invalid_argument when a buffer's size is not the view's (rendered rgb and mask are required).
[[nodiscard]] expected<Dissimilarity, Error> compare_view(const Intrinsics& k,
                                                          const ViewBuffers& rendered,
                                                          const ObservedImage& observed) noexcept;

}  // namespace lfr::lf
