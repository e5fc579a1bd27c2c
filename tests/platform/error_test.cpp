#include "lfr/platform/error.hpp"

#include <gtest/gtest.h>

#include "lfr/testing/error_catalog_checks.hpp"

TEST(PlatformError, EveryValueHasItsOwnNameAndMessage) {
  lfr::testing::expect_complete_error_catalog(lfr::kAllErrors);
}

TEST(PlatformError, NameIsTheIdentifier) {
  EXPECT_EQ(lfr::name(lfr::Error::capacity_exceeded), "capacity_exceeded");
}
