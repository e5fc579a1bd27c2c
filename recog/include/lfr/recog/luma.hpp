#pragma once
// Rec. 601 luma of one RGB8 pixel in integers (weights 77, 150 and 29 of 256, rounded): the
// grey level the recogniser's crops, templates and training views all see, from one place so
// that a view trained offline and a frame seen online are greyed alike. (The COIL-100
// classifier keeps OpenCV's 15-bit weights instead: its figures are compared with OpenCV's.)

#include <cstdint>

namespace lfr::recog {

[[nodiscard]] constexpr std::uint8_t luma(const std::uint8_t* rgb) noexcept {
  return static_cast<std::uint8_t>((77U * rgb[0] + 150U * rgb[1] + 29U * rgb[2] + 128U) >> 8U);
}

}  // namespace lfr::recog
