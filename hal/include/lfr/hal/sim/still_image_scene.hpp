#pragma once
// A scene for the simulated GigE camera that shows one picture (RGB8 pixels the caller has
// loaded: hal reads no image files): every frame is the picture, cropped or padded with black
// to the camera's size and written in the camera's pixel format (mono8 and mono16 by Rec. 601
// luma, rgb8, bgr8, bayer_rg8 mosaicked from the picture's channels). Pass `fill` and the
// scene as GigeSimulatorOptions::scene and ::scene_context.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "lfr/hal/core/frame.hpp"
#include "lfr/hal/error.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr::hal {

class StillImageScene {
 public:
  // invalid_configuration: an empty picture, or pixels that are not width * height * 3 bytes.
  static expected<StillImageScene, Error> create(std::span<const std::uint8_t> rgb,
                                                 std::uint32_t width, std::uint32_t height);

  // A SceneFill (gige_simulator.hpp): `context` is the StillImageScene.
  static void fill(void* context, std::uint64_t index, std::span<std::byte> image,
                   std::uint32_t width, std::uint32_t height, PixelFormat format);

  [[nodiscard]] std::uint32_t width() const noexcept { return width_; }
  [[nodiscard]] std::uint32_t height() const noexcept { return height_; }

 private:
  StillImageScene() = default;
  void draw(std::span<std::byte> image, std::uint32_t width, std::uint32_t height,
            PixelFormat format) const noexcept;

  std::vector<std::uint8_t> rgb_;
  std::uint32_t width_ = 0;
  std::uint32_t height_ = 0;
};

}  // namespace lfr::hal
