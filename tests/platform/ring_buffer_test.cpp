#include "lfr/platform/ring_buffer.hpp"

#include <gtest/gtest.h>

#include <string>

#include "lfr/testing/panic_catcher.hpp"

namespace {

using lfr::Error;
using lfr::RingBuffer;

TEST(RingBuffer, NewlyCreatedBufferIsEmpty) {
  RingBuffer<int, 3> r;
  EXPECT_TRUE(r.empty());
  EXPECT_FALSE(r.full());
  EXPECT_EQ(r.pop().error(), Error::empty);
}

TEST(RingBuffer, IsFirstInFirstOut) {
  RingBuffer<int, 3> r;
  ASSERT_TRUE(r.push(1));
  ASSERT_TRUE(r.push(2));
  EXPECT_EQ(r.pop().value(), 1);
  EXPECT_EQ(r.pop().value(), 2);
  EXPECT_TRUE(r.empty());
}

TEST(RingBuffer, FullBufferRefusesPushAndKeepsItsContents) {
  RingBuffer<int, 2> r;
  ASSERT_TRUE(r.push(1));
  ASSERT_TRUE(r.push(2));
  EXPECT_TRUE(r.full());
  EXPECT_EQ(r.push(3).error(), Error::full);
  EXPECT_EQ(r[0], 1);
  EXPECT_EQ(r[1], 2);
}

TEST(RingBuffer, WrapsAroundManyTimesInOrder) {
  RingBuffer<int, 3> r;
  int next_in = 0;
  int next_out = 0;
  for (int round = 0; round < 100; ++round) {
    while (!r.full()) {
      ASSERT_TRUE(r.push(next_in++));
    }
    // Take a varying number so that the head visits every slot.
    for (int k = 0; k <= round % 3; ++k) {
      ASSERT_EQ(r.pop().value(), next_out++);
    }
  }
  while (!r.empty()) {
    ASSERT_EQ(r.pop().value(), next_out++);
  }
  EXPECT_EQ(next_in, next_out);
}

TEST(RingBuffer, OverwriteDropsTheOldest) {
  RingBuffer<std::string, 3> r;
  EXPECT_FALSE(r.push_overwrite(std::string("a")));
  EXPECT_FALSE(r.push_overwrite(std::string("b")));
  EXPECT_FALSE(r.push_overwrite(std::string("c")));
  EXPECT_TRUE(r.push_overwrite(std::string("d")));
  EXPECT_TRUE(r.push_overwrite(std::string("e")));
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0], "c");
  EXPECT_EQ(r.front(), "c");
  EXPECT_EQ(r.back(), "e");
}

TEST(RingBuffer, IndexBeyondSizeIsAContractViolation) {
  RingBuffer<int, 4> r;
  ASSERT_TRUE(r.push(1));
  EXPECT_PANIC(static_cast<void>(r[1]));
  r.clear();
  EXPECT_PANIC(static_cast<void>(r.back()));
}

}  // namespace
