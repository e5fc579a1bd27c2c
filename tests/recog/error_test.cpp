#include "lfr/recog/error.hpp"

#include <gtest/gtest.h>

#include "lfr/testing/error_catalog_checks.hpp"

TEST(RecogError, EveryValueHasItsOwnNameAndMessage) {
  lfr::testing::expect_complete_error_catalog(lfr::recog::kAllErrors);
}
