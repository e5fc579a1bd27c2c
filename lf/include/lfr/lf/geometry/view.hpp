#pragma once
// A virtual or real pinhole view: intrinsics, pose, and the caller-owned buffers a renderer
// writes. Conventions (DESIGN.md): camera frame x right, y down, z forward; a pose maps
// model to camera, x_cam = R x_model + t, in metres.

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "lfr/platform/named_enum.hpp"

namespace lfr::lf {

struct Intrinsics {
  float fx = 0.0f;
  float fy = 0.0f;
  float cx = 0.0f;
  float cy = 0.0f;
  std::uint32_t width = 0;
  std::uint32_t height = 0;

  [[nodiscard]] std::size_t pixels() const noexcept { return std::size_t{width} * height; }
  [[nodiscard]] bool valid() const noexcept {
    return fx > 0.0f && fy > 0.0f && width > 0 && height > 0 && width <= 16384 && height <= 16384;
  }
};

struct Pose {
  glm::mat3 rotation{1.0f};
  glm::vec3 translation{0.0f};

  // Where the camera centre is, in the model frame.
  [[nodiscard]] glm::vec3 camera_centre() const noexcept;
  // Axis-angle vector (radians) and translation (metres), as on the command line.
  [[nodiscard]] static Pose from_axis_angle(const glm::vec3& rotation_vector,
                                            const glm::vec3& translation) noexcept;
  // A camera at `eye` (model frame) looking at `target`, image "down" towards model `down`.
  [[nodiscard]] static Pose look_at(const glm::vec3& eye, const glm::vec3& target,
                                    const glm::vec3& down) noexcept;
};

// Caller-owned outputs, each width * height (rgb: 3 bytes per pixel). Depth is the camera
// frame z in metres (as depth cameras report it), 0 where nothing was rendered; mask is
// 255 where the object covers the pixel, 0 elsewhere. Any span may be empty to skip it.
struct ViewBuffers {
  std::span<std::uint8_t> rgb;
  std::span<float> depth;
  std::span<std::uint8_t> mask;
};

#define LFR_LF_RENDER_MODES(X)                                                                     \
  X(naive, "no depth correction: every camera looks at the ray's entry into the bounding sphere")  \
  X(paper, "the paper's ray casting: fixed steps, depth agreement, divergent cameras discarded")   \
  X(fast, "exactly paper's surface, with the stretches a min/max depth pyramid rules out skipped") \
  X(warp, "forward warping: the cameras' texels splatted into the view, nearest surface blended")
LFR_DECLARE_NAMED_ENUM(RenderMode, std::uint8_t, LFR_LF_RENDER_MODES);

}  // namespace lfr::lf
