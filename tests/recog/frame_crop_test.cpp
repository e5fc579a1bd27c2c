// The recogniser's crops of a frame, worked out by hand on an 8x8 frame whose object (the
// mask) covers the three left columns: what each masked-colour rule makes of the crop pixel
// that straddles the object's outline.
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "pose/recogniser_state.hpp"

namespace {

using lfr::recog::detail::CropWindow;
using lfr::recog::detail::MaskedColour;

constexpr std::uint32_t kSide = 8;
constexpr std::array<std::uint8_t, 3> kObject{200, 100, 40};
constexpr std::array<std::uint8_t, 3> kBackground{0, 0, 240};

struct Frame {
  std::vector<std::uint8_t> rgb;
  std::vector<std::uint8_t> mask;
  lfr::recog::RecogniserFrame frame;
  Frame() : rgb(3 * kSide * kSide), mask(kSide * kSide) {
    for (std::uint32_t y = 0; y < kSide; ++y) {
      for (std::uint32_t x = 0; x < kSide; ++x) {
        const std::size_t p = y * kSide + x;
        const bool in = x < 3;
        mask[p] = in ? 255 : 0;
        for (std::size_t c = 0; c < 3; ++c) {
          rgb[3 * p + c] = in ? kObject[c] : kBackground[c];
        }
      }
    }
    frame.k = {8.0f, 8.0f, 4.0f, 4.0f, kSide, kSide};
    frame.rgb = rgb;
  }
};

// 2x2 crop pixels, each over a 4x4 block of the frame: the left ones hold 3 object columns
// and 1 background column, the right ones background only.
std::vector<std::uint8_t> crop(const Frame& f, std::span<const std::uint8_t> mask,
                               MaskedColour masked) {
  CropWindow w;
  w.scale = 0.25f;
  w.width = 2;
  w.height = 2;
  std::vector<std::uint8_t> out(3 * 4);
  lfr::recog::detail::crop_rgb(f.frame, mask, w, masked, out);
  return out;
}

TEST(FrameCrop, TheObjectsOwnColourOutToItsOutline) {
  const Frame f;
  const auto first = crop(f, f.mask, MaskedColour::object_first);
  for (std::size_t c = 0; c < 3; ++c) {
    EXPECT_EQ(first[c], kObject[c]) << "the straddling pixel is the object's colour";
    EXPECT_EQ(first[3 + c], kBackground[c]) << "no object under it: the plain mean";
  }
  const auto black = crop(f, f.mask, MaskedColour::black_outside);
  for (std::size_t c = 0; c < 3; ++c) {
    EXPECT_EQ(black[c], (3 * kObject[c] + 2) / 4) << "a quarter black";
    EXPECT_EQ(black[3 + c], 0);
  }
  // Without a mask both rules are the box filter: three quarters object, a quarter background.
  for (const auto rule : {MaskedColour::object_first, MaskedColour::black_outside}) {
    const auto plain = crop(f, {}, rule);
    for (std::size_t c = 0; c < 3; ++c) {
      EXPECT_EQ(plain[c], (3 * kObject[c] + kBackground[c] + 2) / 4);
      EXPECT_EQ(plain[3 + c], kBackground[c]);
    }
  }
}

}  // namespace
