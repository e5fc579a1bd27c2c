#include "lfr/recog/offline/object_trainer.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <numbers>
#include <set>

#include <glm/geometric.hpp>

#include "lfr/lf/render/cpu_renderer.hpp"
#include "lfr/lf/render/prepared_light_field.hpp"
#include "lfr/lf/render/view_image.hpp"
#include "lfr/platform/worker_pool.hpp"
#include "lfr/recog/luma.hpp"
#include "lfr/recog/sift/sift.hpp"

namespace lfr::recog {
namespace {

// The bounding sphere's silhouette fills this share of the view's side: a margin so that
// SIFT's windows at the outline still see some background, as a crop of a camera frame does.
constexpr float kFill = 0.85f;
// Keypoints closer than this to the silhouette are dropped: their descriptors mostly see the
// (rendered: black) background, which a camera frame replaces with clutter.
constexpr int kEdgeMargin = 2;
// A keypoint's 3D point is kept only where the depth around it is complete and smooth: a
// spread over its 3x3 neighbourhood below this share of the object's radius.
constexpr float kMaxDepthSpread = 0.1f;

struct Lane {
  std::unique_ptr<lf::CpuRenderer> renderer;
  Sift sift;
  lf::ViewImage image;
  std::vector<std::uint8_t> grey;
  std::vector<std::uint8_t> inner;  // the mask eroded by kEdgeMargin
};

struct ViewResult {
  DatabaseView view;
  std::vector<TrainingFeature> features;  // reserved before the batch: tasks do not allocate
  bool ok = false;
};

// Row-major index of (row, column) in an image n wide; both in range.
std::size_t index(int row, int column, int n) noexcept {
  return static_cast<std::size_t>(row) * static_cast<std::size_t>(n) +
         static_cast<std::size_t>(column);
}

bool valid_options(const TrainOptions& o) noexcept {
  return o.views >= 1 && o.views <= 0xFFFF && o.view_size >= 32 && o.view_size <= 2048 &&
         o.features_per_view >= 1 && o.threads >= 1 && o.threads <= 64;
}

// The camera `distance` from the centre along `direction`, looking at it, in a square image
// the bounding sphere fills to kFill.
DatabaseView view_pose(const lf::LightFieldInfo& info, const glm::vec3& direction,
                       std::uint32_t size) noexcept {
  const float distance = info.camera_radius;
  DatabaseView v;
  v.pose = lf::Pose::look_at(info.centre + distance * direction, info.centre,
                             glm::vec3(0.0f, 1.0f, 0.0f));
  const float half_angle = std::asin(std::min(info.object_radius / distance, 0.99f));
  const float f = 0.5f * kFill * static_cast<float>(size) / std::tan(half_angle);
  // Edge coordinates, as the renderers project: the image's centre is size / 2.
  v.k = {f, f, 0.5f * static_cast<float>(size), 0.5f * static_cast<float>(size), size, size};
  return v;
}

void to_grey(const std::vector<std::uint8_t>& rgb, std::vector<std::uint8_t>& grey) noexcept {
  for (std::size_t i = 0; i < grey.size(); ++i) {
    grey[i] = luma(&rgb[3 * i]);
  }
}

// inner = mask eroded by a (2 kEdgeMargin + 1)^2 square.
void erode(const std::vector<std::uint8_t>& mask, std::uint32_t size,
           std::vector<std::uint8_t>& inner) noexcept {
  const int n = static_cast<int>(size);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      bool all = true;
      for (int dy = -kEdgeMargin; dy <= kEdgeMargin && all; ++dy) {
        for (int dx = -kEdgeMargin; dx <= kEdgeMargin && all; ++dx) {
          const int u = x + dx;
          const int w = y + dy;
          all = u >= 0 && w >= 0 && u < n && w < n && mask[index(w, u, n)] != 0;
        }
      }
      inner[index(y, x, n)] = all ? 255 : 0;
    }
  }
}

// The model point under image position (x, y), when the depth there is trustworthy.
bool point_under(const lf::ViewImage& image, const DatabaseView& v, float x, float y, float radius,
                 glm::vec3& point) noexcept {
  const int n = static_cast<int>(v.k.width);
  const int px = static_cast<int>(std::lround(x));
  const int py = static_cast<int>(std::lround(y));
  if (px < 1 || py < 1 || px > n - 2 || py > n - 2) {
    return false;
  }
  float lo = INFINITY;
  float hi = 0.0f;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const float d = image.depth[index(py + dy, px + dx, n)];
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
  }
  if (!(lo > 0.0f) || hi - lo > kMaxDepthSpread * radius) {
    return false;
  }
  // Bilinear depth at the keypoint: its neighbourhood is smooth, so interpolation is sound.
  const int x0 = std::clamp(static_cast<int>(std::floor(x)), 0, n - 2);
  const int y0 = std::clamp(static_cast<int>(std::floor(y)), 0, n - 2);
  const float fx = std::clamp(x - static_cast<float>(x0), 0.0f, 1.0f);
  const float fy = std::clamp(y - static_cast<float>(y0), 0.0f, 1.0f);
  const auto at = [&](int u, int w) { return image.depth[index(w, u, n)]; };
  const float z = (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x0 + 1, y0)) +
                  fy * ((1 - fx) * at(x0, y0 + 1) + fx * at(x0 + 1, y0 + 1));
  if (!(z > 0.0f)) {
    return false;
  }
  // SIFT's positions put pixel i's centre at i; the renderers' rays at i + 0.5.
  const glm::vec3 cam((x + 0.5f - v.k.cx) / v.k.fx * z, (y + 0.5f - v.k.cy) / v.k.fy * z, z);
  point = glm::transpose(v.pose.rotation) * (cam - v.pose.translation);
  return true;
}

void train_view(Lane& lane, const lf::LightFieldInfo& info, ViewResult& out) noexcept {
  DatabaseView& v = out.view;
  if (!lane.renderer->render(v.k, v.pose, lf::RenderMode::fast, lane.image.buffers())) {
    return;
  }
  const std::uint32_t n = v.k.width;
  auto histogram = ColourHistogram::compute(lane.image.rgb.data(), n, n, std::size_t{n} * 3);
  if (!histogram) {
    return;
  }
  v.histogram = *histogram;
  to_grey(lane.image.rgb, lane.grey);
  erode(lane.image.mask, n, lane.inner);
  auto stats = lane.sift.extract(GreyView<std::uint8_t>{lane.grey.data(), n, n, n},
                                 GreyView<std::uint8_t>{lane.inner.data(), n, n, n});
  if (!stats) {
    return;
  }
  const auto keypoints = lane.sift.keypoints();
  const auto descriptors = lane.sift.descriptors();
  for (std::size_t i = 0; i < keypoints.size(); ++i) {
    TrainingFeature f;
    f.class_id = v.class_id;
    f.view_id = v.view_id;
    f.keypoint = keypoints[i];
    f.descriptor = descriptors[i];
    f.has_point =
        point_under(lane.image, v, f.keypoint.x, f.keypoint.y, info.object_radius, f.point);
    out.features.push_back(f);  // within the reserved capacity
  }
  out.ok = true;
}

expected<std::vector<Lane>, Error> make_lanes(const TrainOptions& options) {
  std::vector<Lane> lanes;
  for (unsigned i = 0; i < options.threads; ++i) {
    auto sift = Sift::create(options.view_size, options.view_size, options.features_per_view);
    if (!sift) {
      return unexpected(sift.error());
    }
    const std::size_t pixels = std::size_t{options.view_size} * options.view_size;
    lanes.push_back(Lane{nullptr, std::move(*sift), lf::ViewImage(pixels),
                         std::vector<std::uint8_t>(pixels), std::vector<std::uint8_t>(pixels)});
  }
  return lanes;
}

expected<std::vector<DatabaseObject>, Error> object_entries(
    std::span<const TrainingObject> objects) {
  std::vector<DatabaseObject> out;
  std::set<std::string> names;
  for (const TrainingObject& o : objects) {
    if (o.light_field == nullptr) {
      return unexpected(Error::invalid_input);
    }
    const lf::LightFieldInfo& info = o.light_field->info();
    DatabaseObject d;
    d.name = o.name.empty() ? std::string(info.object_name()) : o.name;
    d.light_field_id = o.light_field->identity();
    d.radius = info.object_radius;
    d.centre = info.centre;
    if (d.name.empty() || d.name.size() >= kObjectNameCapacity || !names.insert(d.name).second) {
      return unexpected(Error::invalid_input);
    }
    out.push_back(std::move(d));
  }
  return out;
}

}  // namespace

std::vector<glm::vec3> fibonacci_directions(std::uint32_t n) {
  std::vector<glm::vec3> out;
  out.reserve(n);
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));  // radians between points
  for (std::uint32_t i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n;  // equal-area bands
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double a = golden * i;
    out.emplace_back(static_cast<float>(r * std::cos(a)), static_cast<float>(z),
                     static_cast<float>(r * std::sin(a)));
  }
  return out;
}

expected<ObjectDatabase, Error> train_objects(std::span<const TrainingObject> objects,
                                              const TrainOptions& options,
                                              const TrainProgress& progress) {
  if (objects.empty() || objects.size() > 0xFFFF || !valid_options(options)) {
    return unexpected(Error::invalid_input);
  }
  auto entries = object_entries(objects);
  if (!entries) {
    return unexpected(entries.error());
  }
  auto lanes = make_lanes(options);
  if (!lanes) {
    return unexpected(lanes.error());
  }
  auto pool = WorkerPool::create(options.threads, "lfr-train");
  if (!pool) {
    return unexpected(Error::threads_unavailable);
  }
  const std::vector<glm::vec3> directions = fibonacci_directions(options.views);
  const std::size_t total = objects.size() * directions.size();
  std::atomic<std::size_t> done{0};
  std::vector<DatabaseView> views;
  std::vector<TrainingFeature> features;
  for (std::size_t c = 0; c < objects.size(); ++c) {
    const lf::LightFieldFile& file = *objects[c].light_field;
    lf::RenderSettings settings;
    settings.warp = false;  // its views are rendered `fast`
    auto prepared = lf::PreparedLightField::create(file, settings);
    if (!prepared) {
      return unexpected(Error::invalid_input);
    }
    for (Lane& lane : *lanes) {
      auto renderer = lf::CpuRenderer::create(*prepared);
      if (!renderer) {
        return unexpected(Error::invalid_input);
      }
      lane.renderer = std::make_unique<lf::CpuRenderer>(std::move(*renderer));
    }
    std::vector<ViewResult> results(directions.size());
    for (std::size_t i = 0; i < results.size(); ++i) {
      results[i].view = view_pose(file.info(), directions[i], options.view_size);
      results[i].view.class_id = static_cast<std::uint16_t>(c);
      results[i].view.view_id = static_cast<std::uint16_t>(i);
      results[i].features.reserve(options.features_per_view);
    }
    auto body = [&](std::size_t i, std::size_t lane) noexcept {
      train_view((*lanes)[lane], file.info(), results[i]);
      const std::size_t now = done.fetch_add(1) + 1;
      if (lane == 0 && progress) {
        progress(now, total);
      }
    };
    (*pool)->run(results.size(), body);
    for (ViewResult& r : results) {
      if (!r.ok) {
        return unexpected(Error::invalid_input);
      }
      views.push_back(r.view);
      features.insert(features.end(), r.features.begin(), r.features.end());
    }
  }
  if (progress) {
    progress(total, total);
  }
  return ObjectDatabase::create(std::move(*entries), std::move(views), features);
}

}  // namespace lfr::recog
