#include "lfr/platform/arena.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace {

using lfr::Arena;
using lfr::Error;

bool aligned_to(const void* p, std::size_t alignment) {
  return reinterpret_cast<std::uintptr_t>(p) % alignment == 0;
}

TEST(Arena, NewlyCreatedArenaIsEmpty) {
  auto arena = Arena::create(256).value();
  EXPECT_EQ(arena.capacity(), 256u);
  EXPECT_EQ(arena.used(), 0u);
  EXPECT_EQ(arena.remaining(), 256u);
}

TEST(Arena, ZeroCapacityAndEmptyBuffersAreRefused) {
  EXPECT_EQ(Arena::create(0).error(), Error::invalid_argument);
  EXPECT_EQ(Arena::over({}).error(), Error::invalid_argument);
}

TEST(Arena, AllocationsAreAlignedAndDisjoint) {
  auto arena = Arena::create(1024).value();
  auto* a = static_cast<std::byte*>(arena.allocate(3, 1).value());
  auto* b = static_cast<std::byte*>(arena.allocate(16, 16).value());
  auto* c = static_cast<std::byte*>(arena.allocate(8, 64).value());
  EXPECT_TRUE(aligned_to(b, 16));
  EXPECT_TRUE(aligned_to(c, 64));
  EXPECT_GE(b, a + 3);
  EXPECT_GE(c, b + 16);
}

TEST(Arena, BadAlignmentIsRefused) {
  auto arena = Arena::create(64).value();
  EXPECT_EQ(arena.allocate(8, 0).error(), Error::invalid_argument);
  EXPECT_EQ(arena.allocate(8, 24).error(), Error::invalid_argument);
  EXPECT_EQ(arena.used(), 0u);
}

TEST(Arena, ExhaustionIsAnErrorAndLeavesTheArenaUsable) {
  auto arena = Arena::create(64).value();
  ASSERT_TRUE(arena.allocate(60, 1));
  EXPECT_EQ(arena.allocate(8, 1).error(), Error::capacity_exceeded);
  EXPECT_EQ(arena.used(), 60u);
  ASSERT_TRUE(arena.allocate(4, 1));
  EXPECT_EQ(arena.remaining(), 0u);
  EXPECT_EQ(arena.allocate(1, 1).error(), Error::capacity_exceeded);
}

TEST(Arena, HugeRequestsDoNotWrapAround) {
  auto arena = Arena::create(64).value();
  ASSERT_TRUE(arena.allocate(1, 1));
  EXPECT_EQ(arena.allocate(SIZE_MAX, 1).error(), Error::capacity_exceeded);
  EXPECT_EQ(arena.allocate(SIZE_MAX - 8, 64).error(), Error::capacity_exceeded);
  EXPECT_EQ(arena.make_array<std::uint64_t>(SIZE_MAX / 4).error(), Error::capacity_exceeded);
}

TEST(Arena, RewindFreesEverythingAfterTheMark) {
  auto arena = Arena::create(128).value();
  ASSERT_TRUE(arena.allocate(10, 1));
  const Arena::Mark m = arena.mark();
  for (int frame = 0; frame < 100; ++frame) {
    ASSERT_TRUE(arena.allocate(100, 1)) << "frame " << frame;
    ASSERT_TRUE(arena.rewind(m));
  }
  EXPECT_EQ(arena.used(), 10u);
  EXPECT_EQ(arena.high_water(), 110u);
}

TEST(Arena, RewindToAMarkBeyondTheCurrentPositionIsRefused) {
  auto arena = Arena::create(64).value();
  ASSERT_TRUE(arena.allocate(32, 1));
  const Arena::Mark later = arena.mark();
  arena.reset();
  EXPECT_EQ(arena.rewind(later).error(), Error::invalid_argument);
  EXPECT_EQ(arena.used(), 0u);
}

TEST(Arena, MakeArrayValueInitialises) {
  auto arena = Arena::create(256).value();
  auto values = arena.make_array<float>(16).value();
  ASSERT_EQ(values.size(), 16u);
  for (float v : values) {
    EXPECT_EQ(v, 0.0f);
  }
  struct Point {
    int x, y;
  };
  Point* p = arena.make<Point>(Point{3, 4}).value();
  EXPECT_EQ(p->x + p->y, 7);
  EXPECT_TRUE(aligned_to(p, alignof(Point)));
}

TEST(Arena, WorksOverCallerMemoryAtAnyAlignment) {
  alignas(64) std::byte buffer[128];
  auto arena = Arena::over(std::span<std::byte>(buffer + 1, 100)).value();
  void* p = arena.allocate(8, 32).value();
  EXPECT_TRUE(aligned_to(p, 32));
  EXPECT_GE(static_cast<std::byte*>(p), buffer + 1);
  EXPECT_LE(static_cast<std::byte*>(p) + 8, buffer + 101);
  EXPECT_EQ(arena.allocate(100, 1).error(), Error::capacity_exceeded);
}

TEST(Arena, MovedFromArenaOwnsNothing) {
  auto a = Arena::create(64).value();
  ASSERT_TRUE(a.allocate(8, 8));
  Arena b = std::move(a);
  EXPECT_EQ(b.used(), 8u);
  EXPECT_EQ(a.capacity(), 0u);  // NOLINT(bugprone-use-after-move): documented state
  EXPECT_EQ(a.allocate(1, 1).error(), Error::capacity_exceeded);
}

}  // namespace
