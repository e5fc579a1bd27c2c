#include "pose_scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "split_mix.hpp"

namespace lfr::tools {

// A photograph, RGB, at least as large as the frame in both directions (so any crop of the
// frame's size fits in it).
struct PoseSceneGenerator::Photo {
  cv::Mat rgb;
};

namespace {

// Lighting: gain, gamma and per-channel colour cast drawn uniformly from these ranges.
constexpr float kMinGain = 0.6f;
constexpr float kMaxGain = 1.4f;
constexpr float kMinGamma = 0.7f;
constexpr float kMaxGamma = 1.4f;
constexpr float kColourCast = 0.15f;
// Sensor noise: RGB sigma in 8-bit levels; depth sigma in metres per metre^2 of depth.
constexpr double kRgbSigma = 3.0;
constexpr float kDepthSigmaPerZ2 = 1e-3f;
constexpr float kDepthDropout = 0.01f;
// A step in depth larger than this fraction of the farther depth is a discontinuity.
constexpr float kDiscontinuity = 0.05f;
// The background plane (clutter with depth): this many object distances away, its normal
// tilted up to this far from the optical axis, and never nearer than the object's back.
constexpr float kMinPlaneFactor = 1.5f;
constexpr float kMaxPlaneFactor = 3.0f;
constexpr float kMaxPlaneTiltRad = 25.0f * std::numbers::pi_v<float> / 180.0f;
constexpr float kPlaneBehindObject = 1.05f;
// Background crops: this fraction of the largest crop of the frame's shape, at least.
constexpr float kMinCropScale = 0.5f;
// Occluders: placed until the covered fraction is within this of the target; each one's
// area is the remaining need times a factor from this range (it overlaps the object only
// in part), halved while it would overshoot. Each is nearer than the one before.
constexpr float kOcclusionTolerance = 0.02f;
constexpr float kMinOccluderArea = 1.0f;
constexpr float kMaxOccluderArea = 1.8f;
constexpr float kOccluderShrink = 0.5f;
constexpr float kMinOccluderAspect = 0.3f;
constexpr float kMaxOccluderAspect = 3.0f;
constexpr int kMaxOccluderAttempts = 300;
constexpr float kMinOccluderDepth = 0.85f;  // of the previous occluder's (first: object's) z
constexpr float kMaxOccluderDepth = 0.97f;
constexpr float kMinOccluderPixels = 4.0f;
// Rejection sampling of the object's place in the frame.
constexpr int kMaxPlacementAttempts = 10000;
constexpr float kMaxOcclusion = 0.9f;
// Where placement falls back to (create() checks the sphere fits there).
constexpr glm::vec3 kOpticalAxis{0.0f, 0.0f, 1.0f};
// Occluder shapes are cleared over their box grown by this much (drawing may round past it).
constexpr int kBoxPadding = 2;

// Random streams are SplitMix (split_mix.hpp): the same on every platform, which the
// standard library's distributions are not. A seed for OpenCV's generator (fast fills of noise
// images; also platform-independent).
cv::RNG cv_rng(SplitMix& s) {
  return cv::RNG(s.bits() | 1U);
}

// Each ingredient of a scene draws from its own stream, so one can be switched off without
// changing the others.
enum class Ingredient : std::uint64_t { pose = 1, background, occluders, lighting, noise };

SplitMix ingredient_stream(std::uint64_t scene_seed, Ingredient which) {
  SplitMix mix(scene_seed ^ (static_cast<std::uint64_t>(which) * 0xd1b54a32d192ed03ULL));
  return SplitMix(mix.bits());
}

// Inward unit normals of the four planes through the camera centre that bound the pixel
// centres [0, width - 1] x [0, height - 1]: a sphere is inside the image when its centre
// is at least its radius inside all four.
std::array<glm::vec3, 4> frustum_normals(const lf::Intrinsics& k) {
  const float right = static_cast<float>(k.width - 1) - k.cx;
  const float bottom = static_cast<float>(k.height - 1) - k.cy;
  return {
      glm::normalize(glm::vec3(k.fx, 0.0f, k.cx)), glm::normalize(glm::vec3(-k.fx, 0.0f, right)),
      glm::normalize(glm::vec3(0.0f, k.fy, k.cy)), glm::normalize(glm::vec3(0.0f, -k.fy, bottom))};
}

bool sphere_in_frame(const std::array<glm::vec3, 4>& normals, const glm::vec3& centre,
                     float radius) {
  return std::all_of(normals.begin(), normals.end(),
                     [&](const glm::vec3& n) { return glm::dot(n, centre) >= radius; });
}

// A unit quaternion from four Gaussians is uniform on the sphere, so its rotation is
// uniform on SO(3).
glm::mat3 random_rotation(SplitMix& s) {
  const glm::quat q(s.gaussian(), s.gaussian(), s.gaussian(), s.gaussian());
  return glm::mat3_cast(glm::normalize(q));
}

// Rotation uniform; the sphere's centre at a uniform distance, seen through a pixel drawn
// uniformly among those where the whole sphere stays in the frame.
lf::Pose sample_pose(SplitMix& s, const lf::BoundingSphere& sphere, const SceneOptions& o,
                     const lf::Intrinsics& k) {
  lf::Pose pose;
  pose.rotation = random_rotation(s);
  const float distance = s.uniform(o.min_distance_radii, o.max_distance_radii) * sphere.radius;
  const auto normals = frustum_normals(k);
  glm::vec3 centre = distance * kOpticalAxis;  // fits: create() checked
  for (int attempt = 0; attempt < kMaxPlacementAttempts; ++attempt) {
    const float u = s.uniform(0.0f, static_cast<float>(k.width - 1));
    const float v = s.uniform(0.0f, static_cast<float>(k.height - 1));
    const glm::vec3 c =
        distance * glm::normalize(glm::vec3((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0f));
    if (sphere_in_frame(normals, c, sphere.radius)) {
      centre = c;
      break;
    }
  }
  pose.translation = centre - pose.rotation * sphere.centre;
  return pose;
}

std::array<int, 4> bounding_box(const cv::Mat& mask) {
  std::vector<cv::Point> points;
  cv::findNonZero(mask, points);
  if (points.empty()) {
    return {0, 0, 0, 0};
  }
  const cv::Rect r = cv::boundingRect(points);
  return {r.x, r.y, r.width, r.height};
}

// A random crop of the frame's shape (at least kMinCropScale of the largest), maybe
// mirrored, resized to the frame.
cv::Mat background_crop(SplitMix& s, const cv::Mat& photo, cv::Size frame) {
  const double aspect = static_cast<double>(frame.width) / frame.height;
  const double largest_w = std::min<double>(photo.cols, photo.rows * aspect);
  const double w = largest_w * s.uniform(kMinCropScale, 1.0f);
  const int cw = std::max(1, static_cast<int>(w));
  const int ch = std::clamp(static_cast<int>(w / aspect), 1, photo.rows);
  const int x = s.offset(photo.cols - cw);
  const int y = s.offset(photo.rows - ch);
  cv::Mat out;
  cv::resize(photo(cv::Rect(x, y, cw, ch)), out, frame, 0, 0,
             cw > frame.width ? cv::INTER_AREA : cv::INTER_LINEAR);
  if (s.coin()) {
    cv::flip(out, out, 1);
  }
  return out;
}

// A plane 1.5 .. 3 object distances away, tilted at random, behind the object everywhere.
void background_depth(SplitMix& s, cv::Mat& depth, const cv::Mat& object, const lf::Intrinsics& k,
                      float distance, float radius) {
  const float tilt = s.uniform(0.0f, kMaxPlaneTiltRad);
  const float azimuth = s.uniform(0.0f, 2.0f * std::numbers::pi_v<float>);
  const glm::vec3 n(std::sin(tilt) * std::cos(azimuth), std::sin(tilt) * std::sin(azimuth),
                    std::cos(tilt));
  // Plane n . X = n . (0, 0, z0); along the ray (x', y', 1) its z is that over n . ray.
  const float offset = n.z * distance * s.uniform(kMinPlaneFactor, kMaxPlaneFactor);
  const float nearest = (distance + radius) * kPlaneBehindObject;
  for (int y = 0; y < depth.rows; ++y) {
    auto* row = depth.ptr<float>(y);
    const auto* inside = object.ptr<std::uint8_t>(y);
    const float ry = (static_cast<float>(y) - k.cy) / k.fy;
    for (int x = 0; x < depth.cols; ++x) {
      if (inside[x] == 0) {
        const float rx = (static_cast<float>(x) - k.cx) / k.fx;
        row[x] = std::max(nearest, offset / (n.x * rx + n.y * ry + n.z));
      }
    }
  }
}

// The frame being made: OpenCV headers over the scene's buffers.
struct Frame {
  cv::Mat rgb;     // CV_8UC3
  cv::Mat depth;   // CV_32F, always rendered (occluders and the background plane need it)
  cv::Mat mask;    // CV_8U, the visible object
  cv::Mat object;  // CV_8U, the full silhouette
};

struct Occluder {
  cv::RotatedRect shape;
  bool ellipse = false;
};

Occluder random_occluder(SplitMix& s, const std::vector<cv::Point>& object_pixels, float area) {
  const cv::Point at = object_pixels[s.index(object_pixels.size())];
  const float aspect = s.uniform(kMinOccluderAspect, kMaxOccluderAspect);
  const bool ellipse = s.coin();
  // Equal areas: a w x h rectangle, or an ellipse whose axes are w and h.
  const float w = std::sqrt(area * aspect * (ellipse ? 4.0f / std::numbers::pi_v<float> : 1.0f));
  const float h = w / aspect;
  return {cv::RotatedRect(cv::Point2f(static_cast<float>(at.x), static_cast<float>(at.y)),
                          cv::Size2f(w, h), s.uniform(0.0f, 180.0f)),
          ellipse};
}

void draw_occluder(cv::Mat& canvas, const Occluder& o) {
  if (o.ellipse) {
    cv::ellipse(canvas, o.shape, cv::Scalar(255), cv::FILLED);
    return;
  }
  std::array<cv::Point2f, 4> corners;
  o.shape.points(corners.data());
  std::array<cv::Point, 4> points;
  std::transform(corners.begin(), corners.end(), points.begin(),
                 [](const cv::Point2f& p) { return cv::Point(cvRound(p.x), cvRound(p.y)); });
  cv::fillConvexPoly(canvas, points.data(), static_cast<int>(points.size()), cv::Scalar(255));
}

// An occluder's look: a flat random colour, or a patch of a photograph.
void paint_occluder(SplitMix& s, Frame& f, const cv::Mat& shape, cv::Rect box,
                    const std::vector<PoseSceneGenerator::Photo>& photos) {
  if (photos.empty() || s.coin()) {
    const cv::Scalar colour(static_cast<double>(s.index(256)), static_cast<double>(s.index(256)),
                            static_cast<double>(s.index(256)));
    f.rgb(box).setTo(colour, shape(box));
    return;
  }
  const cv::Mat& photo = photos[s.index(photos.size())].rgb;
  const int x = s.offset(photo.cols - box.width);
  const int y = s.offset(photo.rows - box.height);
  photo(cv::Rect(x, y, box.width, box.height)).copyTo(f.rgb(box), shape(box));
}

// Occluders over the object until about `target` of its pixels are covered; returns the
// fraction covered. Each is a fronto-parallel shape nearer than everything behind it.
float occlude(SplitMix& s, Frame& f, float target,
              const std::vector<PoseSceneGenerator::Photo>& photos) {
  std::vector<cv::Point> object_pixels;
  cv::findNonZero(f.object, object_pixels);
  const auto total = static_cast<float>(object_pixels.size());
  if (object_pixels.empty() || target <= 0.0f) {
    return 0.0f;
  }
  double nearest = 0.0;
  cv::minMaxLoc(f.depth, &nearest, nullptr, nullptr, nullptr, f.object);
  auto z = static_cast<float>(nearest);
  const cv::Rect frame(0, 0, f.rgb.cols, f.rgb.rows);
  cv::Mat shape = cv::Mat::zeros(f.rgb.size(), CV_8U);
  float covered = 0.0f;
  float area = 0.0f;
  for (int attempt = 0; attempt < kMaxOccluderAttempts; ++attempt) {
    const float need = target * total - covered;
    if (need <= kOcclusionTolerance * total) {
      break;
    }
    // A fresh occluder after each accepted one, a smaller one after each overshoot.
    area = area > 0.0f ? area : need * s.uniform(kMinOccluderArea, kMaxOccluderArea);
    area = std::max(area, kMinOccluderPixels);
    const Occluder o = random_occluder(s, object_pixels, area);
    const cv::Rect box = (o.shape.boundingRect() + cv::Size(2 * kBoxPadding, 2 * kBoxPadding) -
                          cv::Point(kBoxPadding, kBoxPadding)) &
                         frame;
    if (box.empty()) {
      continue;
    }
    draw_occluder(shape, o);
    const cv::Mat gained = shape(box) & f.mask(box);
    const auto gain = static_cast<float>(cv::countNonZero(gained));
    if (covered + gain > (target + kOcclusionTolerance) * total) {
      area *= kOccluderShrink;
    } else if (gain > 0.0f) {
      paint_occluder(s, f, shape, box, photos);
      z *= s.uniform(kMinOccluderDepth, kMaxOccluderDepth);
      f.depth(box).setTo(cv::Scalar(z), shape(box));
      f.mask(box).setTo(cv::Scalar(0), shape(box));
      covered += gain;
      area = 0.0f;
    }
    shape(box).setTo(cv::Scalar(0));
  }
  return covered / total;
}

// Gain, gamma and a colour cast, as one lookup table per channel.
void relight(SplitMix& s, cv::Mat& rgb) {
  const float gain = s.uniform(kMinGain, kMaxGain);
  const float gamma = s.uniform(kMinGamma, kMaxGamma);
  std::array<float, 3> cast{};
  for (float& c : cast) {
    c = gain * s.uniform(1.0f - kColourCast, 1.0f + kColourCast);
  }
  cv::Mat lut(1, 256, CV_8UC3);
  for (int i = 0; i < 256; ++i) {
    const float level = std::pow(static_cast<float>(i) / 255.0f, gamma) * 255.0f;
    for (int c = 0; c < 3; ++c) {
      lut.at<cv::Vec3b>(0, i)[c] =
          cv::saturate_cast<std::uint8_t>(level * cast[static_cast<std::size_t>(c)]);
    }
  }
  cv::LUT(rgb, lut, rgb);
}

void add_rgb_noise(SplitMix& s, cv::Mat& rgb) {
  cv::Mat noisy;
  rgb.convertTo(noisy, CV_32FC3);
  cv::Mat noise(rgb.size(), CV_32FC3);
  cv::RNG rng = cv_rng(s);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, kRgbSigma);
  noisy += noise;
  noisy.convertTo(rgb, CV_8UC3);  // rounds and saturates
}

// Far sides of depth discontinuities, on the clean depth: 255 where a valid 4-neighbour is
// nearer by more than kDiscontinuity of this pixel's depth.
std::vector<std::uint8_t> discontinuity_band(std::span<const float> depth, std::uint32_t width,
                                             std::uint32_t height) {
  std::vector<std::uint8_t> band(depth.size(), 0);
  const auto far_side = [&](std::size_t i, std::size_t j) {
    return depth[j] > 0.0f && depth[i] - depth[j] > kDiscontinuity * depth[i];
  };
  for (std::uint32_t y = 0; y < height; ++y) {
    for (std::uint32_t x = 0; x < width; ++x) {
      const std::size_t i = std::size_t{y} * width + x;
      if (depth[i] <= 0.0f) {
        continue;
      }
      const bool edge = (x > 0 && far_side(i, i - 1)) || (x + 1 < width && far_side(i, i + 1)) ||
                        (y > 0 && far_side(i, i - width)) ||
                        (y + 1 < height && far_side(i, i + width));
      band[i] = edge ? 255 : 0;
    }
  }
  return band;
}

expected<std::vector<PoseSceneGenerator::Photo>, std::string> load_photos(
    const std::vector<std::string>& paths, cv::Size frame) {
  std::vector<PoseSceneGenerator::Photo> photos;
  for (const std::string& path : paths) {
    cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
    if (bgr.empty()) {
      return unexpected("cannot read background photograph " + path);
    }
    PoseSceneGenerator::Photo p;
    cv::cvtColor(bgr, p.rgb, cv::COLOR_BGR2RGB);
    // Grown (never shrunk) to cover the frame, so that frame-sized patches fit.
    const double grow = std::max({1.0, static_cast<double>(frame.width) / p.rgb.cols,
                                  static_cast<double>(frame.height) / p.rgb.rows});
    if (grow > 1.0) {
      cv::resize(p.rgb, p.rgb,
                 cv::Size(std::max(frame.width, static_cast<int>(std::ceil(p.rgb.cols * grow))),
                          std::max(frame.height, static_cast<int>(std::ceil(p.rgb.rows * grow)))),
                 0, 0, cv::INTER_LINEAR);
    }
    photos.push_back(std::move(p));
  }
  return photos;
}

expected<void, std::string> check_options(const std::vector<SceneObject>& objects,
                                          const std::vector<std::string>& backgrounds,
                                          const SceneOptions& o, const lf::Intrinsics& k) {
  if (objects.empty()) {
    return unexpected(std::string("no objects to draw"));
  }
  if (objects.size() > 65536) {
    return unexpected(std::string("more objects than a 16-bit class id can name"));
  }
  if (!k.valid()) {
    return unexpected(std::string("invalid camera intrinsics or frame size"));
  }
  if (!(o.min_distance_radii > 0.0f && o.min_distance_radii <= o.max_distance_radii)) {
    return unexpected(std::string("distances must satisfy 0 < min <= max"));
  }
  if (!(o.occlusion >= 0.0f && o.occlusion <= kMaxOcclusion)) {
    return unexpected(std::string("occlusion must be within 0 .. 0.9"));
  }
  if (o.clutter && backgrounds.empty()) {
    return unexpected(std::string("clutter needs at least one background photograph"));
  }
  for (const SceneObject& object : objects) {
    if (!object.mesh.is_consistent() || !(object.sphere.radius > 0.0f)) {
      return unexpected("object " + object.name + ": inconsistent mesh or empty bounding sphere");
    }
  }
  // The sphere fits along the optical axis at the minimum distance, so placement can
  // always fall back to it.
  if (!sphere_in_frame(frustum_normals(k), o.min_distance_radii * kOpticalAxis, 1.0f)) {
    return unexpected(
        std::string("the minimum distance is too near for the object to fit in "
                    "the frame"));
  }
  return {};
}

}  // namespace

PoseSceneGenerator::PoseSceneGenerator(std::unique_ptr<std::vector<SceneObject>> objects,
                                       std::vector<Photo> photos, const SceneOptions& options)
    : objects_(std::move(objects)), photos_(std::move(photos)), options_(options) {}
PoseSceneGenerator::PoseSceneGenerator(PoseSceneGenerator&&) noexcept = default;
PoseSceneGenerator& PoseSceneGenerator::operator=(PoseSceneGenerator&&) noexcept = default;
PoseSceneGenerator::~PoseSceneGenerator() = default;

expected<PoseSceneGenerator, std::string> PoseSceneGenerator::create(
    std::vector<SceneObject> objects, const std::vector<std::string>& backgrounds,
    const SceneOptions& options) {
  SceneOptions o = options;
  o.k.width = o.width;
  o.k.height = o.height;
  if (auto ok = check_options(objects, backgrounds, o, o.k); !ok) {
    return unexpected(ok.error());
  }
  auto photos =
      load_photos(backgrounds, cv::Size(static_cast<int>(o.width), static_cast<int>(o.height)));
  if (!photos) {
    return unexpected(photos.error());
  }
  PoseSceneGenerator g(std::make_unique<std::vector<SceneObject>>(std::move(objects)),
                       std::move(*photos), o);
  for (const SceneObject& object : *g.objects_) {
    auto r = lf::MeshRasteriser::create(object.mesh, o.width, o.height);
    if (!r) {
      return unexpected("object " + object.name + ": " + std::string(lf::message(r.error())));
    }
    g.rasterisers_.push_back(std::move(*r));
  }
  return g;
}

expected<PoseScene, std::string> PoseSceneGenerator::next() {
  const std::uint64_t seed = SplitMix(options_.seed + index_ * kSplitMixGolden).bits();
  ++index_;
  const lf::Intrinsics& k = options_.k;
  PoseScene scene;
  scene.k = k;
  SplitMix pose_stream = ingredient_stream(seed, Ingredient::pose);
  scene.class_id = static_cast<std::uint16_t>(pose_stream.index(objects_->size()));
  const SceneObject& object = (*objects_)[scene.class_id];
  scene.truth = sample_pose(pose_stream, object.sphere, options_, k);

  scene.rgb.resize(k.pixels() * 3);
  scene.depth.resize(k.pixels());
  scene.mask.resize(k.pixels());
  if (auto ok =
          rasterisers_[scene.class_id].render(k, scene.truth, {scene.rgb, scene.depth, scene.mask});
      !ok) {
    return unexpected("rendering " + object.name + ": " + std::string(lf::message(ok.error())));
  }
  const int w = static_cast<int>(k.width);
  const int h = static_cast<int>(k.height);
  Frame f{cv::Mat(h, w, CV_8UC3, scene.rgb.data()), cv::Mat(h, w, CV_32F, scene.depth.data()),
          cv::Mat(h, w, CV_8U, scene.mask.data()), cv::Mat()};
  f.object = f.mask.clone();
  scene.roi = bounding_box(f.object);

  if (options_.clutter) {
    SplitMix s = ingredient_stream(seed, Ingredient::background);
    const cv::Mat& photo = photos_[s.index(photos_.size())].rgb;
    background_crop(s, photo, f.rgb.size()).copyTo(f.rgb, f.object == 0);
    if (options_.depth) {
      const glm::vec3 centre =
          scene.truth.rotation * object.sphere.centre + scene.truth.translation;
      background_depth(s, f.depth, f.object, k, glm::length(centre), object.sphere.radius);
    }
  }
  if (options_.occlusion > 0.0f) {
    SplitMix s = ingredient_stream(seed, Ingredient::occluders);
    scene.occluded_fraction = occlude(s, f, options_.occlusion, photos_);
  }
  if (options_.lighting) {
    SplitMix s = ingredient_stream(seed, Ingredient::lighting);
    relight(s, f.rgb);
  }
  if (options_.noise) {
    SplitMix s = ingredient_stream(seed, Ingredient::noise);
    add_rgb_noise(s, f.rgb);
    if (options_.depth) {
      add_depth_noise(scene.depth, k.width, k.height, s.bits());
    }
  }
  if (!options_.depth) {
    scene.depth = {};
  }
  return scene;
}

void add_depth_noise(std::span<float> depth, std::uint32_t width, std::uint32_t height,
                     std::uint64_t seed) {
  if (depth.size() != std::size_t{width} * height || depth.empty()) {
    return;
  }
  const std::vector<std::uint8_t> band = discontinuity_band(depth, width, height);
  cv::RNG rng(SplitMix(seed).bits() | 1U);
  cv::Mat gauss(static_cast<int>(height), static_cast<int>(width), CV_32F);
  rng.fill(gauss, cv::RNG::NORMAL, 0.0, 1.0);
  const auto* g = gauss.ptr<float>();
  for (std::size_t i = 0; i < depth.size(); ++i) {
    const float z = depth[i];
    const bool dropped = rng.uniform(0.0f, 1.0f) < kDepthDropout;
    if (z <= 0.0f || band[i] != 0 || dropped) {
      depth[i] = 0.0f;
      continue;
    }
    depth[i] = std::max(0.0f, z + kDepthSigmaPerZ2 * z * z * g[i]);
  }
}

}  // namespace lfr::tools
