#include "lfr/platform/error.hpp"

#include <gtest/gtest.h>

#include "lfr/testing/error_catalog_checks.hpp"

TEST(PlatformError, EveryValueHasItsOwnNameAndMessage) {
  lfr::testing::expect_complete_error_catalog(lfr::platform::kAllErrors);
}

TEST(PlatformError, NameIsTheIdentifier) {
  EXPECT_EQ(lfr::platform::name(lfr::platform::Error::capacity_exceeded), "capacity_exceeded");
}
