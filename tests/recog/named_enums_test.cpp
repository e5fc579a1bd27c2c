#include "lfr/recog/error.hpp"
#include "lfr/recog/prestage/colour_feature.hpp"

#include <gtest/gtest.h>

#include "lfr/testing/named_enum_checks.hpp"

TEST(RecogError, EveryValueHasItsOwnNameAndMessage) {
  lfr::testing::expect_complete_named_enum<lfr::recog::Error>();
  lfr::testing::expect_complete_named_enum<lfr::recog::PrestageFeature>();
}
