// Every closed list of hal's: errors, drop reasons, ToF frame errors, pixel formats, camera
// states and calls.
#include <gtest/gtest.h>

#include "lfr/hal/core/camera_state.hpp"
#include "lfr/hal/core/frame.hpp"
#include "lfr/hal/error.hpp"
#include "lfr/hal/tof/tof_frame.hpp"
#include "lfr/testing/named_enum_checks.hpp"

using lfr::testing::expect_complete_named_enum;

TEST(HalNamedEnums, EveryValueHasItsOwnNameAndDescription) {
  expect_complete_named_enum<lfr::hal::Error>();
  expect_complete_named_enum<lfr::hal::DropReason>();
  expect_complete_named_enum<lfr::hal::TofFrameError>();
  expect_complete_named_enum<lfr::hal::PixelFormat>();
  expect_complete_named_enum<lfr::hal::CameraState>(7);
  expect_complete_named_enum<lfr::hal::CameraCall>();
}

TEST(HalNamedEnums, NamesAreTheIdentifiers) {
  EXPECT_EQ(name(lfr::hal::CameraState::streaming), "streaming");
  EXPECT_EQ(name(lfr::hal::CameraCall::release_frame), "release_frame");
  EXPECT_EQ(name(lfr::hal::PixelFormat::bayer_rg8), "bayer_rg8");
  EXPECT_EQ(lfr::from_name<lfr::hal::PixelFormat>("depth_mm16"), lfr::hal::PixelFormat::depth_mm16);
  EXPECT_EQ(lfr::joined_names<lfr::hal::CameraState>(),
            "available, acquired, configured, streaming");
}
