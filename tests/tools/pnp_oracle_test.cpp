// lfr's PnP + RANSAC against OpenCV's solvePnPRansac on the same random scenes (40 %
// outliers, 1 px of noise, the same inlier threshold and confidence): at least as accurate
// and as often right. Timings are printed for the record, never asserted (shared machines).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

#include "../recog/pnp_scenes.hpp"
#include "lfr/recog/pose/pnp.hpp"

namespace pnp_oracle_test {
namespace {

using lfr::testing::pnp::rotation_error_deg;
using lfr::testing::pnp::Scene;
using lfr::testing::pnp::translation_error_m;

constexpr int kScenes = 100;
constexpr float kThresholdPx = 4.0f;
constexpr double kConfidence = 0.999;
constexpr int kMaxIterations = 1000;
// A pose this close to the truth counts as found.
constexpr double kSuccessDeg = 2.0;
constexpr double kSuccessM = 0.02;
// An unsolved scene enters the median as a half turn.
constexpr double kFailedDeg = 180.0;

struct Tally {
  std::vector<double> rotation_deg;  // per scene
  int successes = 0;
  double seconds = 0.0;

  void add(bool solved, const lfr::lf::Pose& pose, const lfr::lf::Pose& truth) {
    const double r = solved ? rotation_error_deg(pose.rotation, truth.rotation) : kFailedDeg;
    const double t = solved ? translation_error_m(pose.translation, truth.translation) : 1e9;
    rotation_deg.push_back(r);
    successes += (r < kSuccessDeg && t < kSuccessM) ? 1 : 0;
  }
  [[nodiscard]] double median() const {
    std::vector<double> v = rotation_deg;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  }
  [[nodiscard]] double mean_us() const { return 1e6 * seconds / kScenes; }
};

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

Tally run_ours(const std::vector<Scene>& scenes) {
  lfr::recog::PnpOptions options;
  options.inlier_px = kThresholdPx;
  options.confidence = static_cast<float>(kConfidence);
  options.max_iterations = kMaxIterations;
  auto pnp = lfr::recog::PnpRansac::create(256, options).value();
  Tally tally;
  for (const Scene& s : scenes) {
    const double start = now();
    const auto result = pnp.solve(s.object, s.image, lfr::testing::pnp::vga_camera());
    tally.seconds += now() - start;
    tally.add(result.has_value(), result ? result->pose : lfr::lf::Pose{}, s.truth);
  }
  return tally;
}

Tally run_opencv(const std::vector<Scene>& scenes, int flags) {
  const lfr::lf::Intrinsics k = lfr::testing::pnp::vga_camera();
  const cv::Matx33d camera(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  Tally tally;
  for (const Scene& s : scenes) {
    std::vector<cv::Point3f> object;
    std::vector<cv::Point2f> image;
    for (std::size_t i = 0; i < s.object.size(); ++i) {
      object.emplace_back(s.object[i].x, s.object[i].y, s.object[i].z);
      image.emplace_back(s.image[i].x, s.image[i].y);
    }
    cv::Mat rvec;
    cv::Mat tvec;
    std::vector<int> inliers;
    const double start = now();
    const bool solved =
        cv::solvePnPRansac(object, image, camera, cv::noArray(), rvec, tvec, false, kMaxIterations,
                           kThresholdPx, kConfidence, inliers, flags);
    tally.seconds += now() - start;
    lfr::lf::Pose pose;
    if (solved) {
      cv::Matx33d r;
      cv::Rodrigues(rvec, r);
      for (int row = 0; row < 3; ++row) {
        for (int col = 0; col < 3; ++col) {
          pose.rotation[col][row] = static_cast<float>(r(row, col));
        }
        pose.translation[row] = static_cast<float>(tvec.at<double>(row));
      }
    }
    tally.add(solved, pose, s.truth);
  }
  return tally;
}

TEST(PnpOracle, IsAsAccurateAndAsReliableAsOpenCvsSolvePnpRansac) {
  cv::setNumThreads(1);  // a fair timing: ours runs on one thread
  std::mt19937 rng(2024);
  std::vector<Scene> scenes;
  for (int i = 0; i < kScenes; ++i) {
    scenes.push_back(lfr::testing::pnp::make_scene(
        rng, {.points = 100, .outlier_ratio = 0.4, .noise_px = 1.0f}));
  }
  const Tally ours = run_ours(scenes);
  const Tally ap3p = run_opencv(scenes, cv::SOLVEPNP_AP3P);
  const Tally epnp = run_opencv(scenes, cv::SOLVEPNP_EPNP);
  const auto report = [](const char* who, const Tally& t) {
    std::cout << "pnp oracle, " << kScenes << " scenes, 100 points, 40 % outliers, 1 px: " << who
              << ": median rotation error " << t.median() << " deg, " << t.successes
              << " found, mean " << t.mean_us() << " us per solve\n";
  };
  report("lfr PnpRansac", ours);
  report("OpenCV solvePnPRansac AP3P", ap3p);
  report("OpenCV solvePnPRansac EPnP", epnp);
  for (const Tally* cv_tally : {&ap3p, &epnp}) {
    EXPECT_LE(ours.median(), cv_tally->median() + 0.05);
    EXPECT_GE(ours.successes, cv_tally->successes - kScenes * 2 / 100);
  }
}

}  // namespace
}  // namespace pnp_oracle_test
