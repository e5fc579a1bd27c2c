#pragma once
// A COIL-100-style folder: objN__A.png, object N seen at turntable yaw A degrees (multiples
// of 5 in 0 .. 355). Loaded once with OpenCV, each image reduced to the pre-stage features.
// Works on any subset of objects (the shared data holds objects 1 .. 80; the full library
// has 100) and reports unreadable or mis-sized files by name.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "lfr/platform/expected.hpp"
#include "lfr/recog/prestage/colour_feature.hpp"
#include "lfr/recog/prestage/colour_histogram.hpp"

namespace lfr::tools {

struct CoilImage {
  std::uint16_t object = 0;          // N of objN
  std::uint16_t angle = 0;           // degrees
  glm::vec3 mean_rgb{0.0f};          // the paper's feature over the whole image
  glm::vec3 object_mean_rgb{0.0f};   // ... and over the object's pixels
  recog::ColourHistogram histogram;  // the improved pre-stage's
  std::vector<std::uint8_t> grey;    // the image in grey (SIFT), when asked for
};

// The paper's feature of an image, read as `feature` says.
[[nodiscard]] inline const glm::vec3& feature_of(const CoilImage& image,
                                                 recog::PrestageFeature feature) noexcept {
  return feature == recog::PrestageFeature::object_mean ? image.object_mean_rgb : image.mean_rgb;
}

struct CoilDataset {
  std::vector<CoilImage> images;       // sorted by object, then angle
  std::vector<std::uint16_t> objects;  // the distinct N, ascending
  std::uint32_t width = 0;             // every image's size
  std::uint32_t height = 0;
  double ms_feature_median = 0.0;    // pyramid + mean RGB, per image
  double ms_histogram_median = 0.0;  // colour histogram, per image
};

struct CoilLoadOptions {
  bool grey = false;            // keep each image in grey too
  std::size_t max_objects = 0;  // 0: all; else the first (lowest numbered) N objects
  // The object's mean colour: pixels whose brightest channel exceeds this (0..255).
  float object_threshold = recog::kObjectMinChannel;
};

// `progress(done, total)` is called while loading.
expected<CoilDataset, std::string> load_coil(
    const std::string& dir, const std::function<void(std::size_t, std::size_t)>& progress = {},
    const CoilLoadOptions& options = {});

}  // namespace lfr::tools
