// The queue between a backend's thread and the consumer's timed pop.
#include "lfr/hal/core/frame_queue.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace {

using namespace std::chrono_literals;
using lfr::hal::Frame;
using lfr::hal::FrameQueue;

Frame frame(std::uint32_t sequence) {
  Frame f;
  f.info.sequence = sequence;
  f.slot = sequence;
  return f;
}

TEST(FrameQueue, ZeroCapacityIsRefused) {
  EXPECT_FALSE(FrameQueue::create(0));
}

TEST(FrameQueue, FramesComeOutInOrderAndAFullQueueRefuses) {
  auto q = FrameQueue::create(3).value();
  EXPECT_TRUE(q.push(frame(1)));
  EXPECT_TRUE(q.push(frame(2)));
  EXPECT_TRUE(q.push(frame(3)));
  EXPECT_FALSE(q.push(frame(4)));
  EXPECT_EQ(q.size(), 3u);
  for (std::uint32_t s = 1; s <= 3; ++s) {
    EXPECT_EQ(q.pop(1ms).value().info.sequence, s);
  }
  EXPECT_TRUE(q.push(frame(5)));  // wraps around
  EXPECT_EQ(q.pop(1ms).value().info.sequence, 5u);
}

TEST(FrameQueue, AnEmptyQueueTimesOut) {
  auto q = FrameQueue::create(2).value();
  const auto start = std::chrono::steady_clock::now();
  const auto r = q.pop(20ms);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), lfr::hal::Error::timeout);
  EXPECT_GE(std::chrono::steady_clock::now() - start, 20ms);
  EXPECT_FALSE(q.try_pop());
}

TEST(FrameQueue, APopWaitingOnAnotherThreadGetsThePushedFrame) {
  auto q = FrameQueue::create(2).value();
  std::thread producer([&q] {
    std::this_thread::sleep_for(10ms);
    q.push(frame(7));
  });
  const auto r = q.pop(5s);
  producer.join();
  ASSERT_TRUE(r);
  EXPECT_EQ(r->info.sequence, 7u);
}

TEST(FrameQueue, CloseWakesAWaitingConsumerAndRefusesPushes) {
  auto q = FrameQueue::create(2).value();
  std::thread closer([&q] {
    std::this_thread::sleep_for(10ms);
    q.close();
  });
  const auto r = q.pop(5s);
  closer.join();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), lfr::hal::Error::wrong_state);
  EXPECT_FALSE(q.push(frame(1)));
  q.open();
  EXPECT_TRUE(q.push(frame(1)));
}

}  // namespace
