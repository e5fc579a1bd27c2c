#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "lfr/recog/luma.hpp"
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

lf::Pose place_view(const DatabaseView& v, const glm::vec3& centre, const std::array<float, 4>& box,
                    float roll_rad, const Roi& roi, const lf::Intrinsics& k, float depth) noexcept {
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
  // Edge coordinates throughout (pixel i spans [i, i + 1)), as the renderers project.
  const float u = static_cast<float>(roi.x) + 0.5f * w - scale * 0.5f * (box[0] + box[1]);
  const float vv = static_cast<float>(roi.y) + 0.5f * h - scale * 0.5f * (box[2] + box[3]);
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

// The template of one roll: the grid over the rotated silhouette's box, each cell's centre
// turned back into the rendered view and sampled there.
ViewTemplate template_of(const lf::ViewImage& image, const lf::Intrinsics& k, float q,
                         const std::array<float, 4>& box, float angle, float median_depth,
                         float radius) {
  ViewTemplate t;
  const float c = std::cos(angle);
  const float sn = std::sin(angle);
  const float side = static_cast<float>(kTemplateSide);
  for (std::uint32_t v = 0; v < kTemplateSide; ++v) {
    for (std::uint32_t u = 0; u < kTemplateSide; ++u) {
      const float bx = box[0] + (static_cast<float>(u) + 0.5f) / side * (box[1] - box[0]);
      const float by = box[2] + (static_cast<float>(v) + 0.5f) / side * (box[3] - box[2]);
      const float ox = c * bx + sn * by;  // the inverse of the roll
      const float oy = -sn * bx + c * by;
      const auto x = static_cast<std::int64_t>(std::floor(ox * q + k.cx));
      const auto y = static_cast<std::int64_t>(std::floor(oy * q + k.cy));
      if (x < 0 || y < 0 || x >= static_cast<std::int64_t>(k.width) ||
          y >= static_cast<std::int64_t>(k.height)) {
        continue;
      }
      const auto p = static_cast<std::size_t>(y) * k.width + static_cast<std::size_t>(x);
      if (image.mask[p] == 0) {
        continue;
      }
      const std::uint32_t cell = v * kTemplateSide + u;
      const std::uint8_t* rgb = &image.rgb[3 * p];
      const std::uint8_t grey = luma(rgb);
      t.grey[cell] = grey;
      t.relief[cell] = image.depth[p] > 0.0f ? (image.depth[p] - median_depth) / radius : 0.0f;
      t.mask[cell / 64] |= std::uint64_t{1} << (cell % 64);
      t.sum += static_cast<float>(grey);
      t.sum_sq += static_cast<float>(grey) * static_cast<float>(grey);
      ++t.covered;
    }
  }
  t.aspect = (box[1] - box[0]) / std::max(box[3] - box[2], 1e-6f);
  return t;
}

// The silhouette of one rendered view: its pixels' offsets from the projected centre, in
// the view's own pixels, turned by each roll.
ViewSilhouette silhouette_of(const lf::ViewImage& image, const lf::Intrinsics& k, float q,
                             float z_centre, float radius, std::uint32_t rolls) {
  ViewSilhouette s;
  std::vector<float> depths;
  std::vector<glm::vec2> offsets;
  for (std::uint32_t y = 0; y < k.height; ++y) {
    for (std::uint32_t x = 0; x < k.width; ++x) {
      const std::size_t p = std::size_t{y} * k.width + x;
      if (image.mask[p] != 0) {
        offsets.emplace_back((static_cast<float>(x) + 0.5f - k.cx) / q,
                             (static_cast<float>(y) + 0.5f - k.cy) / q);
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
  const float median = depths[depths.size() / 2];
  s.depth_offset = median - z_centre;
  const float half = 0.5f / q;  // half a rendered pixel, in view pixels
  for (std::uint32_t r = 0; r < rolls; ++r) {
    const float a =
        2.0f * std::numbers::pi_v<float> * static_cast<float>(r) / static_cast<float>(rolls);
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
    s.templates.push_back(template_of(image, k, q, box, a, median, radius));
  }
  s.valid = true;
  return s;
}

}  // namespace

expected<void, Error> measure_silhouettes(const ObjectDatabase& db,
                                          std::span<ViewSynthesiser* const> synthesisers,
                                          std::uint32_t rolls, std::uint32_t size,
                                          std::vector<ViewSilhouette>& out,
                                          std::vector<SurfaceModel>& surfaces) {
  out.clear();
  surfaces.clear();
  for (const DatabaseObject& o : db.objects()) {
    surfaces.emplace_back(o.centre, o.radius);
  }
  lf::ViewImage image(std::size_t{size} * size);
  for (const DatabaseView& v : db.views()) {
    const float q = static_cast<float>(size) / static_cast<float>(std::max(v.k.width, v.k.height));
    lf::Intrinsics k;
    k.fx = v.k.fx * q;
    k.fy = v.k.fy * q;
    k.cx = v.k.cx * q;
    k.cy = v.k.cy * q;
    k.width =
        std::max(1U, static_cast<std::uint32_t>(std::lround(static_cast<float>(v.k.width) * q)));
    k.height =
        std::max(1U, static_cast<std::uint32_t>(std::lround(static_cast<float>(v.k.height) * q)));
    const std::size_t n = k.pixels();
    const lf::ViewBuffers buffers{std::span(image.rgb).first(3 * n),
                                  std::span(image.depth).first(n), std::span(image.mask).first(n)};
    if (!synthesisers[v.class_id]->render(k, v.pose, buffers)) {
      return unexpected(Error::invalid_input);
    }
    const glm::vec3 centre = db.objects()[v.class_id].centre;
    const float z = (v.pose.rotation * centre + v.pose.translation).z;
    out.push_back(silhouette_of(image, k, q, z, db.objects()[v.class_id].radius, rolls));
    surfaces[v.class_id].add_view(image, k, v.pose);
  }
  for (SurfaceModel& s : surfaces) {
    s.finish();
  }
  return {};
}

}  // namespace lfr::recog::detail

namespace lfr::recog::detail {
namespace {

// The relief's weight beside the grey levels' and the silhouettes' (each up to 1 or 2): the
// shape under the silhouette tells views of a plain-coloured object apart.
constexpr float kReliefWeight = 4.0f;

}  // namespace

void observe_template(const RecogniserFrame& f, std::span<const std::uint8_t> foreground,
                      bool has_mask, float median_depth, const Roi& roi,
                      ObservedTemplate& out) noexcept {
  out = ObservedTemplate{};
  out.has_mask = has_mask;
  out.aspect = static_cast<float>(roi.width) / static_cast<float>(std::max(roi.height, 1));
  const std::uint32_t w = f.k.width;
  for (std::uint32_t v = 0; v < kTemplateSide; ++v) {
    const std::int32_t y0 =
        roi.y + static_cast<std::int32_t>(v) * roi.height / std::int32_t{kTemplateSide};
    const std::int32_t y1 = std::max(y0 + 1, roi.y + static_cast<std::int32_t>(v + 1) * roi.height /
                                                         std::int32_t{kTemplateSide});
    for (std::uint32_t u = 0; u < kTemplateSide; ++u) {
      const std::int32_t x0 =
          roi.x + static_cast<std::int32_t>(u) * roi.width / std::int32_t{kTemplateSide};
      const std::int32_t x1 = std::max(x0 + 1, roi.x + static_cast<std::int32_t>(u + 1) *
                                                           roi.width / std::int32_t{kTemplateSide});
      std::uint32_t sum = 0;
      std::uint32_t n = 0;
      std::uint32_t set = 0;
      float depth_sum = 0.0f;
      std::uint32_t depths = 0;
      for (std::int32_t y = std::max(y0, 0);
           y < std::min<std::int32_t>(y1, static_cast<std::int32_t>(f.k.height)); ++y) {
        for (std::int32_t x = std::max(x0, 0);
             x < std::min<std::int32_t>(x1, static_cast<std::int32_t>(w)); ++x) {
          const std::size_t p = static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x);
          const std::uint8_t* rgb = &f.rgb[3 * p];
          sum += luma(rgb);
          const bool fg = has_mask && foreground[p] != 0;
          set += fg ? 1U : 0U;
          if (fg && !f.depth.empty() && f.depth[p] > 0.0f) {
            depth_sum += f.depth[p];
            ++depths;
          }
          ++n;
        }
      }
      const std::uint32_t cell = v * kTemplateSide + u;
      out.grey[cell] = n == 0 ? 0.0f : static_cast<float>(sum) / static_cast<float>(n);
      if (has_mask && 2 * set >= n && n > 0) {
        out.mask[cell / 64] |= std::uint64_t{1} << (cell % 64);
        ++out.covered;
      }
      if (depths > 0 && median_depth > 0.0f) {
        out.relief[cell] = depth_sum / static_cast<float>(depths) - median_depth;
        out.has_depth[cell / 64] |= std::uint64_t{1} << (cell % 64);
      }
    }
  }
}

float template_distance(const ViewTemplate& t, const ObservedTemplate& o, float radius) noexcept {
  if (t.covered < 3) {
    return INFINITY;
  }
  float so = 0.0f;
  float soo = 0.0f;
  float sot = 0.0f;
  float relief = 0.0f;
  std::uint32_t relief_cells = 0;
  const float per_radius = 1.0f / radius;
  for (std::uint32_t word = 0; word < kTemplateWords; ++word) {
    std::uint64_t bits = t.mask[word];
    while (bits != 0) {
      const auto bit = static_cast<std::uint32_t>(std::countr_zero(bits));
      bits &= bits - 1;
      const std::uint32_t cell = word * 64 + bit;
      const float g = o.grey[cell];
      so += g;
      soo += g * g;
      sot += g * static_cast<float>(t.grey[cell]);
      if ((o.has_depth[word] >> bit & 1U) != 0) {
        relief += std::min(std::fabs(o.relief[cell] * per_radius - t.relief[cell]), 1.0f);
        ++relief_cells;
      }
    }
  }
  const auto n = static_cast<float>(t.covered);
  const float cov = sot - t.sum * so / n;
  const float var_t = t.sum_sq - t.sum * t.sum / n;
  const float var_o = soo - so * so / n;
  const float ncc = var_t > 1e-3f && var_o > 1e-3f ? cov / std::sqrt(var_t * var_o) : 0.0f;
  float d = 1.0f - ncc + std::fabs(std::log(t.aspect / o.aspect));
  if (relief_cells > 0) {
    d += kReliefWeight * relief / static_cast<float>(relief_cells);
  }
  if (o.has_mask) {
    std::uint32_t both = 0;
    std::uint32_t either = 0;
    for (std::uint32_t word = 0; word < kTemplateWords; ++word) {
      both += static_cast<std::uint32_t>(std::popcount(t.mask[word] & o.mask[word]));
      either += static_cast<std::uint32_t>(std::popcount(t.mask[word] | o.mask[word]));
    }
    d += 1.0f - static_cast<float>(both) / static_cast<float>(std::max(either, 1U));
  }
  return d;
}

}  // namespace lfr::recog::detail
