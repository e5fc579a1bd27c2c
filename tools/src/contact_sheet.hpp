#pragma once
// Pictures for a person to check scenes and poses by looking: a contact sheet of captioned
// tiles, and a pose drawn over a frame (the model's axes and its bounding sphere's outline).

#include <array>
#include <cstdint>
#include <span>
#include <string>

#include <glm/vec3.hpp>

#include "lfr/lf/geometry/view.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr::tools {

struct ContactTile {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::span<const std::uint8_t> rgb;  // RGB8, width * height * 3, row-major
  std::string caption;
};

// The tiles in rows of `columns`, each resized to the first tile's shape at `tile_width`
// pixels wide, its caption in a strip below it; written as PNG. Errors (messages for
// people): no tiles, a tile whose pixels do not match its size, a file that cannot be
// written.
[[nodiscard]] expected<void, std::string> write_contact_sheet(const std::string& path,
                                                              std::span<const ContactTile> tiles,
                                                              int columns, int tile_width = 320);

using Rgb = std::array<std::uint8_t, 3>;

// Over an RGB8 frame of k's size: the model's x, y and z axes from its origin in red,
// green and blue, `radius` long, and the outline of the sphere of `radius` around `centre`
// (model frame) in `colour`. Parts behind the camera are left out. Errors: a frame whose
// size is not k's.
[[nodiscard]] expected<void, std::string> draw_pose_overlay(std::span<std::uint8_t> rgb,
                                                            const lf::Intrinsics& k,
                                                            const lf::Pose& pose, float radius,
                                                            Rgb colour,
                                                            const glm::vec3& centre = {});

}  // namespace lfr::tools
