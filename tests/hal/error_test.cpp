#include "lfr/hal/error.hpp"
#include "lfr/hal/frame.hpp"

#include <gtest/gtest.h>

#include "lfr/testing/error_catalog_checks.hpp"

TEST(HalError, EveryValueHasItsOwnNameAndMessage) {
  lfr::testing::expect_complete_error_catalog(lfr::hal::kAllErrors);
}

TEST(HalDropReason, EveryReasonHasItsOwnNameAndMessage) {
  lfr::testing::expect_complete_error_catalog(lfr::hal::kAllDropReasons);
}
