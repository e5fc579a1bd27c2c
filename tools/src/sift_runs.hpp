#pragma once
// lfr's SIFT and OpenCV's on the same grey image, with their results in one form, for the
// evaluation and benchmark commands: OpenCV is the peer every figure is compared with.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "lfr/platform/expected.hpp"
#include "lfr/recog/match/descriptor_database.hpp"
#include "lfr/recog/sift/sift.hpp"

namespace lfr::tools {

struct SiftFeatures {
  std::vector<recog::Keypoint> keypoints;
  std::vector<recog::Descriptor> descriptors;
};

// An 8-bit grey image from any file OpenCV reads; empty when it cannot.
cv::Mat load_grey(const std::string& path);

// lfr's SIFT with `options` on `grey`; a capacity generous enough that nothing is dropped.
SiftFeatures run_ours(const cv::Mat& grey, const recog::SiftOptions& options);

// OpenCV's cv::SIFT with its defaults, converted: size / 2 is the scale, the angle (degrees,
// clockwise on screen) the orientation, the float descriptor's integer values the bytes.
SiftFeatures run_opencv(const cv::Mat& grey);

// A one-class, one-view database of `f` (the view `width` x `height`); fails for no features.
expected<recog::DescriptorDatabase, recog::Error> database_of(const SiftFeatures& f, int width,
                                                              int height);

// Lowe's ratio test nearest neighbours of `query` among `database`.
std::vector<recog::Match> ratio_matches(const SiftFeatures& query,
                                        recog::DescriptorDatabase& database, float ratio);

// The model CPU's name (from /proc/cpuinfo), for benchmark records.
std::string cpu_name();

}  // namespace lfr::tools
