#include "lfr/platform/fixed_vector.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <numeric>
#include <string>

#include "lfr/testing/live_counted.hpp"
#include "lfr/testing/panic_catcher.hpp"

namespace {

using lfr::Error;
using lfr::FixedVector;

using Tracked = lfr::testing::LiveCounted;

TEST(FixedVector, NewlyCreatedVectorIsEmpty) {
  FixedVector<int, 4> v;
  EXPECT_TRUE(v.empty());
  EXPECT_EQ(v.size(), 0u);
  EXPECT_EQ(v.capacity(), 4u);
  EXPECT_EQ(v.begin(), v.end());
}

TEST(FixedVector, FillsToCapacityThenRefusesWithoutChange) {
  FixedVector<int, 3> v;
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(v.push_back(i));
  }
  EXPECT_TRUE(v.full());
  const auto r = v.push_back(99);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), Error::capacity_exceeded);
  EXPECT_EQ(v.size(), 3u);
  EXPECT_EQ(v[2], 2);
}

TEST(FixedVector, PopOnEmptyIsAnError) {
  FixedVector<int, 2> v;
  EXPECT_EQ(v.pop_back().error(), Error::empty);
  ASSERT_TRUE(v.push_back(1));
  EXPECT_TRUE(v.pop_back());
  EXPECT_TRUE(v.empty());
}

TEST(FixedVector, IndexOutOfRangeIsAContractViolation) {
  FixedVector<int, 2> v;
  ASSERT_TRUE(v.push_back(5));
  EXPECT_PANIC(static_cast<void>(v[1]));
  EXPECT_PANIC(static_cast<void>(v[7]));
  v.clear();
  EXPECT_PANIC(static_cast<void>(v.back()));
}

TEST(FixedVector, ResizeGrowsWithValueInitialisedElementsAndRespectsCapacity) {
  FixedVector<int, 4> v;
  ASSERT_TRUE(v.resize(3));
  EXPECT_EQ(v[0] + v[1] + v[2], 0);
  EXPECT_EQ(v.resize(5).error(), Error::capacity_exceeded);
  EXPECT_EQ(v.size(), 3u);
  ASSERT_TRUE(v.resize(1));
  EXPECT_EQ(v.size(), 1u);
}

TEST(FixedVector, EraseUnorderedMovesTheLastElementIntoTheHole) {
  FixedVector<int, 4> v;
  for (int i : {10, 20, 30, 40}) {
    ASSERT_TRUE(v.push_back(i));
  }
  ASSERT_TRUE(v.erase_unordered(1));
  EXPECT_EQ(v.size(), 3u);
  EXPECT_EQ(v[1], 40);
  EXPECT_EQ(v.erase_unordered(3).error(), Error::invalid_argument);
}

TEST(FixedVector, HoldsNonDefaultConstructibleAndMoveOnlyTypes) {
  FixedVector<std::unique_ptr<std::string>, 2> v;
  ASSERT_TRUE(v.emplace_back(std::make_unique<std::string>("a")));
  ASSERT_TRUE(v.push_back(std::make_unique<std::string>("b")));
  EXPECT_EQ(*v[0] + *v[1], "ab");
  FixedVector<std::unique_ptr<std::string>, 2> moved(std::move(v));
  EXPECT_EQ(moved.size(), 2u);
  EXPECT_TRUE(v.empty());  // NOLINT(bugprone-use-after-move): moved-from state is specified
}

TEST(FixedVector, ConstructsAndDestroysEachElementExactlyOnce) {
  Tracked::live = 0;
  {
    FixedVector<Tracked, 8> v;
    for (int i = 0; i < 5; ++i) {
      ASSERT_TRUE(v.emplace_back(i));
    }
    FixedVector<Tracked, 8> copy(v);
    EXPECT_EQ(Tracked::live, 10);
    ASSERT_TRUE(copy.pop_back());
    EXPECT_EQ(Tracked::live, 9);
    copy = v;
    EXPECT_EQ(Tracked::live, 10);
  }
  EXPECT_EQ(Tracked::live, 0);
}

TEST(FixedVector, IteratesAsASpan) {
  FixedVector<int, 5> v;
  for (int i = 1; i <= 5; ++i) {
    ASSERT_TRUE(v.push_back(i));
  }
  EXPECT_EQ(std::accumulate(v.begin(), v.end(), 0), 15);
  EXPECT_EQ(v.span().size(), 5u);
  EXPECT_EQ(v.span().back(), 5);
}

}  // namespace
