#pragma once
// A headless GLES 3 context for a GL test, or none where the machine has no EGL display:
// LFR_NEED_GL then skips the test, except in CI (CI=true), where a missing GL stack is a
// failure (gl_required.hpp).

#include <gtest/gtest.h>

#include <optional>
#include <utility>

#include "lfr/lf/gles/egl_context.hpp"
#include "lfr/testing/gl_required.hpp"

namespace lfr::testing {

struct GlFixture {
  std::optional<lf::EglContext> context;
  GlFixture() {
    if (auto c = lf::EglContext::create()) {
      context.emplace(std::move(*c));
    }
  }
};

}  // namespace lfr::testing

#define LFR_NEED_GL(gl)                                \
  if (!(gl).context && !lfr::testing::gl_required()) { \
    GTEST_SKIP() << "no EGL display with GLES 3 here"; \
  }                                                    \
  ASSERT_TRUE((gl).context) << "no GLES 3 context"
