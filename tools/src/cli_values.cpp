#include "cli_values.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include <glm/geometric.hpp>

namespace lfr::tools {

std::optional<std::array<std::uint32_t, 2>> parse_size(const std::string& text) {
  const auto x = text.find('x');
  if (x == std::string::npos) {
    return std::nullopt;
  }
  char* end = nullptr;
  const unsigned long w = std::strtoul(text.c_str(), &end, 10);
  if (end != text.c_str() + x) {
    return std::nullopt;
  }
  const unsigned long h = std::strtoul(text.c_str() + x + 1, &end, 10);
  if (*end != '\0' || w == 0 || h == 0 || w > 16384 || h > 16384) {
    return std::nullopt;
  }
  return std::array<std::uint32_t, 2>{static_cast<std::uint32_t>(w), static_cast<std::uint32_t>(h)};
}

template <std::size_t N>
std::optional<std::array<float, N>> parse_numbers(const std::string& text) {
  std::array<float, N> out{};
  const char* p = text.c_str();
  for (std::size_t i = 0; i < N; ++i) {
    char* end = nullptr;
    const float v = std::strtof(p, &end);
    if (end == p || !std::isfinite(v)) {
      return std::nullopt;
    }
    out[i] = v;
    p = end;
    if (i + 1 < N) {
      if (*p != ',') {
        return std::nullopt;
      }
      ++p;
    }
  }
  if (*p != '\0') {
    return std::nullopt;
  }
  return out;
}
template std::optional<std::array<float, 4>> parse_numbers<4>(const std::string&);
template std::optional<std::array<float, 6>> parse_numbers<6>(const std::string&);

lf::Pose pose_towards_centre(const lf::LightFieldInfo& info, const glm::vec3& direction,
                             float distance) {
  const glm::vec3 eye = info.centre + distance * glm::normalize(direction);
  return lf::Pose::look_at(eye, info.centre, glm::vec3(0.0f, 1.0f, 0.0f));
}

lf::Pose RandomViews::next(const lf::LightFieldInfo& info, float distance) {
  glm::vec3 dir(gauss_(rng_), gauss_(rng_), gauss_(rng_));
  dir = glm::length(dir) > 1e-6f ? dir : glm::vec3(0, 0, -1);
  return pose_towards_centre(info, dir, distance * info.camera_radius);
}

lf::Intrinsics framing_intrinsics(const lf::LightFieldInfo& info, const lf::Pose& pose,
                                  std::uint32_t width, std::uint32_t height) {
  const glm::vec3 centre_cam = pose.rotation * info.centre + pose.translation;
  const float distance = std::max(glm::length(centre_cam), info.object_radius * 1.01f);
  const float half_angle = std::asin(info.object_radius / distance);
  // The sphere's silhouette fills 90 % of the shorter image side.
  const float f = 0.45f * static_cast<float>(std::min(width, height)) / std::tan(half_angle);
  lf::Intrinsics k;
  k.fx = f;
  k.fy = f;
  k.cx = static_cast<float>(width) / 2.0f;
  k.cy = static_cast<float>(height) / 2.0f;
  k.width = width;
  k.height = height;
  return k;
}

bool write_rgb_png(const std::string& path, std::span<const std::uint8_t> rgb, std::uint32_t width,
                   std::uint32_t height) {
  const cv::Mat view(static_cast<int>(height), static_cast<int>(width), CV_8UC3,
                     const_cast<std::uint8_t*>(rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(view, bgr, cv::COLOR_RGB2BGR);
  return cv::imwrite(path, bgr);
}

bool write_depth_png(const std::string& path, std::span<const float> depth, std::uint32_t width,
                     std::uint32_t height) {
  cv::Mat mm(static_cast<int>(height), static_cast<int>(width), CV_16UC1);
  for (std::uint32_t y = 0; y < height; ++y) {
    for (std::uint32_t x = 0; x < width; ++x) {
      const float d = depth[std::size_t{y} * width + x] * 1000.0f;
      mm.at<std::uint16_t>(static_cast<int>(y), static_cast<int>(x)) =
          static_cast<std::uint16_t>(std::clamp(std::lround(d), 0L, 65535L));
    }
  }
  return cv::imwrite(path, mm);
}

bool write_mask_png(const std::string& path, std::span<const std::uint8_t> mask,
                    std::uint32_t width, std::uint32_t height) {
  const cv::Mat view(static_cast<int>(height), static_cast<int>(width), CV_8UC1,
                     const_cast<std::uint8_t*>(mask.data()));
  return cv::imwrite(path, view);
}

}  // namespace lfr::tools
