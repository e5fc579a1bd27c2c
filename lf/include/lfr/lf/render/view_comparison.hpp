#pragma once
// How far a rendered view is from an observed image: the objective that analysis by synthesis
// minimises over candidate poses (paper, section 3). Compared are the pixels the rendered
// object covers, together with those the observed mask marks as object when it has one (so a
// candidate that covers too little pays for what it misses): there the intensities (luma,
// 0..1; an uncovered rendered pixel is background, 0) and, where both images have depth, the
// depths. Sums, not means, so that per-tile or per-candidate partial sums simply add up (the
// GPU reduction does that); score() gives the per-pixel figure to rank by.
//
// score() is plain SSD, and real cameras break it: a lighting change shifts every luma, an
// occluder in front of the object costs its squared depth offset per pixel, clutter beside the
// object costs wherever a candidate strays onto it. robust_score() ranks by terms built to
// survive those (each bounded to a fixed range, so no one effect can swamp the others):
//   appearance  1 - NCC of the luma over the pixels the candidate covers (and the observed
//               mask marks, where there is one): unchanged by a gain and an offset of the
//               observed intensities (lighting, exposure, white level);
//   silhouette  1 - IoU of the rendered and the observed masks: an occluder or a wrong pose
//               costs the fraction of the union that disagrees, never more than 1;
//   depth       the truncated squared depth difference, min(dz^2, tau^2) / tau^2 per pixel,
//               missing depth at tau: an occluder nearer than the object, a reflective spot
//               or a stray depth value costs at most one tau^2 each, not its squared metres.
// Clutter never counts: only pixels the rendering covers or the observed mask marks are
// looked at, so anything outside both is invisible to every term.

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
  // The depth error beyond which a pixel counts as an outlier (occluder, clutter, sensor
  // artefact) and costs no more: depth_robust sums min(dz^2, tau^2). Must be positive.
  float depth_truncation_m = 0.02f;
};

// How much each of robust_score()'s terms weighs; each term lies in [0, 1] (appearance in
// [0, 2]), so equal weights already balance them.
struct SimilarityWeights {
  double appearance = 1.0;
  double silhouette = 1.0;
  double depth = 1.0;
};

struct Dissimilarity {
  double intensity_ssd = 0.0;       // sum of squared luma differences
  double depth_ssd = 0.0;           // sum of squared depth differences, m^2
  std::uint64_t pixels = 0;         // pixels compared
  std::uint64_t depth_pixels = 0;   // of those, with depth in both images
  std::uint64_t depth_missing = 0;  // of those, with depth in one image only
  // For robust_score(); luma moments over covered pixels only (where a rendered luma exists:
  // NCC of background zeros against the observed image would measure the mask), and of
  // those only the `correlated` ones.
  std::uint64_t covered = 0;  // pixels the rendered object covers
  // Of those, the ones in the luma moments: all of them without an observed mask, else those
  // the mask marks too (where the candidate strays off the object, the silhouette term has
  // already paid, and correlating the object's colours with the background besides would
  // charge a candidate larger than the object far more than one smaller by as much: every
  // pose off by a little would then rather shrink, and without depth go too far away).
  std::uint64_t correlated = 0;
  double sum_r = 0.0;               // rendered luma
  double sum_o = 0.0;               // observed luma
  double sum_rr = 0.0;              // rendered luma squared
  double sum_oo = 0.0;              // observed luma squared
  double sum_ro = 0.0;              // rendered times observed luma
  std::uint64_t only_rendered = 0;  // covered, observed mask 0 (0 without an observed mask)
  std::uint64_t only_observed = 0;  // observed mask set, not covered
  double depth_robust = 0.0;        // sum of min(dz^2, tau^2) where both have depth, m^2

  // Mean squared luma difference plus `depth_weight` times the mean squared depth difference
  // (m^-2: 1e4 weighs 1 cm like a luma step of 1), the missing depths at `missing_m`. An
  // empty comparison (nothing rendered, nothing observed) is infinitely far.
  [[nodiscard]] double score(double depth_weight = 1e4, double missing_m = 0.05) const noexcept;

  // The weighted sum of the terms below (see the top of this file for what each survives);
  // +infinity when the candidate covers nothing. `depth_truncation_m` should be the tau the
  // sums were taken with (ObservedImage::depth_truncation_m).
  [[nodiscard]] double robust_score(const SimilarityWeights& w = {},
                                    double depth_truncation_m = 0.02) const noexcept;
  // Normalised cross-correlation of rendered and observed luma over the correlated pixels, in
  // [-1, 1]; 0 when fewer than 2 pixels are correlated or either side is flat (variance below
  // 1e-8: a correlation with a constant means nothing).
  [[nodiscard]] double ncc() const noexcept;
  // 1 - ncc(), in [0, 2].
  [[nodiscard]] double appearance_term() const noexcept;
  // 1 - IoU of the two masks, in [0, 1]; 0 without an observed mask.
  [[nodiscard]] double silhouette_term() const noexcept;
  // Mean truncated squared depth difference over the pixels with depth in either image, in
  // units of tau^2 (so in [0, 1]), a missing depth costing tau^2; 0 without depth.
  [[nodiscard]] double depth_term(double depth_truncation_m = 0.02) const noexcept;
  Dissimilarity& operator+=(const Dissimilarity& o) noexcept;
};

// invalid_argument when a buffer's size is not the view's (rendered rgb and mask are required)
// or, with observed depth, when depth_truncation_m is not positive. Allocates nothing.
[[nodiscard]] expected<Dissimilarity, Error> compare_view(const Intrinsics& k,
                                                          const ViewBuffers& rendered,
                                                          const ObservedImage& observed) noexcept;

}  // namespace lfr::lf
