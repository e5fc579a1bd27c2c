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

#include "lfr/recog/match/descriptor_database.hpp"
#include "lfr/recog/match/model_file.hpp"
#include "lfr/recog/match/pose_clusters.hpp"
#include "lfr/recog/match/vote_fallback.hpp"
#include "lfr/recog/prestage/histogram_prestage.hpp"
#include "lfr/recog/sift/sift.hpp"
#include "median.hpp"

namespace lfr::tools {
namespace {

constexpr std::size_t kCapacity = 2000;  // keypoints per image: more than any COIL view has
constexpr std::size_t kHypotheses = 16;

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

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

// The pose of the best hypothesis: its view's yaw, moved towards the neighbouring training
// view of the same class in proportion to the inliers that view verified (a test view between
// two training views shares features with both; the nearer one verifies more).
int estimated_yaw(std::span<const recog::PoseHypothesis> found, const recog::DescriptorDatabase& db,
                  std::uint16_t step) {
  const recog::PoseHypothesis& best = found[0];
  const int yaw = db.view_yaw(best.view);
  for (std::size_t i = 1; i < found.size(); ++i) {
    const recog::PoseHypothesis& h = found[i];
    const int other = db.view_yaw(h.view);
    if (h.class_id != best.class_id || yaw_error(yaw, other) != step) {
      continue;
    }
    const double share = double(h.inliers) / double(h.inliers + best.inliers);
    const int towards = ((other - yaw + 540) % 360) - 180;  // signed, +-step
    return (yaw + static_cast<int>(std::lround(share * towards)) + 360) % 360;
  }
  return yaw;
}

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

// The pre-stage's answer for one test view: its first `n` candidates (in the tester's buffer)
// and its time.
struct PrestageAnswer {
  std::size_t n = 0;
  double ms = 0.0;
};

// The query's SIFT features (views into the query extractor's buffers) and their time.
struct QueryFeatures {
  std::span<const recog::Keypoint> keypoints;
  std::span<const recog::Descriptor> descriptors;
  double ms = 0.0;
};

// Tests the held-out views one at a time with the three methods. The extractor, the
// verifier and the match, candidate and mask buffers are made here, once, not per image.
class HeldOutViewTester {
 public:
  HeldOutViewTester(const CoilDataset& data, const CoilSiftSettings& settings,
                    recog::DescriptorDatabase& database, recog::HistogramPrestage& prestage)
      : data_(data),
        settings_(settings),
        database_(database),
        prestage_(prestage),
        sift_(query_sift(data, settings)),
        clusters_(pose_clusters()),
        matches_(kCapacity),
        top_(std::max<std::size_t>(settings.candidates, 1)),
        mask_(std::size_t{data.width} * data.height) {}

  void test(const CoilImage& im) {
    const PrestageAnswer pre = test_prestage(im);
    // The query's SIFT, shared by both SIFT methods.
    const QueryFeatures query = extract_query(im);
    if (settings_.sift_all) {
      test_sift_all(im, query);
    }
    test_two_stage(im, pre, query);
  }

  [[nodiscard]] const Tallies& tallies() const { return tallies_; }

 private:
  // The query's extractor: the real-time options, and the strongest `budget` keypoints kept
  // (0: no budget).
  static recog::Sift query_sift(const CoilDataset& data, const CoilSiftSettings& settings) {
    recog::SiftOptions options;
    options.upsample = settings.upsample_query;
    options.max_octaves = settings.max_octaves;
    const std::size_t budget =
        settings.budget > 0 ? std::min(settings.budget, kCapacity) : kCapacity;
    return recog::Sift::create(data.width, data.height, budget, options).value();
  }

  static recog::PoseClusters pose_clusters() {
    recog::PoseClusterCapacity capacity;
    capacity.max_matches = kCapacity;
    return recog::PoseClusters::create({}, capacity).value();
  }

  // The pre-stage alone (its histogram was taken at load; its time is the median there).
  PrestageAnswer test_prestage(const CoilImage& im) {
    const auto t_pre = Clock::now();
    const std::size_t n = prestage_.classify(im.histogram, top_);
    const double pre_ms = ms_since(t_pre) + data_.ms_histogram_median;
    Tally& pre = tallies_.prestage;
    ++pre.tested;
    pre.ms.push_back(pre_ms);
    if (n > 0 && top_[0].class_id == im.object) {
      ++pre.correct;
      pre.yaw_error_deg.push_back(yaw_error(top_[0].yaw, im.angle));
    }
    return {n, pre_ms};
  }

  // The mask is an input, like the image: it is made before the clock starts.
  QueryFeatures extract_query(const CoilImage& im) {
    if (settings_.mask) {
      object_mask(im, data_.width, data_.height, mask_);
    }
    const auto t_sift = Clock::now();
    const auto stats = sift_.extract(
        recog::GreyView<std::uint8_t>{im.grey.data(), data_.width, data_.height, data_.width},
        settings_.mask
            ? recog::GreyView<std::uint8_t>{mask_.data(), data_.width, data_.height, data_.width}
            : recog::GreyView<std::uint8_t>{});
    const double sift_ms = ms_since(t_sift);
    const std::size_t kept = stats ? stats->keypoints : 0;
    return {sift_.keypoints().first(kept), sift_.descriptors().first(kept), sift_ms};
  }

  // Ratio-test matches against the searched classes (empty: all), then verification; the
  // verified hypotheses' count. The matches stay in matches_ (their count in matched_) for
  // the vote fallback.
  std::size_t verified(const QueryFeatures& query, std::span<const std::uint16_t> searched,
                       double& match_ms) {
    const auto t0 = Clock::now();
    matched_ = database_.match(query.descriptors, searched, settings_.ratio, matches_);
    match_ms = ms_since(t0);
    const auto found = clusters_.verify(query.keypoints, std::span(matches_).first(matched_),
                                        database_, hypotheses_);
    return found ? *found : std::size_t{0};
  }

  // SIFT over every class, with nothing to fall back on.
  void test_sift_all(const CoilImage& im, const QueryFeatures& query) {
    const auto t0 = Clock::now();
    double match_ms = 0.0;
    const std::size_t found = verified(query, {}, match_ms);
    score(tallies_.sift_all, im, found, std::nullopt, query.ms + ms_since(t0), match_ms);
  }

  // SIFT trimmed to the pre-stage's candidates; its time includes the pre-stage's.
  void test_two_stage(const CoilImage& im, const PrestageAnswer& pre, const QueryFeatures& query) {
    const auto t0 = Clock::now();
    classes_.clear();
    for (std::size_t i = 0; i < pre.n; ++i) {
      classes_.push_back(top_[i].class_id);
    }
    double match_ms = 0.0;
    const std::size_t found = verified(query, classes_, match_ms);
    // Nothing verified: the candidate with clearly more ratio-test matches than the
    // pre-stage's first, else the pre-stage's first.
    std::optional<recog::Candidate> fallback;
    if (pre.n > 0) {
      fallback = top_[recog::choose_by_votes(std::span(top_).first(pre.n),
                                             std::span(matches_).first(matched_), database_,
                                             settings_.vote_margin)];
    }
    score(tallies_.two_stage, im, found, fallback, pre.ms + query.ms + ms_since(t0), match_ms);
  }

  // One method's answer for `im`: the best verified hypothesis, else the fallback, else none.
  void score(Tally& t, const CoilImage& im, std::size_t found,
             std::optional<recog::Candidate> fallback, double ms, double match_ms) {
    ++t.tested;
    t.ms.push_back(ms);
    t.match_ms.push_back(match_ms);
    if (found > 0) {
      if (hypotheses_[0].class_id == im.object) {
        ++t.correct;
        t.yaw_error_deg.push_back(
            yaw_error(estimated_yaw(std::span(hypotheses_).first(found), database_, settings_.step),
                      im.angle));
      } else {
        ++t.verified_wrong;
      }
    } else if (fallback) {
      ++t.fallbacks;
      if (fallback->class_id == im.object) {
        ++t.correct;
        t.yaw_error_deg.push_back(yaw_error(fallback->yaw, im.angle));
      } else {
        ++t.fallback_wrong;
      }
    } else {
      ++t.unanswered;
    }
  }

  const CoilDataset& data_;
  const CoilSiftSettings& settings_;
  recog::DescriptorDatabase& database_;
  recog::HistogramPrestage& prestage_;
  recog::Sift sift_;
  recog::PoseClusters clusters_;
  std::vector<recog::Match> matches_;
  std::size_t matched_ = 0;  // of matches_, from the last verified()
  std::array<recog::PoseHypothesis, kHypotheses> hypotheses_{};
  std::vector<recog::Candidate> top_;
  std::vector<std::uint16_t> classes_;
  std::vector<std::uint8_t> mask_;
  Tallies tallies_;
};

// Every view that is not a training view, through the three methods; `progress` follows them.
Tallies test_held_out_views(const CoilDataset& data, const CoilSiftSettings& settings,
                            recog::DescriptorDatabase& database, recog::HistogramPrestage& prestage,
                            const std::function<void(std::size_t, std::size_t)>& progress) {
  HeldOutViewTester tester(data, settings, database, prestage);
  std::size_t tests = 0;
  for (const CoilImage& im : data.images) {
    tests += is_training_view(im, settings.step) ? 0U : 1U;
  }
  std::size_t done = 0;
  for (const CoilImage& im : data.images) {
    if (is_training_view(im, settings.step)) {
      continue;
    }
    tester.test(im);
    if (progress) {
      progress(++done, tests);
    }
  }
  return tester.tallies();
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
  const Tallies tallies = test_held_out_views(data, settings, database, prestage, progress);
  return summary(data, settings, training, database, tallies);
}

}  // namespace lfr::tools
