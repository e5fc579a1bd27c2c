#include "lfr/lf/geometry/parabolic_map.hpp"

#include <cmath>

namespace lfr::lf {

ParabolicMap::ParabolicMap(float max_angle) noexcept
    : max_angle_(max_angle), k_(1.0f / std::tan(0.5f * max_angle)), cos_max_(std::cos(max_angle)) {}

float ParabolicMap::texel_solid_angle(const glm::vec2& uv, int resolution) const noexcept {
  const glm::vec2 q = (uv * 2.0f - 1.0f) / k_;
  const float r2 = glm::dot(q, q);
  const float texel_q = 2.0f / (k_ * static_cast<float>(resolution));
  return 4.0f / ((1.0f + r2) * (1.0f + r2)) * texel_q * texel_q;
}

}  // namespace lfr::lf
