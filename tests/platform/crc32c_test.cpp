#include "lfr/platform/crc32c.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <iostream>
#include <random>
#include <string_view>
#include <vector>

namespace {

std::span<const std::byte> bytes_of(std::string_view s) {
  return std::as_bytes(std::span<const char>(s.data(), s.size()));
}

// Bit-by-bit reference, straight from the definition.
std::uint32_t crc32c_reference(std::span<const std::byte> data) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::byte b : data) {
    c ^= static_cast<std::uint32_t>(b);
    for (int k = 0; k < 8; ++k) {
      c = (c & 1u) != 0 ? (c >> 1) ^ 0x82F63B78u : c >> 1;
    }
  }
  return ~c;
}

TEST(Crc32c, MatchesTheStandardCheckValue) {
  EXPECT_EQ(lfr::crc32c(bytes_of("123456789")), 0xE3069283u);  // RFC 3720 / iSCSI check
  EXPECT_EQ(lfr::crc32c({}), 0u);
}

TEST(Crc32c, MatchesTheBitwiseReferenceAtEveryLengthAndAlignment) {
  std::mt19937 rng(7);
  std::vector<std::byte> data(300);
  for (auto& b : data) {
    b = static_cast<std::byte>(rng());
  }
  for (std::size_t offset = 0; offset < 8; ++offset) {
    for (std::size_t n = 0; n + offset <= data.size(); n += 7) {
      const auto part = std::span<const std::byte>(data).subspan(offset, n);
      ASSERT_EQ(lfr::crc32c(part), crc32c_reference(part)) << offset << "+" << n;
      ASSERT_EQ(lfr::crc32c_portable(part), crc32c_reference(part)) << offset << "+" << n;
    }
  }
}

TEST(Crc32c, TheInstructionAndTheTablesContinueEachOther) {
  // Whichever path crc32c() takes here (the test log says), a checksum begun on one path
  // continues on the other.
  std::cout << "crc32c uses the CPU's instruction: " << lfr::crc32c_uses_instruction() << '\n';
  std::mt19937 rng(11);
  std::vector<std::byte> data(1000);
  for (auto& b : data) {
    b = static_cast<std::byte>(rng());
  }
  const std::span<const std::byte> all(data);
  const std::uint32_t whole = crc32c_reference(all);
  for (std::size_t cut = 0; cut <= data.size(); cut += 37) {
    EXPECT_EQ(lfr::crc32c(all.subspan(cut), lfr::crc32c_portable(all.first(cut))), whole) << cut;
    EXPECT_EQ(lfr::crc32c_portable(all.subspan(cut), lfr::crc32c(all.first(cut))), whole) << cut;
  }
}

TEST(Crc32c, ContinuesAcrossChunks) {
  const std::string_view text = "the quick brown fox jumps over the lazy dog";
  const std::uint32_t whole = lfr::crc32c(bytes_of(text));
  const std::uint32_t first = lfr::crc32c(bytes_of(text.substr(0, 13)));
  EXPECT_EQ(lfr::crc32c(bytes_of(text.substr(13)), first), whole);
}

TEST(Crc32c, EverySingleBitFlipChangesTheChecksum) {
  std::vector<std::byte> data(64, std::byte{0x5A});
  const std::uint32_t clean = lfr::crc32c(data);
  for (std::size_t bit = 0; bit < data.size() * 8; ++bit) {
    data[bit / 8] ^= static_cast<std::byte>(1u << (bit % 8));
    EXPECT_NE(lfr::crc32c(data), clean) << bit;
    data[bit / 8] ^= static_cast<std::byte>(1u << (bit % 8));
  }
}

}  // namespace
