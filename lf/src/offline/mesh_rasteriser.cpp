#include "lfr/lf/offline/mesh_rasteriser.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

namespace lfr::lf {
namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();

struct Screen {
  float x;
  float y;
  float inv_z;
};

// Twice the signed area of (a, b, p).
float edge(const Screen& a, const Screen& b, float px, float py) noexcept {
  return (b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x);
}

// Which of the two triangles that share an edge draws a sample exactly on it: both are
// oriented alike, so they run the edge in opposite directions, and this picks one direction.
bool owns_boundary(const Screen& a, const Screen& b) noexcept {
  const float dx = b.x - a.x;
  const float dy = b.y - a.y;
  return dy < 0.0f || (dy == 0.0f && dx > 0.0f);
}

bool inside(float w, const Screen& a, const Screen& b) noexcept {
  return w > 0.0f || (w == 0.0f && owns_boundary(a, b));
}

}  // namespace

MeshRasteriser::MeshRasteriser(const Mesh& mesh, std::size_t capacity, int max_samples)
    : mesh_(&mesh), max_samples_(max_samples), capacity_(capacity) {}

expected<MeshRasteriser, Error> MeshRasteriser::create(const Mesh& mesh, std::uint32_t max_width,
                                                       std::uint32_t max_height, int max_samples) {
  if (!mesh.is_consistent() || max_width < 1 || max_height < 1 || max_width > 16384 ||
      max_height > 16384 || max_samples < 1 || max_samples > 8) {
    return unexpected(Error::invalid_argument);
  }
  const std::size_t pixels = std::size_t{max_width} * max_height;
  MeshRasteriser r(mesh, pixels, max_samples);
  const auto s = static_cast<std::size_t>(max_samples);
  r.fragments_.resize(pixels * s * s);
  if (max_samples > 1) {
    r.centres_.resize(pixels);
  }
  return r;
}

expected<void, Error> MeshRasteriser::render(const Intrinsics& k, const Pose& pose,
                                             const ViewBuffers& out, int samples) {
  const std::size_t n = k.pixels();
  if (!k.valid() || n > capacity_ || samples < 1 || samples > max_samples_ ||
      (!out.rgb.empty() && out.rgb.size() != n * 3) ||
      (!out.depth.empty() && out.depth.size() != n) ||
      (!out.mask.empty() && out.mask.size() != n)) {
    return unexpected(Error::invalid_argument);
  }
  const auto s = static_cast<std::uint32_t>(samples);
  width_ = k.width * s;
  height_ = k.height * s;
  const Fragment empty{kInfinity, 0, 0.0f, 0.0f};
  std::fill_n(fragments_.begin(), std::size_t{width_} * height_, empty);
  if (samples > 1) {
    std::fill_n(centres_.begin(), n, empty);
  }
  const glm::vec3 corners[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (std::uint32_t t = 0; t < mesh_->triangles.size(); ++t) {
    const auto& tri = mesh_->triangles[t];
    // Clip against the near plane (Sutherland-Hodgman): a triangle gives 0, 3 or 4 corners.
    Vertex in[3];
    for (int c = 0; c < 3; ++c) {
      in[c] = {
          pose.rotation * mesh_->positions[tri[static_cast<std::size_t>(c)]] + pose.translation,
          corners[c]};
    }
    Vertex poly[4];
    int count = 0;
    for (int c = 0; c < 3; ++c) {
      const Vertex& a = in[c];
      const Vertex& b = in[(c + 1) % 3];
      const bool a_in = a.cam.z >= kNear;
      const bool b_in = b.cam.z >= kNear;
      if (a_in) {
        poly[count++] = a;
      }
      if (a_in != b_in) {
        const float f = (kNear - a.cam.z) / (b.cam.z - a.cam.z);
        poly[count++] = {glm::mix(a.cam, b.cam, f), glm::mix(a.bary, b.bary, f)};
      }
    }
    for (int c = 2; c < count; ++c) {
      const Vertex fan[3] = {poly[0], poly[c - 1], poly[c]};
      draw(t, fan, k, samples);
    }
  }
  for (std::uint32_t y = 0; y < k.height; ++y) {
    for (std::uint32_t x = 0; x < k.width; ++x) {
      const std::size_t i = std::size_t{y} * k.width + x;
      const Fragment& centre = samples > 1 ? centres_[i] : fragments_[std::size_t{y} * width_ + x];
      if (!out.depth.empty()) {
        out.depth[i] = centre.z < kInfinity ? centre.z : 0.0f;
      }
      if (!out.mask.empty()) {
        out.mask[i] = centre.z < kInfinity ? 255 : 0;
      }
      if (out.rgb.empty()) {
        continue;
      }
      glm::vec3 colour(0.0f);
      int hits = 0;
      for (std::uint32_t sy = 0; sy < s; ++sy) {
        for (std::uint32_t sx = 0; sx < s; ++sx) {
          const Fragment& f =
              fragments_[std::size_t{y * s + sy} * width_ + std::size_t{x * s + sx}];
          if (f.z < kInfinity) {
            colour += mesh_->surface_colour(f.triangle, f.b1, f.b2);
            ++hits;
          }
        }
      }
      const glm::vec3 c = hits > 0 ? colour / static_cast<float>(hits) : glm::vec3(0.0f);
      for (std::size_t ch = 0; ch < 3; ++ch) {
        out.rgb[i * 3 + ch] = static_cast<std::uint8_t>(
            std::lround(std::clamp(c[static_cast<glm::length_t>(ch)], 0.0f, 1.0f) * 255.0f));
      }
    }
  }
  return {};
}

void MeshRasteriser::draw(std::uint32_t triangle, const Vertex* v, const Intrinsics& k,
                          int samples) noexcept {
  // The sample grid (samples^2 per pixel), then, with several samples, the pixel centres.
  for (int layer = 0; layer < (samples > 1 ? 2 : 1); ++layer) {
    const float scale = layer == 0 ? static_cast<float>(samples) : 1.0f;
    Fragment* buffer = layer == 0 ? fragments_.data() : centres_.data();
    const std::uint32_t w = layer == 0 ? width_ : k.width;
    const std::uint32_t h = layer == 0 ? height_ : k.height;
    Screen p[3];
    glm::vec3 bary[3];
    for (int c = 0; c < 3; ++c) {
      const glm::vec3& x = v[c].cam;
      p[c] = {(k.fx * x.x / x.z + k.cx) * scale, (k.fy * x.y / x.z + k.cy) * scale, 1.0f / x.z};
      bary[c] = v[c].bary;
    }
    float area = edge(p[0], p[1], p[2].x, p[2].y);
    if (area == 0.0f || !std::isfinite(area)) {
      continue;
    }
    if (area < 0.0f) {  // one orientation for all, so owns_boundary splits shared edges
      std::swap(p[1], p[2]);
      std::swap(bary[1], bary[2]);
      area = -area;
    }
    const float min_x = std::min({p[0].x, p[1].x, p[2].x});
    const float max_x = std::max({p[0].x, p[1].x, p[2].x});
    const float min_y = std::min({p[0].y, p[1].y, p[2].y});
    const float max_y = std::max({p[0].y, p[1].y, p[2].y});
    // Samples sit at integer + 0.5.
    const float x0 = std::max(std::ceil(min_x - 0.5f), 0.0f);
    const float x1 = std::min(std::floor(max_x - 0.5f), static_cast<float>(w) - 1.0f);
    const float y0 = std::max(std::ceil(min_y - 0.5f), 0.0f);
    const float y1 = std::min(std::floor(max_y - 0.5f), static_cast<float>(h) - 1.0f);
    if (x0 > x1 || y0 > y1) {
      continue;
    }
    const float inv_area = 1.0f / area;
    for (auto y = static_cast<std::uint32_t>(y0); y <= static_cast<std::uint32_t>(y1); ++y) {
      const float py = static_cast<float>(y) + 0.5f;
      for (auto x = static_cast<std::uint32_t>(x0); x <= static_cast<std::uint32_t>(x1); ++x) {
        const float px = static_cast<float>(x) + 0.5f;
        const float w0 = edge(p[1], p[2], px, py);
        const float w1 = edge(p[2], p[0], px, py);
        const float w2 = edge(p[0], p[1], px, py);
        if (!inside(w0, p[1], p[2]) || !inside(w1, p[2], p[0]) || !inside(w2, p[0], p[1])) {
          continue;
        }
        // Perspective-correct: 1/z and bary/z are linear on screen.
        const float q0 = w0 * inv_area * p[0].inv_z;
        const float q1 = w1 * inv_area * p[1].inv_z;
        const float q2 = w2 * inv_area * p[2].inv_z;
        const float z = 1.0f / (q0 + q1 + q2);
        Fragment& f = buffer[std::size_t{y} * w + x];
        if (!(z < f.z)) {
          continue;
        }
        const glm::vec3 b = (q0 * bary[0] + q1 * bary[1] + q2 * bary[2]) * z;
        f = {z, triangle, b.y, b.z};
      }
    }
  }
}

}  // namespace lfr::lf
