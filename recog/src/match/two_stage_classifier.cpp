#include "lfr/recog/match/two_stage_classifier.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <utility>

namespace lfr::recog {

LFR_DEFINE_NAMED_ENUM(TwoStageDecision, LFR_RECOG_TWO_STAGE_DECISIONS)

namespace {

// OpenCV 4's cvtColor(RGB2GRAY) for 8 bits, to the last bit (so that images converted there,
// offline, match): BT.601 weights in 15-bit fixed point, rounded.
constexpr std::uint32_t kRedWeight = 9798;
constexpr std::uint32_t kGreenWeight = 19235;
constexpr std::uint32_t kBlueWeight = 3735;
constexpr std::uint32_t kWeightShift = 15;

int yaw_distance(int a, int b) noexcept {
  const int d = std::abs(a - b) % 360;
  return std::min(d, 360 - d);
}

// expected's accessors reach the value through std::get, whose bad_variant_access can only
// come from the alternative that is not held. These are called after checking which one is,
// so the handlers never run: they are there for clang-tidy's exception analysis, which does
// not see that (nor that a noexcept callee cannot let an exception out).
template <class T>
const T& held_value(const expected<T, Error>& e) noexcept {
  try {
    return *e;
  } catch (...) {
    std::terminate();
  }
}
template <class T>
Error held_error(const expected<T, Error>& e) noexcept {
  try {
    return e.error();
  } catch (...) {
    std::terminate();
  }
}

bool valid_mask(GreyView<std::uint8_t> mask, std::uint32_t width, std::uint32_t height) noexcept {
  return mask.data == nullptr ||
         (mask.width == width && mask.height == height && mask.stride >= mask.width);
}

}  // namespace

// A query between two training views shares features with both; the nearer one verifies
// more of them, so the share of inliers places the query between the two.
std::uint16_t estimated_yaw(std::span<const PoseHypothesis> found,
                            const DescriptorDatabase& database,
                            std::uint16_t view_spacing_deg) noexcept {
  const PoseHypothesis& best = found[0];
  const int yaw = database.view_yaw(best.view);
  if (view_spacing_deg == 0) {
    return static_cast<std::uint16_t>(yaw);
  }
  for (std::size_t i = 1; i < found.size(); ++i) {
    const PoseHypothesis& h = found[i];
    const int other = database.view_yaw(h.view);
    if (h.class_id != best.class_id || yaw_distance(yaw, other) != view_spacing_deg) {
      continue;
    }
    const double share = double(h.inliers) / double(h.inliers + best.inliers);
    const int towards = ((other - yaw + 540) % 360) - 180;  // signed, +-spacing
    return static_cast<std::uint16_t>((yaw + static_cast<int>(std::lround(share * towards)) + 360) %
                                      360);
  }
  return static_cast<std::uint16_t>(yaw);
}

expected<TwoStageClassifier, Error> TwoStageClassifier::create(const TwoStageConfig& config,
                                                               HistogramPrestage& prestage,
                                                               DescriptorDatabase& database,
                                                               const Clock& clock) {
  if (config.max_width < 1 || config.max_height < 1 || config.candidates < 1 ||
      config.candidates > kMaxFallbackCandidates || !(config.ratio > 0.0f) ||
      !(config.ratio <= 1.0f) || config.keypoints < 1 || config.max_clusters < 1 ||
      config.view_spacing_deg > 180) {
    return unexpected(Error::invalid_input);
  }
  auto sift = Sift::create(config.max_width, config.max_height, config.keypoints, config.sift);
  if (!sift) {
    return unexpected(sift.error());
  }
  PoseClusterCapacity capacity;
  capacity.max_matches = config.keypoints;
  capacity.max_clusters = config.max_clusters;
  auto clusters = PoseClusters::create(config.clusters, capacity);
  if (!clusters) {
    return unexpected(clusters.error());
  }
  return TwoStageClassifier(config, prestage, database, clock, std::move(*sift),
                            std::move(*clusters));
}

TwoStageClassifier::TwoStageClassifier(const TwoStageConfig& config, HistogramPrestage& prestage,
                                       DescriptorDatabase& database, const Clock& clock, Sift sift,
                                       PoseClusters clusters)
    : config_(config),
      prestage_(&prestage),
      database_(&database),
      clock_(&clock),
      sift_(std::move(sift)),
      clusters_(std::move(clusters)),
      grey_(std::size_t{config.max_width} * config.max_height),
      candidates_(config.candidates),
      classes_(config.candidates),
      windows_(config.candidates),
      matches_(config.keypoints) {}

double TwoStageClassifier::ms_since(Timestamp t0) const noexcept {
  return std::chrono::duration<double, std::milli>(clock_->now() - t0).count();
}

expected<TwoStageResult, Error> TwoStageClassifier::classify(RgbView image,
                                                             GreyView<std::uint8_t> mask) noexcept {
  if (image.data == nullptr || image.width < 1 || image.height < 1 ||
      image.width > config_.max_width || image.height > config_.max_height ||
      image.stride < std::size_t{3} * image.width || !valid_mask(mask, image.width, image.height)) {
    return unexpected(Error::invalid_input);
  }
  const Timestamp t0 = clock_->now();
  auto histogram = ColourHistogram::compute(image.data, image.width, image.height, image.stride);
  if (!histogram) {
    return unexpected(held_error(histogram));
  }
  histogram_ = held_value(histogram);
  TwoStageTimes ms;
  ms.histogram = ms_since(t0);
  // The grey copy is SIFT's input, not a stage of its own: its time counts as SIFT's.
  const Timestamp t_grey = clock_->now();
  for (std::uint32_t y = 0; y < image.height; ++y) {
    const std::uint8_t* row = image.data + (y * image.stride);
    std::uint8_t* out = grey_.data() + (std::size_t{y} * image.width);
    for (std::uint32_t x = 0; x < image.width; ++x) {
      const std::uint8_t* p = row + (std::size_t{3} * x);
      const std::uint32_t sum = (kRedWeight * p[0]) + (kGreenWeight * p[1]) + (kBlueWeight * p[2]) +
                                (1U << (kWeightShift - 1));
      out[x] = static_cast<std::uint8_t>(sum >> kWeightShift);
    }
  }
  ms.sift = ms_since(t_grey);
  return run(histogram_,
             GreyView<std::uint8_t>{grey_.data(), image.width, image.height, image.width}, mask,
             ms);
}

expected<TwoStageResult, Error> TwoStageClassifier::classify(const ColourHistogram& histogram,
                                                             GreyView<std::uint8_t> grey,
                                                             GreyView<std::uint8_t> mask) noexcept {
  if (grey.data == nullptr || grey.width < 1 || grey.height < 1 || grey.width > config_.max_width ||
      grey.height > config_.max_height || grey.stride < grey.width ||
      !valid_mask(mask, grey.width, grey.height)) {
    return unexpected(Error::invalid_input);
  }
  return run(histogram, grey, mask, TwoStageTimes{});
}

expected<TwoStageResult, Error> TwoStageClassifier::run(const ColourHistogram& histogram,
                                                        GreyView<std::uint8_t> grey,
                                                        GreyView<std::uint8_t> mask,
                                                        const TwoStageTimes& before) noexcept {
  TwoStageResult r;
  r.ms = before;
  keypoints_ = 0;
  matched_ = 0;

  const Timestamp t_pre = clock_->now();
  const std::size_t n = prestage_->classify(histogram, candidates_);
  r.ms.prestage = ms_since(t_pre);
  r.candidates = std::span<const Candidate>(candidates_).first(n);

  const Timestamp t_sift = clock_->now();
  const auto stats = sift_.extract(grey, mask);
  r.ms.sift += ms_since(t_sift);
  if (!stats) {
    return unexpected(held_error(stats));
  }
  keypoints_ = held_value(stats).keypoints;
  r.keypoints = keypoints_;

  if (n > 0) {
    // Matching trimmed to the candidates (and, when asked, to their coarse yaws).
    const Timestamp t_match = clock_->now();
    if (config_.yaw_window_deg < 180) {
      for (std::size_t i = 0; i < n; ++i) {
        windows_[i] = {candidates_[i].class_id, candidates_[i].yaw, config_.yaw_window_deg};
      }
      matched_ = database_->match_within(query_descriptors(), std::span(windows_).first(n),
                                         config_.ratio, matches_);
    } else {
      for (std::size_t i = 0; i < n; ++i) {
        classes_[i] = candidates_[i].class_id;
      }
      matched_ = database_->match(query_descriptors(), std::span(classes_).first(n), config_.ratio,
                                  matches_);
    }
    r.ms.match = ms_since(t_match);
    r.matches = matched_;

    const Timestamp t_verify = clock_->now();
    const auto found = clusters_.verify(query_keypoints(), matches(), *database_, hypotheses_);
    const std::size_t verified = found ? held_value(found) : 0;
    r.hypotheses = std::span<const PoseHypothesis>(hypotheses_).first(verified);
    if (verified > 0) {
      r.decision = TwoStageDecision::verified;
      r.class_id = hypotheses_[0].class_id;
      r.yaw = estimated_yaw(r.hypotheses, *database_, config_.view_spacing_deg);
    } else {
      const Candidate& c =
          candidates_[choose_by_votes(r.candidates, matches(), *database_, config_.vote_margin)];
      r.decision = TwoStageDecision::fallback;
      r.class_id = c.class_id;
      r.yaw = c.yaw;
    }
    r.ms.verify = ms_since(t_verify);
  }
  r.ms.total = r.ms.histogram + r.ms.prestage + r.ms.sift + r.ms.match + r.ms.verify;
  return r;
}

}  // namespace lfr::recog
