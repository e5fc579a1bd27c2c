#include "lfr/hal/error.hpp"

#include <gtest/gtest.h>

#include "lfr/testing/error_catalog_checks.hpp"

TEST(HalError, EveryValueHasItsOwnNameAndMessage) {
  lfr::testing::expect_complete_error_catalog(lfr::hal::kAllErrors);
}
