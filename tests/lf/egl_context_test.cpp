// The headless GLES context: on CI machines Mesa's llvmpipe through the device platform (its
// software device) or the surfaceless one; what it reports is what GL says; GL calls are
// checked against the owning thread.
#include "lfr/lf/gles/egl_context.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <thread>

#include "lfr/platform/build_config.hpp"

#include "lfr/testing/gl_fixture.hpp"

namespace {

using lfr::lf::EglContext;
using lfr::lf::EglContextOptions;
using lfr::lf::EglPlatform;
using lfr::lf::Error;

#if LFR_WITH_GLES

// In CI the GL stack is part of the environment: its absence is a failure, not a skip.
using lfr::testing::gl_required;

TEST(EglContext, GivesAGles3ContextWithoutADisplay) {
  lfr::testing::GlFixture gl;
  LFR_NEED_GL(gl);
  auto& ctx = gl.context;
  const auto& info = ctx->info();
  EXPECT_EQ(info.gles_major, 3);
  EXPECT_GE(info.gles_minor, 0);
  EXPECT_GE(info.egl_major, 1);
  EXPECT_FALSE(info.renderer.empty());
  EXPECT_NE(info.version.find("OpenGL ES 3"), std::string::npos) << info.version;
  EXPECT_NE(ctx->describe().find(info.renderer), std::string::npos);
  EXPECT_TRUE(ctx->check_thread());
  std::cout << "context: " << ctx->describe() << (info.software ? " (software)" : "") << "\n";
}

TEST(EglContext, EachPlatformCanBePinnedAndTheSurfacelessOneWorksOnMesa) {
  EglContextOptions surfaceless;
  surfaceless.try_device = false;
  surfaceless.try_default_display = false;
  auto s = EglContext::create(surfaceless);
  if (!s && !gl_required()) {
    GTEST_SKIP() << "no Mesa surfaceless platform here";
  }
  ASSERT_TRUE(s);
  EXPECT_EQ(s->info().platform, EglPlatform::surfaceless);
  // A second context at once, on the same display: ending one must not end the other's.
  EglContextOptions device;
  device.try_surfaceless = false;
  device.try_default_display = false;
  {
    auto d = EglContext::create(device);
    if (d) {
      EXPECT_EQ(d->info().platform, EglPlatform::device);
    }
    auto again = EglContext::create(surfaceless);
    ASSERT_TRUE(again);
  }
  EXPECT_TRUE(s->check_thread());
  EglContextOptions none;
  none.try_device = none.try_surfaceless = none.try_default_display = false;
  EXPECT_EQ(EglContext::create(none).error(), Error::gl_unavailable);
}

TEST(EglContext, RefusesCallsFromAnotherThread) {
  lfr::testing::GlFixture gl;
  LFR_NEED_GL(gl);
  auto& ctx = gl.context;
  Error seen = Error::io_error;
  std::thread other([&] { seen = ctx->check_thread().error(); });
  other.join();
  EXPECT_EQ(seen, Error::wrong_thread);
  EXPECT_TRUE(ctx->check_thread());
}

#else

TEST(EglContext, WithoutGlesInTheBuildThereIsNoContext) {
  EXPECT_EQ(EglContext::create().error(), Error::gl_unavailable);
}

#endif

}  // namespace
