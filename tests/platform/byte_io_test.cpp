#include "lfr/platform/byte_io.hpp"

#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cstdint>
#include <span>
#include <string>

namespace {

using lfr::ByteAppender;
using lfr::ByteReader;
using lfr::ByteWriter;

// One field of every kind, written and read back in order.
TEST(ByteIo, WriterAndReaderRoundTripEveryField) {
  std::array<std::byte, 1 + 2 + 4 + 8 + 2 + 4 + 8 + 4 + 8 + 3> buffer{};
  ByteWriter w(buffer);
  const std::array<char, 3> tag = {'a', 'b', 'c'};
  EXPECT_TRUE(w.write(std::uint8_t{0xA5}));
  EXPECT_TRUE(w.write(std::uint16_t{0xBEEF}));
  EXPECT_TRUE(w.write(std::uint32_t{0xDEADBEEFU}));
  EXPECT_TRUE(w.write(std::uint64_t{0x0123456789ABCDEFULL}));
  EXPECT_TRUE(w.write(std::int16_t{-3}));
  EXPECT_TRUE(w.write(std::int32_t{-70000}));
  EXPECT_TRUE(w.write(std::int64_t{-5}));
  EXPECT_TRUE(w.write(1.5f));
  EXPECT_TRUE(w.write(-0.25));
  EXPECT_TRUE(w.write_bytes(std::span(tag)));
  EXPECT_TRUE(w.ok());
  EXPECT_EQ(w.remaining(), 0U);
  EXPECT_EQ(w.position(), buffer.size());
  EXPECT_EQ(buffer[1], std::byte{0xEF});  // little-endian
  EXPECT_EQ(buffer[2], std::byte{0xBE});

  ByteReader r(buffer);
  std::uint8_t u8 = 0;
  std::uint16_t u16 = 0;
  std::uint32_t u32 = 0;
  std::uint64_t u64 = 0;
  std::int16_t i16 = 0;
  std::int32_t i32 = 0;
  std::int64_t i64 = 0;
  float f = 0.0f;
  double d = 0.0;
  std::array<char, 3> got{};
  EXPECT_TRUE(r.read(u8) && r.read(u16) && r.read(u32) && r.read(u64) && r.read(i16) &&
              r.read(i32) && r.read(i64) && r.read(f) && r.read(d) && r.read_bytes(std::span(got)));
  EXPECT_EQ(u8, 0xA5);
  EXPECT_EQ(u16, 0xBEEF);
  EXPECT_EQ(u32, 0xDEADBEEFU);
  EXPECT_EQ(u64, 0x0123456789ABCDEFULL);
  EXPECT_EQ(i16, -3);
  EXPECT_EQ(i32, -70000);
  EXPECT_EQ(i64, -5);
  EXPECT_EQ(f, 1.5f);
  EXPECT_EQ(d, -0.25);
  EXPECT_EQ(got, tag);
  EXPECT_TRUE(r.done());
  EXPECT_EQ(r.remaining(), 0U);
}

TEST(ByteIo, ReaderKnownAnswerOverUint8) {
  const std::array<std::uint8_t, 6> bytes = {0x02, 0x01, 0x04, 0x03, 0x02, 0x01};
  ByteReader r(bytes);
  std::uint16_t a = 0;
  std::uint32_t b = 0;
  ASSERT_TRUE(r.read(a));
  EXPECT_EQ(a, 0x0102);
  EXPECT_EQ(r.position(), 2U);
  ASSERT_TRUE(r.read(b));
  EXPECT_EQ(b, 0x01020304U);
  EXPECT_TRUE(r.done());
}

// A read that does not fit is refused whole: nothing consumed, the destination untouched,
// and a smaller read that fits still works.
TEST(ByteIo, ReadsPastTheEndAreRefused) {
  const std::array<std::byte, 3> bytes = {std::byte{1}, std::byte{2}, std::byte{3}};
  ByteReader r(bytes);
  std::uint32_t v = 0x11111111U;
  EXPECT_FALSE(r.read(v));
  EXPECT_EQ(v, 0x11111111U);
  EXPECT_EQ(r.position(), 0U);
  std::uint16_t h = 0;
  EXPECT_TRUE(r.read(h));
  EXPECT_EQ(h, 0x0201);
  EXPECT_FALSE(r.read(h));  // one byte left
  EXPECT_EQ(h, 0x0201);
  std::array<std::uint8_t, 2> two{9, 9};
  EXPECT_FALSE(r.read_bytes(std::span(two)));
  EXPECT_EQ(two[0], 9);
  std::span<const std::byte> view;
  EXPECT_FALSE(r.take(2, view));
  EXPECT_TRUE(view.empty());
  EXPECT_FALSE(r.skip(2));
  EXPECT_EQ(r.remaining(), 1U);
  // Exactly at the end is fine.
  EXPECT_TRUE(r.take(1, view));
  ASSERT_EQ(view.size(), 1U);
  EXPECT_EQ(view[0], std::byte{3});
  EXPECT_EQ(view.data(), bytes.data() + 2);  // in place, no copy
  EXPECT_TRUE(r.done());
  EXPECT_TRUE(r.skip(0));
  EXPECT_FALSE(r.skip(1));
  std::uint8_t b = 7;
  EXPECT_FALSE(r.read(b));
  EXPECT_EQ(b, 7);
}

TEST(ByteIo, SkipAdvances) {
  const std::array<std::uint8_t, 5> bytes = {0xFF, 0xFF, 0xFF, 0x34, 0x12};
  ByteReader r(bytes);
  ASSERT_TRUE(r.skip(3));
  std::uint16_t v = 0;
  ASSERT_TRUE(r.read(v));
  EXPECT_EQ(v, 0x1234);
  EXPECT_TRUE(r.done());
}

TEST(ByteIo, ReaderOverAnEmptySpan) {
  for (ByteReader r : {ByteReader{}, ByteReader(std::span<const std::byte>{})}) {
    EXPECT_TRUE(r.done());
    EXPECT_EQ(r.size(), 0U);
    EXPECT_EQ(r.remaining(), 0U);
    std::uint8_t b = 5;
    EXPECT_FALSE(r.read(b));
    EXPECT_EQ(b, 5);
    double d = 1.0;
    EXPECT_FALSE(r.read(d));
    std::span<const std::byte> view;
    EXPECT_TRUE(r.take(0, view));
    EXPECT_FALSE(r.take(1, view));
    EXPECT_TRUE(r.skip(0));
    EXPECT_FALSE(r.skip(1));
    EXPECT_TRUE(r.read_bytes(std::span<std::byte>{}));
    EXPECT_EQ(r.position(), 0U);
  }
}

// A write that does not fit writes nothing, and the refusal sticks so that no later write
// lands at the wrong offset.
TEST(ByteIo, WritesPastTheEndAreRefused) {
  std::array<std::uint8_t, 6> buffer{};
  buffer.fill(0xCC);
  ByteWriter w{std::span(buffer).first(5)};
  EXPECT_TRUE(w.write(std::uint32_t{0x04030201U}));
  EXPECT_TRUE(w.ok());
  EXPECT_FALSE(w.write(std::uint16_t{0xFFFF}));  // one byte left
  EXPECT_FALSE(w.ok());
  EXPECT_FALSE(w.write(std::uint8_t{0xEE}));  // would fit, but the writer has failed
  EXPECT_FALSE(w.write_zeros(1));
  EXPECT_EQ(w.position(), 4U);
  EXPECT_EQ(buffer, (std::array<std::uint8_t, 6>{0x01, 0x02, 0x03, 0x04, 0xCC, 0xCC}));
}

TEST(ByteIo, WriterExactlyFillsItsSpan) {
  std::array<std::byte, 4> buffer{};
  ByteWriter w(buffer);
  EXPECT_TRUE(w.write_zeros(2));
  EXPECT_TRUE(w.write(std::int16_t{-2}));
  EXPECT_TRUE(w.ok());
  EXPECT_EQ(w.remaining(), 0U);
  EXPECT_EQ(w.written().size(), 4U);
  EXPECT_EQ(buffer[2], std::byte{0xFE});
  EXPECT_EQ(buffer[3], std::byte{0xFF});
  const std::array<std::byte, 1> one{};
  EXPECT_FALSE(w.write_bytes(std::span(one)));
  EXPECT_FALSE(w.ok());
}

TEST(ByteIo, WriterOverAnEmptySpan) {
  ByteWriter w(std::span<std::byte>{});
  EXPECT_TRUE(w.write_zeros(0));
  EXPECT_TRUE(w.ok());
  EXPECT_FALSE(w.write(std::uint8_t{1}));
  EXPECT_FALSE(w.ok());
  EXPECT_EQ(w.position(), 0U);
}

TEST(ByteIo, AppenderWritesWhatTheFixedWriterWrites) {
  std::string s = "x";  // appends after what is there
  ByteAppender a(s);
  a.write(std::uint16_t{0x0102});
  a.write(-1.0f);
  a.write_zeros(2);
  const std::array<std::uint8_t, 2> raw = {0xAB, 0xCD};
  a.write_bytes(std::span(raw));
  ASSERT_EQ(a.size(), 11U);
  EXPECT_EQ(a.bytes().size(), 11U);

  std::array<std::byte, 10> fixed{};
  ByteWriter w(fixed);
  w.write(std::uint16_t{0x0102});
  w.write(-1.0f);
  w.write_zeros(2);
  w.write_bytes(std::span(raw));
  ASSERT_TRUE(w.ok());
  EXPECT_EQ(s[0], 'x');
  for (std::size_t i = 0; i < fixed.size(); ++i) {
    EXPECT_EQ(static_cast<std::uint8_t>(s[i + 1]), static_cast<std::uint8_t>(fixed[i])) << i;
  }
  EXPECT_EQ(static_cast<std::uint8_t>(s[1]), 0x02);
  EXPECT_EQ(static_cast<std::uint8_t>(s[6]), 0xBF);  // -1.0f is 0xBF800000
}

}  // namespace
