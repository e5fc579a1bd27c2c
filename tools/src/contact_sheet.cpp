#include "contact_sheet.hpp"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <vector>

namespace lfr::tools {
namespace {

constexpr int kCaptionHeight = 22;
constexpr double kCaptionScale = 0.45;
constexpr int kCaptionMargin = 4;
constexpr int kCaptionDescent = 6;  // from the strip's bottom to the text's baseline
constexpr int kGap = 2;             // pixels between tiles
constexpr int kLineThickness = 2;
constexpr int kOutlinePoints = 72;
// Points nearer than this to the camera plane are not projected (metres).
constexpr float kMinZ = 1e-4f;

std::optional<cv::Point> project(const lf::Intrinsics& k, const glm::vec3& c) {
  if (c.z < kMinZ) {
    return std::nullopt;
  }
  return cv::Point(cvRound(k.fx * c.x / c.z + k.cx), cvRound(k.fy * c.y / c.z + k.cy));
}

cv::Scalar scalar(const Rgb& c) {
  return {static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2])};
}

// The sphere's outline: its circle of tangent points seen from the camera centre, which
// projects to the exact (elliptic) outline.
void draw_sphere_outline(cv::Mat& image, const lf::Intrinsics& k, const glm::vec3& c, float r,
                         const cv::Scalar& colour) {
  const float d = glm::length(c);
  if (d <= r) {
    return;  // the camera is inside the sphere
  }
  const glm::vec3 axis = c / d;
  const glm::vec3 centre = c * (1.0f - r * r / (d * d));
  const float ring = r * std::sqrt(1.0f - r * r / (d * d));
  const glm::vec3 helper = std::abs(axis.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  const glm::vec3 u = glm::normalize(glm::cross(axis, helper));
  const glm::vec3 v = glm::cross(axis, u);
  std::vector<cv::Point> outline;
  for (int i = 0; i < kOutlinePoints; ++i) {
    const float a = 2.0f * std::numbers::pi_v<float> * static_cast<float>(i) / kOutlinePoints;
    if (auto p = project(k, centre + ring * (std::cos(a) * u + std::sin(a) * v))) {
      outline.push_back(*p);
    }
  }
  if (!outline.empty()) {
    cv::polylines(image, outline, true, colour, kLineThickness, cv::LINE_AA);
  }
}

}  // namespace

expected<void, std::string> write_contact_sheet(const std::string& path,
                                                std::span<const ContactTile> tiles, int columns,
                                                int tile_width) {
  if (tiles.empty() || columns < 1 || tile_width < 1) {
    return unexpected(std::string("a contact sheet needs tiles, columns and a tile width"));
  }
  const ContactTile& first = tiles.front();
  if (first.width == 0 || first.height == 0) {
    return unexpected(std::string("contact sheet: empty first tile"));
  }
  const int tile_height = std::max(1, static_cast<int>(std::lround(static_cast<double>(tile_width) *
                                                                   first.height / first.width)));
  const int n = static_cast<int>(tiles.size());
  const int rows = (n + columns - 1) / columns;
  const int cell_w = tile_width + kGap;
  const int cell_h = tile_height + kCaptionHeight + kGap;
  cv::Mat sheet(rows * cell_h, std::min(n, columns) * cell_w, CV_8UC3, cv::Scalar::all(0));
  for (int i = 0; i < n; ++i) {
    const ContactTile& t = tiles[static_cast<std::size_t>(i)];
    if (t.width == 0 || t.height == 0 || t.rgb.size() != std::size_t{t.width} * t.height * 3) {
      return unexpected("contact sheet: tile " + std::to_string(i) + " has the wrong size");
    }
    // OpenCV wants a non-const pointer; the image is only read.
    const cv::Mat image(static_cast<int>(t.height), static_cast<int>(t.width), CV_8UC3,
                        const_cast<std::uint8_t*>(t.rgb.data()));  // NOLINT: read only
    const int x = (i % columns) * cell_w;
    const int y = (i / columns) * cell_h;
    cv::resize(image, sheet(cv::Rect(x, y, tile_width, tile_height)),
               cv::Size(tile_width, tile_height), 0, 0, cv::INTER_AREA);
    cv::putText(sheet, t.caption,
                cv::Point(x + kCaptionMargin, y + tile_height + kCaptionHeight - kCaptionDescent),
                cv::FONT_HERSHEY_SIMPLEX, kCaptionScale, cv::Scalar::all(255), 1, cv::LINE_AA);
  }
  cv::Mat bgr;
  cv::cvtColor(sheet, bgr, cv::COLOR_RGB2BGR);
  bool written = false;
  try {
    written = cv::imwrite(path, bgr);
  } catch (const cv::Exception& e) {
    return unexpected("cannot write " + path + ": " + e.what());
  }
  if (!written) {
    return unexpected("cannot write " + path);
  }
  return {};
}

expected<void, std::string> draw_pose_overlay(std::span<std::uint8_t> rgb, const lf::Intrinsics& k,
                                              const lf::Pose& pose, float radius, Rgb colour,
                                              const glm::vec3& centre) {
  if (!k.valid() || rgb.size() != k.pixels() * 3) {
    return unexpected(std::string("pose overlay: the frame is not the camera's size"));
  }
  cv::Mat image(static_cast<int>(k.height), static_cast<int>(k.width), CV_8UC3, rgb.data());
  draw_sphere_outline(image, k, pose.rotation * centre + pose.translation, radius, scalar(colour));
  const std::array<Rgb, 3> axis_colours{Rgb{255, 0, 0}, Rgb{0, 255, 0}, Rgb{0, 0, 255}};
  const auto origin = project(k, pose.translation);
  for (int a = 0; a < 3; ++a) {
    const auto tip = project(k, pose.translation + radius * pose.rotation[a]);
    if (origin && tip) {
      cv::line(image, *origin, *tip, scalar(axis_colours[static_cast<std::size_t>(a)]),
               kLineThickness, cv::LINE_AA);
    }
  }
  return {};
}

}  // namespace lfr::tools
