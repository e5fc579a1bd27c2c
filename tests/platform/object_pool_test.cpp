#include "lfr/platform/object_pool.hpp"

#include <gtest/gtest.h>

#include <set>

#include "lfr/testing/live_counted.hpp"

namespace {

using lfr::Error;
using lfr::ObjectPool;

using Frame = lfr::testing::LiveCounted;

TEST(ObjectPool, NewlyCreatedPoolHasEverySlotAvailable) {
  ObjectPool<Frame, 4> pool;
  EXPECT_EQ(pool.available(), 4u);
  EXPECT_EQ(pool.in_use(), 0u);
}

TEST(ObjectPool, ExhaustedPoolRefusesThenRecoversAfterRelease) {
  ObjectPool<Frame, 2> pool;
  Frame* a = pool.acquire(1).value();
  Frame* b = pool.acquire(2).value();
  EXPECT_NE(a, b);
  EXPECT_EQ(pool.acquire(3).error(), Error::capacity_exceeded);
  ASSERT_TRUE(pool.release(a));
  Frame* c = pool.acquire(4).value();
  EXPECT_EQ(c->value, 4);
  EXPECT_EQ(c, a) << "the freed slot is reused";
  ASSERT_TRUE(pool.release(b));
  ASSERT_TRUE(pool.release(c));
  EXPECT_EQ(pool.available(), 2u);
}

TEST(ObjectPool, DoubleReleaseIsRefused) {
  ObjectPool<Frame, 2> pool;
  Frame* a = pool.acquire(1).value();
  ASSERT_TRUE(pool.release(a));
  EXPECT_EQ(pool.release(a).error(), Error::double_release);
  EXPECT_EQ(pool.available(), 2u);
}

TEST(ObjectPool, ForeignPointersAreRefused) {
  ObjectPool<Frame, 2> pool;
  ObjectPool<Frame, 2> other;
  Frame* theirs = other.acquire(1).value();
  EXPECT_EQ(pool.release(theirs).error(), Error::not_owned);
  Frame outside(5);
  EXPECT_EQ(pool.release(&outside).error(), Error::not_owned);
  EXPECT_EQ(pool.release(nullptr).error(), Error::not_owned);
  Frame* mine = pool.acquire(2).value();
  // A pointer into the middle of a slot is not an object of the pool.
  auto* inside = reinterpret_cast<Frame*>(reinterpret_cast<char*>(mine) + 1);
  EXPECT_EQ(pool.release(inside).error(), Error::not_owned);
  EXPECT_TRUE(pool.owns(mine));
  EXPECT_FALSE(pool.owns(theirs));
  ASSERT_TRUE(other.release(theirs));
}

TEST(ObjectPool, UniqueHandleReturnsTheObjectWhenDropped) {
  ObjectPool<Frame, 1> pool;
  {
    auto handle = pool.acquire_unique(7).value();
    EXPECT_EQ(handle->value, 7);
    EXPECT_EQ(pool.available(), 0u);
  }
  EXPECT_EQ(pool.available(), 1u);
}

TEST(ObjectPool, DestroysObjectsStillInUseWhenThePoolGoes) {
  Frame::live = 0;
  {
    ObjectPool<Frame, 3> pool;
    ASSERT_TRUE(pool.acquire(1));
    ASSERT_TRUE(pool.acquire(2));
    EXPECT_EQ(Frame::live, 2);
  }
  EXPECT_EQ(Frame::live, 0);
}

TEST(ObjectPool, CyclesThroughAllSlotsWithoutLoss) {
  ObjectPool<Frame, 8> pool;
  std::set<Frame*> seen;
  for (int round = 0; round < 50; ++round) {
    Frame* held[8];
    for (int i = 0; i < 8; ++i) {
      held[i] = pool.acquire(i).value();
      seen.insert(held[i]);
    }
    for (int i = 7; i >= 0; --i) {
      ASSERT_TRUE(pool.release(held[(i + round) % 8]));
    }
  }
  EXPECT_EQ(seen.size(), 8u);
  EXPECT_EQ(pool.available(), 8u);
}

}  // namespace
