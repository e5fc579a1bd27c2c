#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "pose/recogniser_state.hpp"

namespace lfr::recog::detail {
namespace {

// The rotation that takes the optical axis (0, 0, 1) to the unit direction d.
glm::mat3 align_axis(const glm::vec3& d) noexcept {
  const glm::vec3 z(0.0f, 0.0f, 1.0f);
  const glm::vec3 axis = glm::cross(z, d);
  const float s = glm::length(axis);
  const float c = glm::dot(z, d);
  if (s < 1e-7f) {
    return glm::mat3(1.0f);
  }
  return glm::mat3(glm::rotate(glm::mat4(1.0f), std::atan2(s, c), axis / s));
}

}  // namespace

lf::Pose place_view(const DatabaseView& v, const glm::vec3& centre,
                    const std::array<float, 4>& box, float roll_rad, const Roi& roi,
                    const lf::Intrinsics& k, float depth) noexcept {
  const float z_view = (v.pose.rotation * centre + v.pose.translation).z;
  const float box_w = std::max(box[1] - box[0], 1.0f);
  const float box_h = std::max(box[3] - box[2], 1.0f);
  const float w = static_cast<float>(std::max(roi.width, 1));
  const float h = static_cast<float>(std::max(roi.height, 1));
  // Frame pixels per view pixel that would make the silhouette's box the ROI's.
  const float fit = std::sqrt((w / box_w) * (h / box_h));
  const float focal_ratio = k.fx / v.k.fx;
  const float z = depth > 0.0f ? depth : z_view * focal_ratio / fit;
  const float scale = focal_ratio * z_view / z;  // frame pixels per view pixel at depth z
  const float u = static_cast<float>(roi.x) + 0.5f * w - 0.5f - scale * 0.5f * (box[0] + box[1]);
  const float vv = static_cast<float>(roi.y) + 0.5f * h - 0.5f - scale * 0.5f * (box[2] + box[3]);
  const glm::vec3 c((u - k.cx) / k.fx * z, (vv - k.cy) / k.fy * z, z);
  const glm::mat3 roll(glm::rotate(glm::mat4(1.0f), roll_rad, glm::vec3(0.0f, 0.0f, 1.0f)));
  lf::Pose p;
  p.rotation = align_axis(glm::normalize(c)) * roll * v.pose.rotation;
  p.translation = c - p.rotation * centre;
  return p;
}

}  // namespace lfr::recog::detail

namespace lfr::recog::detail {
namespace {

// The silhouette of one rendered view: its pixels' offsets from the projected centre, in
// the view's own pixels, turned by each roll.
ViewSilhouette silhouette_of(const lf::ViewImage& image, const lf::Intrinsics& k, float q,
                             float z_centre, std::uint32_t rolls) {
  ViewSilhouette s;
  std::vector<float> depths;
  std::vector<glm::vec2> offsets;
  for (std::uint32_t y = 0; y < k.height; ++y) {
    for (std::uint32_t x = 0; x < k.width; ++x) {
      const std::size_t p = std::size_t{y} * k.width + x;
      if (image.mask[p] != 0) {
        offsets.emplace_back((static_cast<float>(x) - k.cx) / q, (static_cast<float>(y) - k.cy) / q);
        if (image.depth[p] > 0.0f) {
          depths.push_back(image.depth[p]);
        }
      }
    }
  }
  if (offsets.empty() || depths.empty()) {
    return s;
  }
  std::nth_element(depths.begin(), depths.begin() + static_cast<std::ptrdiff_t>(depths.size() / 2),
                   depths.end());
  s.depth_offset = depths[depths.size() / 2] - z_centre;
  const float half = 0.5f / q;  // half a rendered pixel, in view pixels
  for (std::uint32_t r = 0; r < rolls; ++r) {
    const float a = 2.0f * std::numbers::pi_v<float> * static_cast<float>(r) /
                    static_cast<float>(rolls);
    const float c = std::cos(a);
    const float sn = std::sin(a);
    std::array<float, 4> box{INFINITY, -INFINITY, INFINITY, -INFINITY};
    for (const glm::vec2& o : offsets) {
      const float x = c * o.x - sn * o.y;
      const float y = sn * o.x + c * o.y;
      box = {std::min(box[0], x - half), std::max(box[1], x + half), std::min(box[2], y - half),
             std::max(box[3], y + half)};
    }
    s.boxes.push_back(box);
  }
  s.valid = true;
  return s;
}

}  // namespace

expected<void, Error> measure_silhouettes(const ObjectDatabase& db,
                                          std::span<ViewSynthesiser* const> synthesisers,
                                          std::uint32_t rolls, std::uint32_t size,
                                          std::vector<ViewSilhouette>& out) {
  out.clear();
  lf::ViewImage image(std::size_t{size} * size);
  for (const DatabaseView& v : db.views()) {
    const float q = static_cast<float>(size) / static_cast<float>(std::max(v.k.width, v.k.height));
    lf::Intrinsics k;
    k.fx = v.k.fx * q;
    k.fy = v.k.fy * q;
    k.cx = (v.k.cx + 0.5f) * q - 0.5f;
    k.cy = (v.k.cy + 0.5f) * q - 0.5f;
    k.width = std::max(1U, static_cast<std::uint32_t>(std::lround(static_cast<float>(v.k.width) * q)));
    k.height = std::max(1U, static_cast<std::uint32_t>(std::lround(static_cast<float>(v.k.height) * q)));
    const std::size_t n = k.pixels();
    const lf::ViewBuffers buffers{std::span(image.rgb).first(3 * n), std::span(image.depth).first(n),
                                  std::span(image.mask).first(n)};
    if (!synthesisers[v.class_id]->render(k, v.pose, buffers)) {
      return unexpected(Error::invalid_input);
    }
    const glm::vec3 centre = db.objects()[v.class_id].centre;
    const float z = (v.pose.rotation * centre + v.pose.translation).z;
    out.push_back(silhouette_of(image, k, q, z, rolls));
  }
  return {};
}

}  // namespace lfr::recog::detail
