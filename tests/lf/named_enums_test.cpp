// Every closed list of lf's: errors, codecs (file values), render modes, EGL platforms.
#include <gtest/gtest.h>

#include "lfr/lf/error.hpp"
#include "lfr/lf/geometry/view.hpp"
#include "lfr/lf/gles/egl_context.hpp"
#include "lfr/lf/storage/codec.hpp"
#include "lfr/testing/named_enum_checks.hpp"

using lfr::testing::expect_complete_named_enum;

TEST(LfNamedEnums, EveryValueHasItsOwnNameAndDescription) {
  expect_complete_named_enum<lfr::lf::Error>();
  expect_complete_named_enum<lfr::lf::Codec>();
  expect_complete_named_enum<lfr::lf::RenderMode>();
  expect_complete_named_enum<lfr::lf::EglPlatform>();
}

TEST(LfNamedEnums, CodecNumbersAreTheFileFormatsValues) {
  // Written into every .lf file: these numbers never change.
  EXPECT_EQ(static_cast<std::uint32_t>(lfr::lf::Codec::raw), 0u);
  EXPECT_EQ(static_cast<std::uint32_t>(lfr::lf::Codec::dxt3), 1u);
  EXPECT_EQ(static_cast<std::uint32_t>(lfr::lf::Codec::bc1_bc4), 2u);
  EXPECT_EQ(static_cast<std::uint32_t>(lfr::lf::Codec::etc2_eac), 3u);
  EXPECT_FALSE(lfr::from_value<lfr::lf::Codec>(4u).has_value());
  EXPECT_FALSE(lfr::from_value<lfr::lf::Codec>(0xffffffffu).has_value());
  EXPECT_EQ(lfr::joined_names<lfr::lf::RenderMode>("|"), "naive|paper|fast|warp");
}
