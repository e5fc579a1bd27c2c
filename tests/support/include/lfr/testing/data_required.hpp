#pragma once
// Real data from ../shared/data: a test whose file is missing skips on a developer's
// machine and fails in CI (CI=true), where the data is part of the environment.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "lfr/testing/gl_required.hpp"

#define LFR_NEED_DATA(path)                            \
  if (!std::filesystem::exists(path)) {                \
    if (lfr::testing::in_ci()) {                       \
      FAIL() << "test data missing in CI: " << (path); \
    }                                                  \
    GTEST_SKIP() << "test data missing: " << (path);   \
  }
