#include "coil_sift_eval.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <utility>

#include "lfr/platform/steady_clock.hpp"
#include "lfr/recog/match/descriptor_database.hpp"
#include "lfr/recog/match/model_file.hpp"
#include "lfr/recog/match/pose_clusters.hpp"
#include "lfr/recog/match/two_stage_classifier.hpp"
#include "lfr/recog/prestage/histogram_prestage.hpp"
#include "lfr/recog/sift/sift.hpp"
#include "median.hpp"

namespace lfr::tools {
namespace {

constexpr std::size_t kCapacity = 2000;  // keypoints per image: more than any COIL view has

int yaw_error(int a, int b) {
  const int d = std::abs(a - b) % 360;
  return std::min(d, 360 - d);
}

// One method's tally.
struct Tally {
  std::size_t tested = 0;
  std::size_t correct = 0;
  std::size_t fallbacks = 0;       // no verified hypothesis: the pre-stage's answer was taken
  std::size_t unanswered = 0;      // no verified hypothesis and nothing to fall back on
  std::size_t verified_wrong = 0;  // a verified hypothesis of the wrong class
  std::size_t fallback_wrong = 0;  // the pre-stage's answer, taken and wrong
  std::vector<double> ms;
  std::vector<double> match_ms;
  std::vector<double> yaw_error_deg;  // where the class is right

  [[nodiscard]] nlohmann::ordered_json json() const {
    nlohmann::ordered_json j = {{"accuracy", tested > 0 ? double(correct) / double(tested) : 0.0},
                                {"tested", tested},
                                {"ms_per_image", median(ms)}};
    if (!match_ms.empty()) {
      j["match_ms_per_image"] = median(match_ms);
    }
    if (!yaw_error_deg.empty()) {
      // One spelling for every command; the old keys (yaw_err_deg_*) stay until 0.2.
      j["yaw_error_deg_median"] = median(yaw_error_deg);
      j["yaw_err_deg_median"] = j["yaw_error_deg_median"];
      std::vector<double> sorted = yaw_error_deg;
      std::sort(sorted.begin(), sorted.end());
      j["yaw_error_deg_p90"] = sorted[sorted.size() * 9 / 10];
      j["yaw_err_deg_p90"] = j["yaw_error_deg_p90"];
    }
    j["fallbacks"] = fallbacks;
    j["unanswered"] = unanswered;
    j["verified_wrong"] = verified_wrong;
    j["fallback_wrong"] = fallback_wrong;
    return j;
  }
};

// Non-zero on the object: grey above the black background, dilated so that keypoints whose
// window spans the silhouette stay.
void object_mask(const CoilImage& im, std::uint32_t width, std::uint32_t height,
                 std::vector<std::uint8_t>& out) {
  constexpr double kBackground = 20.0;  // COIL's background is black (grey < 10 or so)
  constexpr int kDilation = 9;
  const cv::Mat grey(static_cast<int>(height), static_cast<int>(width), CV_8UC1,
                     const_cast<std::uint8_t*>(im.grey.data()));
  cv::Mat object;
  cv::threshold(grey, object, kBackground, 255.0, cv::THRESH_BINARY);
  cv::Mat dilated(static_cast<int>(height), static_cast<int>(width), CV_8UC1, out.data());
  cv::dilate(object, dilated, cv::getStructuringElement(cv::MORPH_RECT, {kDilation, kDilation}));
}

// The image squeezed horizontally by t about its centre (area interpolation, so no aliasing),
// on the black background.
void squeeze(const CoilImage& im, std::uint32_t width, std::uint32_t height, float t,
             std::vector<std::uint8_t>& out) {
  const cv::Mat grey(static_cast<int>(height), static_cast<int>(width), CV_8UC1,
                     const_cast<std::uint8_t*>(im.grey.data()));
  cv::Mat result(static_cast<int>(height), static_cast<int>(width), CV_8UC1, out.data());
  result.setTo(0);
  const int narrow = std::max(1, static_cast<int>(std::lround(t * static_cast<float>(width))));
  cv::Mat small;
  cv::resize(grey, small, cv::Size(narrow, static_cast<int>(height)), 0, 0, cv::INTER_AREA);
  small.copyTo(result(
      cv::Rect((static_cast<int>(width) - narrow) / 2, 0, narrow, static_cast<int>(height))));
}

bool is_training_view(const CoilImage& im, std::uint16_t step) {
  return im.angle % step == 0;
}

// What training gives: the SIFT features of every database view, each view's extent, and the
// pre-stage's colour histogram of every training image.
struct TrainingSet {
  std::vector<recog::TrainingFeature> features;
  std::vector<recog::ViewExtent> extents;  // one per database view: images and simulated views
  std::vector<recog::TrainingView> views;  // one per training image
};

// One database view of `im`: `grey` (the image itself, or a simulated view of it) as view
// `view` of its class. A view whose extraction fails still counts, with no features.
void add_database_view(const CoilImage& im, const std::uint8_t* grey, const CoilDataset& data,
                       std::uint16_t view, recog::Sift& sift, TrainingSet& set) {
  set.extents.push_back({im.object, view, float(data.width), float(data.height)});
  const auto stats =
      sift.extract(recog::GreyView<std::uint8_t>{grey, data.width, data.height, data.width});
  if (!stats) {
    return;
  }
  for (std::size_t k = 0; k < stats->keypoints; ++k) {
    recog::TrainingFeature f;
    f.class_id = im.object;
    f.view_id = view;
    f.yaw = im.angle;
    f.keypoint = sift.keypoints()[k];
    f.descriptor = sift.descriptors()[k];
    set.features.push_back(f);
  }
}

// Training: every training view's SIFT features (with the upsampled octave when asked: this
// runs offline) and colour histogram; each --tilts factor adds a squeezed copy of the view to
// the database, numbered as its class's next view.
TrainingSet collect_training(const CoilDataset& data, const CoilSiftSettings& settings) {
  recog::SiftOptions options;
  options.upsample = settings.upsample_training;
  auto sift = recog::Sift::create(data.width, data.height, kCapacity, options).value();
  TrainingSet set;
  std::map<std::uint16_t, std::uint16_t> view_ids;  // per class, the next view id
  std::vector<std::uint8_t> squeezed(std::size_t{data.width} * data.height);
  for (const CoilImage& im : data.images) {
    if (!is_training_view(im, settings.step)) {
      continue;
    }
    set.views.push_back({im.histogram, im.object, im.angle});
    add_database_view(im, im.grey.data(), data, view_ids[im.object]++, sift, set);
    for (const float t : settings.tilts) {
      squeeze(im, data.width, data.height, t, squeezed);
      add_database_view(im, squeezed.data(), data, view_ids[im.object]++, sift, set);
    }
  }
  return set;
}

// --database-out: the training database as a model file, so that it need not be trained
// again. The error, if it cannot be written.
std::optional<std::string> save_database(const recog::DescriptorDatabase& database,
                                         const std::string& path) {
  std::ofstream file(path, std::ios::binary);
  file << recog::serialise_database(database);
  if (!file.flush()) {
    return "cannot write " + path;
  }
  return std::nullopt;
}

// The three methods' tallies over the test views.
struct Tallies {
  Tally prestage;
  Tally sift_all;
  Tally two_stage;
};

// Tests the held-out views one at a time with the three methods: the two-stage classifier
// (whose pre-stage's candidates are also the pre-stage's answer) and, on the same query
// features, SIFT matched against every class. The classifier, the second verifier and the
// match and mask buffers are made here, once, not per image.
class HeldOutViewTester {
 public:
  static expected<HeldOutViewTester, std::string> create(const CoilDataset& data,
                                                         const CoilSiftSettings& settings,
                                                         recog::DescriptorDatabase& database,
                                                         recog::HistogramPrestage& prestage,
                                                         const Clock& clock) {
    auto classifier = recog::TwoStageClassifier::create(classifier_config(data, settings), prestage,
                                                        database, clock);
    if (!classifier) {
      return unexpected("cannot set up the two-stage classifier: " +
                        std::string(message(classifier.error())));
    }
    recog::PoseClusterCapacity capacity;
    capacity.max_matches = kCapacity;
    return HeldOutViewTester(data, settings, database, clock, std::move(*classifier),
                             recog::PoseClusters::create({}, capacity).value());
  }

  // The error, for a view the classifier refuses.
  std::optional<std::string> test(const CoilImage& im) {
    // The mask is an input, like the image: it is made before the clock starts.
    if (settings_.mask) {
      object_mask(im, data_.width, data_.height, mask_);
    }
    const auto result = classifier_.classify(
        im.histogram,
        recog::GreyView<std::uint8_t>{im.grey.data(), data_.width, data_.height, data_.width},
        settings_.mask
            ? recog::GreyView<std::uint8_t>{mask_.data(), data_.width, data_.height, data_.width}
            : recog::GreyView<std::uint8_t>{});
    if (!result) {
      return "cannot classify obj" + std::to_string(im.object) + "__" + std::to_string(im.angle) +
             ": " + std::string(message(result.error()));
    }
    score_prestage(im, *result);
    if (settings_.sift_all) {
      test_sift_all(im, *result);
    }
    score_two_stage(im, *result);
    return std::nullopt;
  }

  [[nodiscard]] const Tallies& tallies() const { return tallies_; }

 private:
  HeldOutViewTester(const CoilDataset& data, const CoilSiftSettings& settings,
                    recog::DescriptorDatabase& database, const Clock& clock,
                    recog::TwoStageClassifier classifier, recog::PoseClusters clusters)
      : data_(data),
        settings_(settings),
        database_(database),
        clock_(clock),
        classifier_(std::move(classifier)),
        clusters_(std::move(clusters)),
        matches_(kCapacity),
        mask_(std::size_t{data.width} * data.height) {}

  // The query's real-time options, the strongest `budget` keypoints kept (0: no budget).
  static recog::TwoStageConfig classifier_config(const CoilDataset& data,
                                                 const CoilSiftSettings& settings) {
    recog::TwoStageConfig config;
    config.max_width = data.width;
    config.max_height = data.height;
    config.candidates = std::max<std::size_t>(settings.candidates, 1);
    config.ratio = settings.ratio;
    config.keypoints = settings.budget > 0 ? std::min(settings.budget, kCapacity) : kCapacity;
    config.sift.upsample = settings.upsample_query;
    config.sift.max_octaves = settings.max_octaves;
    config.vote_margin = settings.vote_margin;
    config.view_spacing_deg = settings.step;
    return config;
  }

  [[nodiscard]] double ms_since(Timestamp t0) const {
    return std::chrono::duration<double, std::milli>(clock_.now() - t0).count();
  }

  // The pre-stage alone (its histogram was taken at load; its time is the median there).
  void score_prestage(const CoilImage& im, const recog::TwoStageResult& r) {
    Tally& pre = tallies_.prestage;
    ++pre.tested;
    pre.ms.push_back(r.ms.prestage + data_.ms_histogram_median);
    if (!r.candidates.empty() && r.candidates[0].class_id == im.object) {
      ++pre.correct;
      pre.yaw_error_deg.push_back(yaw_error(r.candidates[0].yaw, im.angle));
    }
  }

  // The classifier's query features matched against every class and verified, with nothing
  // to fall back on; its time includes the query's SIFT.
  void test_sift_all(const CoilImage& im, const recog::TwoStageResult& r) {
    const Timestamp t0 = clock_.now();
    const std::size_t matched =
        database_.match(classifier_.query_descriptors(), {}, settings_.ratio, matches_);
    const double match_ms = ms_since(t0);
    const auto found = clusters_.verify(classifier_.query_keypoints(),
                                        std::span(matches_).first(matched), database_, hypotheses_);
    const double ms = r.ms.sift + ms_since(t0);
    Tally& t = tallies_.sift_all;
    ++t.tested;
    t.ms.push_back(ms);
    t.match_ms.push_back(match_ms);
    const std::size_t verified = found ? *found : 0;
    if (verified == 0) {
      ++t.unanswered;
    } else if (hypotheses_[0].class_id == im.object) {
      ++t.correct;
      t.yaw_error_deg.push_back(yaw_error(
          recog::estimated_yaw(std::span(hypotheses_).first(verified), database_, settings_.step),
          im.angle));
    } else {
      ++t.verified_wrong;
    }
  }

  // The classifier's answer; its time includes the pre-stage's (the histogram's median too).
  void score_two_stage(const CoilImage& im, const recog::TwoStageResult& r) {
    Tally& t = tallies_.two_stage;
    ++t.tested;
    t.ms.push_back(r.ms.total + data_.ms_histogram_median);
    t.match_ms.push_back(r.ms.match);
    const bool right = r.class_id == im.object;
    switch (r.decision) {
      case recog::TwoStageDecision::verified:
        t.correct += right ? 1U : 0U;
        t.verified_wrong += right ? 0U : 1U;
        break;
      case recog::TwoStageDecision::fallback:
        ++t.fallbacks;
        t.correct += right ? 1U : 0U;
        t.fallback_wrong += right ? 0U : 1U;
        break;
      case recog::TwoStageDecision::none:
        ++t.unanswered;
        return;
    }
    if (right) {
      t.yaw_error_deg.push_back(yaw_error(r.yaw, im.angle));
    }
  }

  const CoilDataset& data_;
  const CoilSiftSettings& settings_;
  recog::DescriptorDatabase& database_;
  const Clock& clock_;
  recog::TwoStageClassifier classifier_;
  recog::PoseClusters clusters_;  // sift_all's
  std::vector<recog::Match> matches_;
  std::array<recog::PoseHypothesis, recog::kMaxTwoStageHypotheses> hypotheses_{};
  std::vector<std::uint8_t> mask_;
  Tallies tallies_;
};

// Every view that is not a training view, through the three methods; `progress` follows them.
expected<Tallies, std::string> test_held_out_views(
    const CoilDataset& data, const CoilSiftSettings& settings, recog::DescriptorDatabase& database,
    recog::HistogramPrestage& prestage,
    const std::function<void(std::size_t, std::size_t)>& progress) {
  const SteadyClock clock;
  auto tester = HeldOutViewTester::create(data, settings, database, prestage, clock);
  if (!tester) {
    return unexpected(std::move(tester.error()));
  }
  std::size_t tests = 0;
  for (const CoilImage& im : data.images) {
    tests += is_training_view(im, settings.step) ? 0U : 1U;
  }
  std::size_t done = 0;
  for (const CoilImage& im : data.images) {
    if (is_training_view(im, settings.step)) {
      continue;
    }
    if (auto error = tester->test(im)) {
      return unexpected(std::move(*error));
    }
    if (progress) {
      progress(++done, tests);
    }
  }
  return tester->tallies();
}

// The JSON that evaluate_coil_sift() promises: the settings, the database's size, then each
// method's tally.
nlohmann::ordered_json summary(const CoilDataset& data, const CoilSiftSettings& settings,
                               const TrainingSet& training,
                               const recog::DescriptorDatabase& database, const Tallies& tallies) {
  nlohmann::ordered_json out = {{"config", "every" + std::to_string(settings.step)},
                                {"protocol", "heldout"},
                                {"objects", data.objects.size()},
                                {"training_views", training.views.size()},
                                {"database_views", training.extents.size()},
                                {"database_entries", database.size()},
                                {"candidates", settings.candidates},
                                {"upsample_training", settings.upsample_training},
                                {"upsample_query", settings.upsample_query},
                                {"budget", settings.budget},
                                {"max_octaves", settings.max_octaves},
                                {"mask", settings.mask},
                                {"tilts", settings.tilts},
                                {"prestage", tallies.prestage.json()}};
  if (settings.sift_all) {
    out["sift_all"] = tallies.sift_all.json();
  }
  out["two_stage"] = tallies.two_stage.json();
  return out;
}

}  // namespace

expected<nlohmann::ordered_json, std::string> evaluate_coil_sift(
    const CoilDataset& data, const CoilSiftSettings& settings,
    const std::function<void(std::size_t, std::size_t)>& progress) {
  const TrainingSet training = collect_training(data, settings);
  auto database = recog::DescriptorDatabase::build(training.features, training.extents).value();
  if (!settings.database_out.empty()) {
    if (auto error = save_database(database, settings.database_out)) {
      return unexpected(std::move(*error));
    }
  }
  auto prestage = recog::HistogramPrestage::train(training.views).value();
  const auto tallies = test_held_out_views(data, settings, database, prestage, progress);
  if (!tallies) {
    return unexpected(tallies.error());
  }
  return summary(data, settings, training, database, *tallies);
}

}  // namespace lfr::tools
