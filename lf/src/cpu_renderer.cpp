#include "lfr/lf/cpu_renderer.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <limits>
#include <mutex>
#include <thread>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "lfr/lf/camera_frame.hpp"

namespace lfr::lf {
namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();
constexpr int kBisections = 8;

// Bilinear footprint: calls f(texel index, weight) for each of the (up to) four texels around
// the continuous position `texel` that lie in the map and see the object (depth code not
// empty); returns the weights' sum, which is 1 inside the object and falls off across its
// silhouette.
template <class F>
float for_each_object_texel(const std::uint16_t* depth_map, std::uint32_t resolution,
                            const glm::vec2& texel, F&& f) noexcept {
  const float x = texel.x - 0.5f;
  const float y = texel.y - 0.5f;
  const float fx = std::floor(x);
  const float fy = std::floor(y);
  const float ax = x - fx;
  const float ay = y - fy;
  const auto x0 = static_cast<int>(fx);
  const auto y0 = static_cast<int>(fy);
  const int r = static_cast<int>(resolution);
  float weight = 0.0f;
  for (int j = 0; j < 2; ++j) {
    for (int i = 0; i < 2; ++i) {
      const int tx = x0 + i;
      const int ty = y0 + j;
      if (tx < 0 || ty < 0 || tx >= r || ty >= r) {
        continue;
      }
      const std::size_t t =
          static_cast<std::size_t>(ty) * resolution + static_cast<std::size_t>(tx);
      if (depth_map[t] == kDepthEmpty) {
        continue;
      }
      const float w = (i == 0 ? 1.0f - ax : ax) * (j == 0 ? 1.0f - ay : ay);
      f(t, w);
      weight += w;
    }
  }
  return weight;
}

std::uint8_t to_u8(float c) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(c, 0.0f, 1.0f) * 255.0f));
}

}  // namespace

// Worker threads for one renderer. A frame is published as a job with a generation number;
// every thread (the caller too) takes rows first, first + threads, ...; the caller waits
// until all are done. Nothing here allocates per frame.
struct CpuRenderer::Pool {
  struct Job {
    const CpuRenderer* renderer = nullptr;
    const Intrinsics* k = nullptr;
    const Pose* pose = nullptr;
    RenderMode mode = RenderMode::fast;
    const ViewBuffers* out = nullptr;
  };

  explicit Pool(unsigned extra) {
    for (unsigned i = 0; i < extra; ++i) {
      workers.emplace_back([this, i] { work(i + 1); });
    }
  }
  ~Pool() {
    {
      const std::lock_guard lock(mutex);
      stop = true;
    }
    wake.notify_all();
    for (auto& t : workers) {
      t.join();
    }
  }
  Pool(const Pool&) = delete;
  Pool& operator=(const Pool&) = delete;

  [[nodiscard]] std::uint32_t stride() const noexcept {
    return static_cast<std::uint32_t>(workers.size() + 1);
  }

  void run(const Job& j) {
    const std::lock_guard frame(serial);
    {
      const std::lock_guard lock(mutex);
      job = j;
      pending = static_cast<unsigned>(workers.size());
      ++generation;
    }
    wake.notify_all();
    j.renderer->render_rows(*j.k, *j.pose, j.mode, *j.out, 0, stride());
    std::unique_lock lock(mutex);
    done.wait(lock, [this] { return pending == 0; });
  }

  void work(std::uint32_t first) {
    std::uint64_t seen = 0;
    for (;;) {
      Job j;
      {
        std::unique_lock lock(mutex);
        wake.wait(lock, [&] { return stop || generation != seen; });
        if (stop) {
          return;
        }
        seen = generation;
        j = job;
      }
      j.renderer->render_rows(*j.k, *j.pose, j.mode, *j.out, first, stride());
      {
        const std::lock_guard lock(mutex);
        --pending;
      }
      done.notify_one();
    }
  }

  std::mutex serial;  // one frame at a time
  std::mutex mutex;
  std::condition_variable wake;
  std::condition_variable done;
  Job job;
  std::uint64_t generation = 0;
  unsigned pending = 0;
  bool stop = false;
  std::vector<std::thread> workers;
};

CpuRenderer::CpuRenderer(const LightFieldFile& lf, RenderSettings settings, Icosphere sphere)
    : info_(lf.info()), settings_(settings), sphere_(std::move(sphere)), map_(info_.max_angle) {}

CpuRenderer::CpuRenderer(CpuRenderer&&) noexcept = default;
CpuRenderer& CpuRenderer::operator=(CpuRenderer&&) noexcept = default;
CpuRenderer::~CpuRenderer() = default;

expected<CpuRenderer, Error> CpuRenderer::create(const LightFieldFile& lf,
                                                 RenderSettings settings) {
  if (!(settings.step > 0.0f) || !(settings.tolerance > 0.0f) ||
      !(settings.discard_factor >= 1.0f) || settings.threads < 1 || settings.threads > 256) {
    return unexpected(Error::invalid_argument);
  }
  auto sphere = Icosphere::create(lf.info().level);
  if (!sphere) {
    return unexpected(sphere.error());
  }
  CpuRenderer r(lf, settings, std::move(*sphere));
  r.res_ = r.info_.resolution;
  r.depth_scale_ = (r.info_.depth_far - r.info_.depth_near) / static_cast<float>(kDepthMaxCode);
  const auto depth = lf.depth();
  const bool in_place =
      r.info_.codec == Codec::raw &&
      reinterpret_cast<std::uintptr_t>(depth.data()) % alignof(std::uint16_t) == 0;
  if (in_place) {
    r.colour_ = reinterpret_cast<const std::uint8_t*>(lf.colour().data());
    r.depth_ = reinterpret_cast<const std::uint16_t*>(depth.data());
  } else {
    // Block codecs (and a misaligned raw section) are decoded once, here.
    const std::size_t texels = std::size_t{r.res_} * r.res_;
    r.colour_copy_.resize(texels * 3 * r.info_.cameras);
    r.depth_copy_.resize(texels * r.info_.cameras);
    for (std::uint32_t cam = 0; cam < r.info_.cameras; ++cam) {
      decode_maps(r.info_.codec, r.res_, lf.colour_map(cam), lf.depth_map(cam),
                  std::span(r.colour_copy_).subspan(cam * texels * 3, texels * 3),
                  std::span(r.depth_copy_).subspan(cam * texels, texels));
    }
    r.colour_ = r.colour_copy_.data();
    r.depth_ = r.depth_copy_.data();
  }
  r.cameras_.reserve(r.info_.cameras);
  for (const glm::vec3& v : r.sphere_.vertices()) {
    const CameraFrame f = make_camera_frame(v, r.info_.centre, r.info_.camera_radius);
    r.cameras_.push_back({f.position, f.to_camera});
  }
  if (settings.threads > 1) {
    r.pool_ = std::make_unique<Pool>(settings.threads - 1);
  }
  return r;
}

float CpuRenderer::depth_at(std::uint32_t cam, const glm::vec2& texel) const noexcept {
  const std::uint16_t* map = depth_ + std::size_t{cam} * res_ * res_;
  float sum = 0.0f;
  const float weight = for_each_object_texel(
      map, res_, texel, [&](std::size_t t, float w) { sum += w * static_cast<float>(map[t]); });
  // Less than half the bilinear footprint on the object: outside its silhouette (the
  // silhouette then sits where the map's coverage crosses one half, as in the acquisition).
  if (weight < 0.5f) {
    return kInfinity;
  }
  return info_.depth_near + (sum / weight) * depth_scale_;
}

bool CpuRenderer::colour_at(std::uint32_t cam, const glm::vec2& texel,
                            glm::vec3& out) const noexcept {
  const std::size_t base = std::size_t{cam} * res_ * res_;
  const std::uint8_t* map = colour_ + base * 3;
  glm::vec3 sum(0.0f);
  // Background texels are left out: they would darken the silhouettes.
  const float weight =
      for_each_object_texel(depth_ + base, res_, texel, [&](std::size_t t, float w) {
        sum += w * glm::vec3(map[t * 3], map[t * 3 + 1], map[t * 3 + 2]);
      });
  if (weight <= 1e-6f) {
    return false;
  }
  out = sum / (weight * 255.0f);
  return true;
}

CpuRenderer::Sample CpuRenderer::probe(std::uint32_t cam, const glm::vec3& x) const noexcept {
  const Camera& c = cameras_[cam];
  const glm::vec3 v = x - c.position;
  Sample s{};
  s.distance = glm::length(v);
  const glm::vec3 local = c.to_camera * (v / s.distance);
  s.covered = map_.covers(local);
  if (!s.covered) {
    s.depth = kInfinity;
    return s;
  }
  s.texel = map_.to_uv(local) * static_cast<float>(res_);
  s.depth = depth_at(cam, s.texel);
  return s;
}

CpuRenderer::Hit CpuRenderer::shade(const SphericalHit& cams, const glm::vec3& x,
                                    bool check_depth) const noexcept {
  const float discard = settings_.tolerance * settings_.discard_factor * info_.object_radius;
  Hit h{glm::vec3(0.0f), x, false};
  float total = 0.0f;
  for (std::size_t k = 0; k < 3; ++k) {
    const float w = cams.weights[k];
    if (w <= 0.0f) {
      continue;
    }
    const Sample s = probe(cams.vertices[k], x);
    if (!s.covered || (check_depth && !(std::abs(s.depth - s.distance) <= discard))) {
      continue;  // this camera sees another surface here (occlusion, silhouette)
    }
    glm::vec3 c;
    if (!colour_at(cams.vertices[k], s.texel, c)) {
      continue;
    }
    h.colour += w * c;
    total += w;
  }
  if (total > 0.0f) {
    h.colour /= total;
    h.found = true;
  }
  return h;
}

CpuRenderer::Hit CpuRenderer::trace(const glm::vec3& o, const glm::vec3& d,
                                    RenderMode mode) const noexcept {
  const Hit miss{glm::vec3(0.0f), glm::vec3(0.0f), false};
  // The ray's span inside the object's bounding sphere.
  const glm::vec3 oc = o - info_.centre;
  const float b = glm::dot(oc, d);
  const float oc2 = glm::dot(oc, oc);
  const float disc = b * b - (oc2 - info_.object_radius * info_.object_radius);
  if (disc <= 0.0f) {
    return miss;
  }
  const float root = std::sqrt(disc);
  const float t_exit = -b + root;
  if (t_exit <= 0.0f) {
    return miss;
  }
  const float t_enter = std::max(-b - root, 0.0f);
  // The cameras: the camera-sphere triangle where the ray's line enters the camera sphere.
  const float disc_cam = b * b - (oc2 - info_.camera_radius * info_.camera_radius);
  const float t_cam = -b - std::sqrt(std::max(disc_cam, 0.0f));
  const SphericalHit cams = sphere_.locate(oc + t_cam * d);

  if (mode == RenderMode::naive) {
    return shade(cams, o + t_enter * d, false);
  }
  const float tol = settings_.tolerance * info_.object_radius;
  const float step =
      settings_.step * info_.object_radius * (mode == RenderMode::fast ? kFastStepFactor : 1.0f);
  // Per camera, the residual e = seen depth - distance: > 0 before the surface it sees,
  // 0 on it, < 0 behind it.
  float previous[3] = {kInfinity, kInfinity, kInfinity};
  float t_previous = t_enter;
  for (float t = t_enter; t <= t_exit + step; t += step) {
    const float tc = std::min(t, t_exit);
    const glm::vec3 x = o + tc * d;
    for (std::size_t k = 0; k < 3; ++k) {
      if (cams.weights[k] <= 0.0f) {
        continue;
      }
      const Sample s = probe(cams.vertices[k], x);
      const float e = s.depth - s.distance;
      if (mode == RenderMode::paper) {
        if (std::abs(e) <= tol) {
          const Hit h = shade(cams, x, true);
          if (h.found) {
            return h;
          }
        }
        continue;
      }
      // fast: a sample on the surface is taken as it is; otherwise a sign change between
      // two samples brackets the surface of camera k.
      if (std::abs(e) <= tol) {
        const Hit h = shade(cams, x, true);
        if (h.found) {
          return h;
        }
      } else if (e < 0.0f && previous[k] > 0.0f && tc > t_enter) {
        float lo = t_previous;
        float hi = tc;
        for (int i = 0; i < kBisections; ++i) {
          const float mid = 0.5f * (lo + hi);
          const Sample m = probe(cams.vertices[k], o + mid * d);
          (m.depth - m.distance > 0.0f ? lo : hi) = mid;
        }
        const float t_hit = 0.5f * (lo + hi);
        const Sample at = probe(cams.vertices[k], o + t_hit * d);
        if (std::abs(at.depth - at.distance) <= tol) {
          const Hit h = shade(cams, o + t_hit * d, true);
          if (h.found) {
            return h;
          }
        }
      }
      previous[k] = e;
    }
    t_previous = tc;
    if (tc >= t_exit) {
      break;
    }
  }
  return miss;
}

expected<void, Error> CpuRenderer::render(const Intrinsics& k, const Pose& pose, RenderMode mode,
                                          const ViewBuffers& out) const noexcept {
  const std::size_t n = k.pixels();
  if (!k.valid() || (!out.rgb.empty() && out.rgb.size() != n * 3) ||
      (!out.depth.empty() && out.depth.size() != n) ||
      (!out.mask.empty() && out.mask.size() != n)) {
    return unexpected(Error::invalid_argument);
  }
  if (pool_) {
    pool_->run({this, &k, &pose, mode, &out});
  } else {
    render_rows(k, pose, mode, out, 0, 1);
  }
  return {};
}

void CpuRenderer::render_rows(const Intrinsics& k, const Pose& pose, RenderMode mode,
                              const ViewBuffers& out, std::uint32_t first,
                              std::uint32_t stride) const noexcept {
  const glm::mat3 to_model = glm::transpose(pose.rotation);
  const glm::vec3 origin = pose.camera_centre();
  for (std::uint32_t y = first; y < k.height; y += stride) {
    for (std::uint32_t x = 0; x < k.width; ++x) {
      const std::size_t i = std::size_t{y} * k.width + x;
      const glm::vec3 d_cam((static_cast<float>(x) + 0.5f - k.cx) / k.fx,
                            (static_cast<float>(y) + 0.5f - k.cy) / k.fy, 1.0f);
      const glm::vec3 d = glm::normalize(to_model * d_cam);
      const Hit h = trace(origin, d, mode);
      if (!out.rgb.empty()) {
        out.rgb[i * 3 + 0] = to_u8(h.colour.r);
        out.rgb[i * 3 + 1] = to_u8(h.colour.g);
        out.rgb[i * 3 + 2] = to_u8(h.colour.b);
      }
      if (!out.depth.empty()) {
        out.depth[i] = h.found ? (pose.rotation * h.point + pose.translation).z : 0.0f;
      }
      if (!out.mask.empty()) {
        out.mask[i] = h.found ? 255 : 0;
      }
    }
  }
}

}  // namespace lfr::lf
