#include "lfr/platform/large_buffer.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <utility>

namespace {

using lfr::LargeBuffer;

TEST(LargeBuffer, IsZeroedWritableAndMovesItsMemory) {
  // 48 MB: more than one huge page, as the light fields' decoded maps are.
  constexpr std::size_t kCount = std::size_t{24} << 20;
  auto made = LargeBuffer<std::uint16_t>::create(kCount);
  ASSERT_TRUE(made);
  LargeBuffer<std::uint16_t> a = std::move(*made);
  ASSERT_EQ(a.size(), kCount);
  std::size_t nonzero = 0;
  for (std::size_t i = 0; i < kCount; i += 4096) {
    nonzero += a.data()[i] != 0 ? 1 : 0;
  }
  EXPECT_EQ(nonzero, 0u) << "fresh memory is zeroed";
  a.span().back() = 7;
  a.data()[0] = 3;
  const std::uint16_t* memory = a.data();
  LargeBuffer<std::uint16_t> b = std::move(a);
  EXPECT_TRUE(a.empty());  // NOLINT(bugprone-use-after-move): moved-from is empty, by contract
  EXPECT_EQ(b.data(), memory);
  EXPECT_EQ(b.span().back(), 7);
  EXPECT_EQ(b.data()[0], 3);
  b = LargeBuffer<std::uint16_t>();
  EXPECT_TRUE(b.empty());
}

TEST(LargeBuffer, EmptyForZeroAndRefusesWhatCannotBeMapped) {
  auto none = LargeBuffer<std::uint8_t>::create(0);
  ASSERT_TRUE(none);
  EXPECT_TRUE(none->empty());
  EXPECT_EQ(none->data(), nullptr);
  // More than the address space can hold: out_of_memory, not a crash.
  EXPECT_EQ(LargeBuffer<std::uint64_t>::create(std::size_t{1} << 62).error(),
            lfr::Error::out_of_memory);
  EXPECT_EQ(LargeBuffer<std::uint8_t>::create(std::size_t{1} << 62).error(),
            lfr::Error::out_of_memory);
}

}  // namespace
