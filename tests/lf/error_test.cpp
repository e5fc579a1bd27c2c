#include "lfr/lf/error.hpp"

#include <gtest/gtest.h>

#include "lfr/testing/error_catalog_checks.hpp"

TEST(LfError, EveryValueHasItsOwnNameAndMessage) {
  lfr::testing::expect_complete_error_catalog(lfr::lf::kAllErrors);
}
