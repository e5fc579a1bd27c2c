#include "lfr/platform/byte_order.hpp"

#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace {

using Bytes8 = std::array<std::uint8_t, 8>;

// Known answers: the least significant byte first (LE) or last (BE), whatever the host.
TEST(ByteOrder, LittleEndianKnownAnswers) {
  Bytes8 b{};
  lfr::put_le16(b.data(), 0x0102);
  EXPECT_EQ(b[0], 0x02);
  EXPECT_EQ(b[1], 0x01);
  lfr::put_le32(b.data(), 0x01020304U);
  EXPECT_EQ(b, (Bytes8{0x04, 0x03, 0x02, 0x01, 0x00, 0x00, 0x00, 0x00}));
  lfr::put_le64(b.data(), 0x0102030405060708ULL);
  EXPECT_EQ(b, (Bytes8{0x08, 0x07, 0x06, 0x05, 0x04, 0x03, 0x02, 0x01}));

  const Bytes8 in = {0xF1, 0xE2, 0xD3, 0xC4, 0xB5, 0xA6, 0x97, 0x88};
  EXPECT_EQ(lfr::get_le16(in.data()), 0xE2F1);
  EXPECT_EQ(lfr::get_le32(in.data()), 0xC4D3E2F1U);
  EXPECT_EQ(lfr::get_le64(in.data()), 0x8897A6B5C4D3E2F1ULL);
}

TEST(ByteOrder, BigEndianKnownAnswers) {
  Bytes8 b{};
  lfr::put_be16(b.data(), 0x0102);
  EXPECT_EQ(b[0], 0x01);
  EXPECT_EQ(b[1], 0x02);
  lfr::put_be32(b.data(), 0x01020304U);
  EXPECT_EQ(b, (Bytes8{0x01, 0x02, 0x03, 0x04, 0x00, 0x00, 0x00, 0x00}));
  lfr::put_be64(b.data(), 0x0102030405060708ULL);
  EXPECT_EQ(b, (Bytes8{0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08}));

  const Bytes8 in = {0xF1, 0xE2, 0xD3, 0xC4, 0xB5, 0xA6, 0x97, 0x88};
  EXPECT_EQ(lfr::get_be16(in.data()), 0xF1E2);
  EXPECT_EQ(lfr::get_be32(in.data()), 0xF1E2D3C4U);
  EXPECT_EQ(lfr::get_be64(in.data()), 0xF1E2D3C4B5A69788ULL);
}

// The same on std::byte and char buffers, and at an odd (unaligned) address.
TEST(ByteOrder, AnyByteTypeAndUnaligned) {
  std::array<std::byte, 9> b{};
  lfr::put_le32(b.data() + 1, 0xA1B2C3D4U);
  EXPECT_EQ(b[1], std::byte{0xD4});
  EXPECT_EQ(b[4], std::byte{0xA1});
  EXPECT_EQ(lfr::get_le32(b.data() + 1), 0xA1B2C3D4U);
  std::array<char, 3> c{};
  lfr::put_be16(c.data() + 1, 0xFF80);
  EXPECT_EQ(lfr::get_be16(c.data() + 1), 0xFF80);
  EXPECT_EQ(lfr::get_le16(c.data() + 1), 0x80FF);
}

// constexpr: usable for compile-time tables and checks.
constexpr std::uint32_t round_trip_le32(std::uint32_t v) {
  std::array<std::uint8_t, 4> b{};
  lfr::put_le32(b.data(), v);
  return lfr::get_le32(b.data());
}
static_assert(round_trip_le32(0xDEADBEEFU) == 0xDEADBEEFU);
static_assert(lfr::get_be16(std::array<std::uint8_t, 2>{0x12, 0x34}.data()) == 0x1234);

template <class T>
T round_trip(T v) {
  std::array<std::uint8_t, sizeof(T)> b{};
  lfr::put_le(b.data(), v);
  return lfr::get_le<T>(b.data());
}

TEST(ByteOrder, RoundTripsEveryWidth) {
  for (const std::uint16_t v : {std::uint16_t{0}, std::uint16_t{1}, std::uint16_t{0x8001},
                                std::numeric_limits<std::uint16_t>::max()}) {
    std::array<std::uint8_t, 2> b{};
    lfr::put_le16(b.data(), v);
    EXPECT_EQ(lfr::get_le16(b.data()), v);
    lfr::put_be16(b.data(), v);
    EXPECT_EQ(lfr::get_be16(b.data()), v);
  }
  for (const std::uint32_t v : {0U, 1U, 0x80000001U, std::numeric_limits<std::uint32_t>::max()}) {
    std::array<std::uint8_t, 4> b{};
    lfr::put_le32(b.data(), v);
    EXPECT_EQ(lfr::get_le32(b.data()), v);
    lfr::put_be32(b.data(), v);
    EXPECT_EQ(lfr::get_be32(b.data()), v);
  }
  for (const std::uint64_t v :
       {std::uint64_t{0}, std::uint64_t{1}, std::uint64_t{0x8000000000000001ULL},
        std::numeric_limits<std::uint64_t>::max()}) {
    std::array<std::uint8_t, 8> b{};
    lfr::put_le64(b.data(), v);
    EXPECT_EQ(lfr::get_le64(b.data()), v);
    lfr::put_be64(b.data(), v);
    EXPECT_EQ(lfr::get_be64(b.data()), v);
  }
  EXPECT_EQ(round_trip(std::uint8_t{0xAB}), 0xAB);
  EXPECT_EQ(round_trip(std::int8_t{-128}), -128);
  EXPECT_EQ(round_trip(std::int16_t{-2}), -2);
  EXPECT_EQ(round_trip(std::numeric_limits<std::int32_t>::min()),
            std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ(round_trip(std::int64_t{-1234567890123LL}), -1234567890123LL);
}

// Signed values are stored as their two's complement bits.
TEST(ByteOrder, SignedKnownAnswer) {
  std::array<std::uint8_t, 2> b{};
  lfr::put_le(b.data(), std::int16_t{-2});
  EXPECT_EQ(b[0], 0xFE);
  EXPECT_EQ(b[1], 0xFF);
}

TEST(ByteOrder, FloatAndDouble) {
  std::array<std::uint8_t, 8> b{};
  lfr::put_le(b.data(), 1.0f);  // 0x3F800000
  EXPECT_EQ(lfr::get_le32(b.data()), 0x3F800000U);
  EXPECT_EQ(b[3], 0x3F);
  lfr::put_le(b.data(), -2.0);  // 0xC000000000000000
  EXPECT_EQ(lfr::get_le64(b.data()), 0xC000000000000000ULL);
  EXPECT_EQ(b[7], 0xC0);

  for (const float f :
       {0.0f, -0.0f, 3.14159f, -1e-38f, std::numeric_limits<float>::max(),
        std::numeric_limits<float>::denorm_min(), std::numeric_limits<float>::infinity()}) {
    EXPECT_EQ(std::bit_cast<std::uint32_t>(round_trip(f)), std::bit_cast<std::uint32_t>(f));
  }
  for (const double d : {0.0, -0.0, 2.718281828459045, std::numeric_limits<double>::lowest(),
                         std::numeric_limits<double>::denorm_min()}) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(round_trip(d)), std::bit_cast<std::uint64_t>(d));
  }
  // A NaN keeps its bits (payload and sign) through the round trip.
  const auto nan = std::bit_cast<float>(0xFFC00123U);
  EXPECT_TRUE(std::isnan(round_trip(nan)));
  EXPECT_EQ(std::bit_cast<std::uint32_t>(round_trip(nan)), 0xFFC00123U);
}

}  // namespace
