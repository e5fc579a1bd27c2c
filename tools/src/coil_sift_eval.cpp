#include "coil_sift_eval.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <opencv2/imgproc.hpp>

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

}  // namespace

expected<nlohmann::ordered_json, std::string> evaluate_coil_sift(
    const CoilDataset& data, const CoilSiftSettings& settings,
    const std::function<void(std::size_t, std::size_t)>& progress) {
  const auto trained = [&](std::uint16_t angle) { return angle % settings.step == 0; };
  recog::SiftOptions training_options;
  training_options.upsample = settings.upsample_training;
  recog::SiftOptions query_options;
  query_options.upsample = settings.upsample_query;
  query_options.max_octaves = settings.max_octaves;
  auto train_sift =
      recog::Sift::create(data.width, data.height, kCapacity, training_options).value();
  // The query's keypoint budget: the strongest `budget` are kept (0: no budget).
  const std::size_t budget = settings.budget > 0 ? std::min(settings.budget, kCapacity) : kCapacity;
  auto sift = recog::Sift::create(data.width, data.height, budget, query_options).value();

  // Training: every training view's SIFT features and colour histogram.
  std::vector<recog::TrainingFeature> features;
  std::vector<recog::ViewExtent> extents;
  std::vector<recog::TrainingView> views;
  std::map<std::uint16_t, std::uint16_t> view_ids;  // per class, the next view id
  std::vector<std::uint8_t> squeezed(std::size_t{data.width} * data.height);
  const auto add_view = [&](const CoilImage& im, const std::uint8_t* grey) {
    const std::uint16_t view = view_ids[im.object]++;
    extents.push_back({im.object, view, float(data.width), float(data.height)});
    const auto stats = train_sift.extract(
        recog::GreyView<std::uint8_t>{grey, data.width, data.height, data.width});
    if (!stats) {
      return;
    }
    for (std::size_t k = 0; k < stats->keypoints; ++k) {
      recog::TrainingFeature f;
      f.class_id = im.object;
      f.view_id = view;
      f.yaw = im.angle;
      f.keypoint = train_sift.keypoints()[k];
      f.descriptor = train_sift.descriptors()[k];
      features.push_back(f);
    }
  };
  for (const CoilImage& im : data.images) {
    if (!trained(im.angle)) {
      continue;
    }
    views.push_back({im.histogram, im.object, im.angle});
    add_view(im, im.grey.data());
    for (const float t : settings.tilts) {
      squeeze(im, data.width, data.height, t, squeezed);
      add_view(im, squeezed.data());
    }
  }
  auto database = recog::DescriptorDatabase::build(features, extents).value();
  if (!settings.database_out.empty()) {
    std::ofstream file(settings.database_out, std::ios::binary);
    file << recog::serialise_database(database);
    if (!file.flush()) {
      return unexpected("cannot write " + settings.database_out);
    }
  }
  auto prestage = recog::HistogramPrestage::train(views).value();
  recog::PoseClusterCapacity capacity;
  capacity.max_matches = kCapacity;
  auto clusters = recog::PoseClusters::create({}, capacity).value();

  Tally pre;
  Tally all;
  Tally two;
  std::vector<recog::Match> matches(kCapacity);
  std::array<recog::PoseHypothesis, kHypotheses> hypotheses{};
  std::vector<recog::Candidate> top(std::max<std::size_t>(settings.candidates, 1));
  std::vector<std::uint16_t> classes;
  std::vector<std::uint8_t> mask(std::size_t{data.width} * data.height);
  std::size_t tests = 0;
  for (const CoilImage& im : data.images) {
    tests += trained(im.angle) ? 0U : 1U;
  }
  std::size_t done = 0;
  for (const CoilImage& im : data.images) {
    if (trained(im.angle)) {
      continue;
    }
    // The pre-stage alone (its histogram was taken at load; its time is the median there).
    const auto t_pre = Clock::now();
    const std::size_t n = prestage.classify(im.histogram, top);
    const double pre_ms = ms_since(t_pre) + data.ms_histogram_median;
    ++pre.tested;
    pre.ms.push_back(pre_ms);
    if (n > 0 && top[0].class_id == im.object) {
      ++pre.correct;
      pre.yaw_error_deg.push_back(yaw_error(top[0].yaw, im.angle));
    }
    // The query's SIFT, shared by both SIFT methods; the mask is an input, like the image.
    if (settings.mask) {
      object_mask(im, data.width, data.height, mask);
    }
    const auto t_sift = Clock::now();
    const auto stats = sift.extract(
        recog::GreyView<std::uint8_t>{im.grey.data(), data.width, data.height, data.width},
        settings.mask
            ? recog::GreyView<std::uint8_t>{mask.data(), data.width, data.height, data.width}
            : recog::GreyView<std::uint8_t>{});
    const double sift_ms = ms_since(t_sift);
    const std::size_t kept = stats ? stats->keypoints : 0;
    const std::span<const recog::Keypoint> keypoints = sift.keypoints().first(kept);
    const std::span<const recog::Descriptor> descriptors = sift.descriptors().first(kept);
    std::size_t m = 0;
    const auto verified = [&](std::span<const std::uint16_t> searched, double& match_ms) {
      const auto t0 = Clock::now();
      m = database.match(descriptors, searched, settings.ratio, matches);
      match_ms = ms_since(t0);
      const auto found =
          clusters.verify(keypoints, std::span(matches).first(m), database, hypotheses);
      return found ? *found : std::size_t{0};
    };
    const auto score = [&](Tally& t, std::size_t found, std::optional<recog::Candidate> fallback,
                           double ms, double match_ms) {
      ++t.tested;
      t.ms.push_back(ms);
      t.match_ms.push_back(match_ms);
      if (found > 0) {
        if (hypotheses[0].class_id == im.object) {
          ++t.correct;
          t.yaw_error_deg.push_back(
              yaw_error(estimated_yaw(std::span(hypotheses).first(found), database, settings.step),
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
    };
    if (settings.sift_all) {
      const auto t0 = Clock::now();
      double match_ms = 0.0;
      const std::size_t found = verified({}, match_ms);
      score(all, found, std::nullopt, sift_ms + ms_since(t0), match_ms);
    }
    {
      const auto t0 = Clock::now();
      classes.clear();
      for (std::size_t i = 0; i < n; ++i) {
        classes.push_back(top[i].class_id);
      }
      double match_ms = 0.0;
      const std::size_t found = verified(classes, match_ms);
      // Nothing verified: the candidate with clearly more ratio-test matches than the
      // pre-stage's first, else the pre-stage's first.
      std::optional<recog::Candidate> fallback;
      if (n > 0) {
        fallback = top[recog::choose_by_votes(std::span(top).first(n), std::span(matches).first(m),
                                              database, settings.vote_margin)];
      }
      score(two, found, fallback, pre_ms + sift_ms + ms_since(t0), match_ms);
    }
    if (progress) {
      progress(++done, tests);
    }
  }
  nlohmann::ordered_json out = {{"config", "every" + std::to_string(settings.step)},
                                {"protocol", "heldout"},
                                {"objects", data.objects.size()},
                                {"training_views", views.size()},
                                {"database_views", extents.size()},
                                {"database_entries", database.size()},
                                {"candidates", settings.candidates},
                                {"upsample_training", settings.upsample_training},
                                {"upsample_query", settings.upsample_query},
                                {"budget", settings.budget},
                                {"max_octaves", settings.max_octaves},
                                {"mask", settings.mask},
                                {"tilts", settings.tilts},
                                {"prestage", pre.json()}};
  if (settings.sift_all) {
    out["sift_all"] = all.json();
  }
  out["two_stage"] = two.json();
  return out;
}

}  // namespace lfr::tools
