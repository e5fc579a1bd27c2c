#include "lfr/recog/prestage/colour_feature.hpp"

#include <algorithm>

namespace lfr::recog {

LFR_DEFINE_NAMED_ENUM(PrestageFeature, LFR_RECOG_PRESTAGE_FEATURES)

namespace {

// Sum and count of the pixels with max(r, g, b) > min_channel (every pixel for a negative
// threshold).
void sum_pixels(const PyramidLevel& level, float min_channel, glm::vec3& sum,
                std::size_t& count) noexcept {
  sum = glm::vec3(0.0f);
  count = 0;
  for (std::uint32_t y = 0; y < level.height; ++y) {
    const float* row = level.row(y);
    for (std::uint32_t x = 0; x < level.width; ++x) {
      const glm::vec3 p(row[std::size_t{x} * 3], row[std::size_t{x} * 3 + 1],
                        row[std::size_t{x} * 3 + 2]);
      if (std::max({p.r, p.g, p.b}) > min_channel) {
        sum += p;
        ++count;
      }
    }
  }
}

bool usable(const PyramidLevel& level) noexcept {
  return level.channels == 3 && level.width != 0 && level.height != 0;
}

}  // namespace

glm::vec3 mean_rgb(const PyramidLevel& level) noexcept {
  if (!usable(level)) {
    return glm::vec3(0.0f);
  }
  glm::vec3 sum;
  std::size_t count = 0;
  sum_pixels(level, -1.0f, sum, count);
  return sum / (255.0f * static_cast<float>(count));
}

glm::vec3 object_mean_rgb(const PyramidLevel& level, float min_channel) noexcept {
  if (!usable(level)) {
    return glm::vec3(0.0f);
  }
  glm::vec3 sum;
  std::size_t count = 0;
  sum_pixels(level, min_channel, sum, count);
  if (count == 0) {
    return mean_rgb(level);
  }
  return sum / (255.0f * static_cast<float>(count));
}

glm::vec3 prestage_feature(const PyramidLevel& level, PrestageFeature feature) noexcept {
  return feature == PrestageFeature::object_mean ? object_mean_rgb(level) : mean_rgb(level);
}

}  // namespace lfr::recog
