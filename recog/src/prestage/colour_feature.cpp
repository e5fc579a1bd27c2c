#include "lfr/recog/prestage/colour_feature.hpp"

namespace lfr::recog {

glm::vec3 mean_rgb(const PyramidLevel& level) noexcept {
  if (level.channels != 3 || level.width == 0 || level.height == 0) {
    return glm::vec3(0.0f);
  }
  glm::vec3 sum(0.0f);
  for (std::uint32_t y = 0; y < level.height; ++y) {
    const float* row = level.row(y);
    for (std::uint32_t x = 0; x < level.width; ++x) {
      const std::size_t i = std::size_t{x} * 3;
      sum += glm::vec3(row[i], row[i + 1], row[i + 2]);
    }
  }
  return sum / (255.0f * static_cast<float>(level.width) * static_cast<float>(level.height));
}

}  // namespace lfr::recog
