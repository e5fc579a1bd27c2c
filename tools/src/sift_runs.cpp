#include "sift_runs.hpp"

#include <algorithm>
#include <fstream>
#include <numbers>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace lfr::tools {

cv::Mat load_grey(const std::string& path) {
  return cv::imread(path, cv::IMREAD_GRAYSCALE);
}

SiftFeatures run_ours(const cv::Mat& grey, const recog::SiftOptions& options) {
  constexpr std::size_t kCapacity = 50000;
  auto sift = recog::Sift::create(static_cast<std::uint32_t>(grey.cols),
                                  static_cast<std::uint32_t>(grey.rows), kCapacity, options);
  SiftFeatures f;
  if (!sift) {
    return f;
  }
  const recog::GreyView<std::uint8_t> view{grey.data, static_cast<std::uint32_t>(grey.cols),
                                           static_cast<std::uint32_t>(grey.rows), grey.step[0]};
  if (!sift->extract(view)) {
    return f;
  }
  f.keypoints.assign(sift->keypoints().begin(), sift->keypoints().end());
  f.descriptors.assign(sift->descriptors().begin(), sift->descriptors().end());
  return f;
}

SiftFeatures run_opencv(const cv::Mat& grey) {
  auto sift = cv::SIFT::create();
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  sift->detectAndCompute(grey, cv::noArray(), keypoints, descriptors);
  SiftFeatures f;
  for (std::size_t i = 0; i < keypoints.size(); ++i) {
    const cv::KeyPoint& k = keypoints[i];
    recog::Keypoint kp;
    kp.x = k.pt.x;
    kp.y = k.pt.y;
    kp.sigma = k.size / 2.0f;
    kp.orientation = k.angle * (std::numbers::pi_v<float> / 180.0f);
    kp.response = k.response;
    // OpenCV packs the octave into the low byte, as a signed value (-1: upsampled).
    const int octave = k.octave & 255;
    kp.octave = static_cast<std::int16_t>(octave >= 128 ? octave - 256 : octave);
    f.keypoints.push_back(kp);
    recog::Descriptor d{};
    const float* row = descriptors.ptr<float>(static_cast<int>(i));
    for (std::size_t b = 0; b < d.size(); ++b) {
      d[b] = static_cast<std::uint8_t>(std::clamp(std::lround(row[b]), 0L, 255L));
    }
    f.descriptors.push_back(d);
  }
  return f;
}

expected<recog::DescriptorDatabase, recog::Error> database_of(const SiftFeatures& f, int width,
                                                              int height) {
  std::vector<recog::TrainingFeature> features(f.keypoints.size());
  for (std::size_t i = 0; i < features.size(); ++i) {
    features[i].keypoint = f.keypoints[i];
    features[i].descriptor = f.descriptors[i];
  }
  const recog::ViewExtent extent{0, 0, static_cast<float>(width), static_cast<float>(height)};
  return recog::DescriptorDatabase::build(features, std::span(&extent, 1));
}

std::vector<recog::Match> ratio_matches(const SiftFeatures& query,
                                        recog::DescriptorDatabase& database, float ratio) {
  std::vector<recog::Match> matches(query.descriptors.size());
  matches.resize(database.match(query.descriptors, {}, ratio, matches));
  return matches;
}

std::string cpu_name() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      return colon == std::string::npos ? line : line.substr(colon + 2);
    }
  }
  return "unknown";
}

}  // namespace lfr::tools
