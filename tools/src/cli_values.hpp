#pragma once
// Parsing of the compound values the lfr commands take (sizes, intrinsics, poses) and
// writing of the images they produce.

#include <array>
#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <string>

#include "lfr/lf/geometry/view.hpp"
#include "lfr/lf/storage/light_field_file.hpp"

namespace lfr::tools {

// "128x96" -> {128, 96}.
[[nodiscard]] std::optional<std::array<std::uint32_t, 2>> parse_size(const std::string& text);
// "a,b,c" -> exactly N finite numbers.
template <std::size_t N>
[[nodiscard]] std::optional<std::array<float, N>> parse_numbers(const std::string& text);

// A camera `distance` from the light field's object centre along `direction` (unit, model
// frame), looking at the centre.
[[nodiscard]] lf::Pose pose_towards_centre(const lf::LightFieldInfo& info,
                                           const glm::vec3& direction, float distance);
// Viewpoints in uniformly random directions, `distance` camera-sphere radii from the object
// centre, looking at it: the views of lf-quality and bench render, the same for a seed.
class RandomViews {
 public:
  explicit RandomViews(std::uint64_t seed) : rng_(seed) {}
  [[nodiscard]] lf::Pose next(const lf::LightFieldInfo& info, float distance);

 private:
  std::mt19937_64 rng_;
  std::normal_distribution<float> gauss_{0.0f, 1.0f};
};
// Intrinsics whose image shows the whole bounding sphere seen from `pose`, with a margin.
[[nodiscard]] lf::Intrinsics framing_intrinsics(const lf::LightFieldInfo& info,
                                                const lf::Pose& pose, std::uint32_t width,
                                                std::uint32_t height);

bool write_rgb_png(const std::string& path, std::span<const std::uint8_t> rgb, std::uint32_t width,
                   std::uint32_t height);
// Depth in metres -> 16-bit PNG in millimetres (0 = no depth).
bool write_depth_png(const std::string& path, std::span<const float> depth, std::uint32_t width,
                     std::uint32_t height);
bool write_mask_png(const std::string& path, std::span<const std::uint8_t> mask,
                    std::uint32_t width, std::uint32_t height);

}  // namespace lfr::tools
