// The still-picture scene writes the picture in each camera format, cropped or padded.
#include "lfr/hal/sim/still_image_scene.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "lfr/hal/core/debayer.hpp"

namespace {

using lfr::hal::PixelFormat;
using lfr::hal::StillImageScene;

// A 4x2 picture: red, green, blue, white / black, grey, yellow, cyan.
const std::vector<std::uint8_t> kPicture = {255, 0, 0, 0,   255, 0,   0,   0,   255, 255, 255, 255,
                                            0,   0, 0, 128, 128, 128, 255, 255, 0,   0,   255, 255};

std::vector<std::byte> draw(const StillImageScene& scene, std::uint32_t w, std::uint32_t h,
                            PixelFormat f) {
  std::vector<std::byte> image(std::size_t{w} * h * bytes_per_pixel(f), std::byte{7});
  StillImageScene::fill(const_cast<StillImageScene*>(&scene), 0, image, w, h, f);
  return image;
}

TEST(StillImageScene, ColourFormatsCarryThePixels) {
  const auto scene = StillImageScene::create(kPicture, 4, 2).value();
  const auto rgb = draw(scene, 4, 2, PixelFormat::rgb8);
  for (std::size_t i = 0; i < kPicture.size(); ++i) {
    EXPECT_EQ(std::to_integer<int>(rgb[i]), kPicture[i]) << i;
  }
  const auto bgr = draw(scene, 4, 2, PixelFormat::bgr8);
  EXPECT_EQ(std::to_integer<int>(bgr[0]), 0);    // red's blue
  EXPECT_EQ(std::to_integer<int>(bgr[2]), 255);  // red's red
}

TEST(StillImageScene, MonoIsLumaAndMono16IsFullScale) {
  const auto scene = StillImageScene::create(kPicture, 4, 2).value();
  const auto mono = draw(scene, 4, 2, PixelFormat::mono8);
  EXPECT_EQ(std::to_integer<int>(mono[0]), 76);   // red: 0.299 * 255
  EXPECT_EQ(std::to_integer<int>(mono[3]), 255);  // white
  EXPECT_EQ(std::to_integer<int>(mono[5]), 128);  // grey
  const auto wide = draw(scene, 4, 2, PixelFormat::mono16);
  EXPECT_EQ(std::to_integer<int>(wide[6]) | (std::to_integer<int>(wide[7]) << 8), 65535);
}

TEST(StillImageScene, ACameraLargerThanThePictureSeesBlackBeyondIt) {
  const auto scene = StillImageScene::create(kPicture, 4, 2).value();
  const auto big = draw(scene, 6, 3, PixelFormat::mono8);
  EXPECT_EQ(std::to_integer<int>(big[3]), 255);    // white, at (3, 0)
  EXPECT_EQ(std::to_integer<int>(big[4]), 0);      // beyond the picture's right edge
  EXPECT_EQ(std::to_integer<int>(big[2 * 6]), 0);  // below it
}

TEST(StillImageScene, BayerMosaicDebayersBackToAFlatPicture) {
  std::vector<std::uint8_t> flat(8 * 8 * 3);
  for (std::size_t i = 0; i < flat.size(); i += 3) {
    flat[i] = 200;
    flat[i + 1] = 100;
    flat[i + 2] = 50;
  }
  const auto scene = StillImageScene::create(flat, 8, 8).value();
  const auto mosaic = draw(scene, 8, 8, PixelFormat::bayer_rg8);
  std::vector<std::uint8_t> rgb(8 * 8 * 3);
  ASSERT_TRUE(lfr::hal::debayer_rggb(
      {reinterpret_cast<const std::uint8_t*>(mosaic.data()), mosaic.size()}, 8, 8, 8, rgb));
  EXPECT_EQ(rgb, flat);
}

TEST(StillImageScene, AWrongSizedPictureIsRefused) {
  EXPECT_FALSE(StillImageScene::create(kPicture, 4, 3));
  EXPECT_FALSE(StillImageScene::create({}, 0, 0));
}

}  // namespace
