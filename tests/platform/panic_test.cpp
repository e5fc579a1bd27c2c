#include "lfr/platform/panic.hpp"

#include <gtest/gtest.h>

#include <string>

#include "lfr/testing/panic_catcher.hpp"

namespace {

std::string g_last_message;
int g_last_line = 0;

void recording_handler(const lfr::PanicInfo& info) {
  g_last_message = info.message;
  g_last_line = info.line;
  throw lfr::testing::PanicError(info);
}

TEST(Panic, ReplacedHandlerSeesTheViolation) {
  const lfr::PanicHandler previous = lfr::set_panic_handler(&recording_handler);
  const int line = __LINE__ + 1;
  EXPECT_THROW(LFR_ASSERT(1 + 1 == 3, "arithmetic is broken"), lfr::testing::PanicError);
  lfr::set_panic_handler(previous);
  EXPECT_EQ(g_last_message, "arithmetic is broken");
  EXPECT_EQ(g_last_line, line);
}

TEST(Panic, PassingAssertionDoesNotCallTheHandler) {
  g_last_message.clear();
  const lfr::PanicHandler previous = lfr::set_panic_handler(&recording_handler);
  LFR_ASSERT(2 + 2 == 4, "never");
  lfr::set_panic_handler(previous);
  EXPECT_TRUE(g_last_message.empty());
}

// Death tests use gtest's default "fast" style (fork without exec): the "threadsafe" style
// re-executes the binary, which a cross build under qemu-user cannot do.
TEST(PanicDeathTest, DefaultHandlerReportsAndAborts) {
  EXPECT_DEATH(LFR_ASSERT(false, "stop here"), "contract violated.*stop here");
}

TEST(PanicDeathTest, HandlerThatReturnsStillAborts) {
  EXPECT_DEATH(
      {
        lfr::set_panic_handler([](const lfr::PanicInfo&) {});
        LFR_ASSERT(false, "returning handler");
      },
      "");
}

}  // namespace
