#include "lfr/platform/crc32c.hpp"

#include <array>
#include <bit>
#include <cstring>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <nmmintrin.h>
#define LFR_CRC32C_X86 1
#elif defined(__aarch64__) && defined(__ARM_FEATURE_CRC32)
#include <arm_acle.h>
#define LFR_CRC32C_ARM 1
#endif

namespace lfr {
namespace {

constexpr std::uint32_t kPolynomial = 0x82F63B78u;  // reflected Castagnoli polynomial

constexpr std::array<std::array<std::uint32_t, 256>, 8> make_tables() {
  std::array<std::array<std::uint32_t, 256>, 8> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) {
      c = (c & 1u) != 0 ? (c >> 1) ^ kPolynomial : c >> 1;
    }
    t[0][i] = c;
  }
  for (std::size_t s = 1; s < 8; ++s) {
    for (std::size_t i = 0; i < 256; ++i) {
      t[s][i] = (t[s - 1][i] >> 8) ^ t[0][t[s - 1][i] & 0xFFu];
    }
  }
  return t;
}

constexpr auto kTables = make_tables();

// The CPU's own CRC32C instruction, eight bytes per step: about ten times the tables' speed,
// which is what a 200 MB light field's check at load needs. On x86-64 it is chosen at run
// time (SSE4.2: every x86-64 CPU since 2008, but not the baseline the build targets); on
// AArch64 where the build targets the CRC extension (ARMv8.1 makes it mandatory).
#if defined(LFR_CRC32C_X86)
__attribute__((target("sse4.2"))) std::uint32_t crc32c_instruction(const std::byte* p,
                                                                   std::size_t n,
                                                                   std::uint32_t c) noexcept {
  std::uint64_t c64 = c;
  for (; n >= 8; p += 8, n -= 8) {
    std::uint64_t word = 0;
    std::memcpy(&word, p, 8);
    c64 = _mm_crc32_u64(c64, word);
  }
  c = static_cast<std::uint32_t>(c64);
  for (; n > 0; ++p, --n) {
    c = _mm_crc32_u8(c, static_cast<std::uint8_t>(*p));
  }
  return c;
}
bool has_instruction() noexcept {
  static const bool has = __builtin_cpu_supports("sse4.2") != 0;
  return has;
}
#elif defined(LFR_CRC32C_ARM)
std::uint32_t crc32c_instruction(const std::byte* p, std::size_t n, std::uint32_t c) noexcept {
  for (; n >= 8; p += 8, n -= 8) {
    std::uint64_t word = 0;
    std::memcpy(&word, p, 8);
    c = __crc32cd(c, word);
  }
  for (; n > 0; ++p, --n) {
    c = __crc32cb(c, static_cast<std::uint8_t>(*p));
  }
  return c;
}
constexpr bool has_instruction() noexcept {
  return true;
}
#endif

}  // namespace

std::uint32_t crc32c_portable(std::span<const std::byte> data, std::uint32_t crc) noexcept {
  std::uint32_t c = ~crc;
  const std::byte* p = data.data();
  std::size_t n = data.size();
  // Eight bytes per step (little-endian load; on big-endian targets the byte loop is used).
  if constexpr (std::endian::native == std::endian::little) {
    while (n >= 8) {
      std::uint64_t word = 0;
      std::memcpy(&word, p, 8);
      word ^= c;
      c = kTables[7][word & 0xFFu] ^ kTables[6][(word >> 8) & 0xFFu] ^
          kTables[5][(word >> 16) & 0xFFu] ^ kTables[4][(word >> 24) & 0xFFu] ^
          kTables[3][(word >> 32) & 0xFFu] ^ kTables[2][(word >> 40) & 0xFFu] ^
          kTables[1][(word >> 48) & 0xFFu] ^ kTables[0][(word >> 56) & 0xFFu];
      p += 8;
      n -= 8;
    }
  }
  while (n-- > 0) {
    c = (c >> 8) ^ kTables[0][(c ^ static_cast<std::uint32_t>(*p++)) & 0xFFu];
  }
  return ~c;
}

bool crc32c_uses_instruction() noexcept {
#if defined(LFR_CRC32C_X86) || defined(LFR_CRC32C_ARM)
  return has_instruction();
#else
  return false;
#endif
}

std::uint32_t crc32c(std::span<const std::byte> data, std::uint32_t crc) noexcept {
#if defined(LFR_CRC32C_X86) || defined(LFR_CRC32C_ARM)
  if (has_instruction()) {
    return ~crc32c_instruction(data.data(), data.size(), ~crc);
  }
#endif
  return crc32c_portable(data, crc);
}

bool crc32c_matches(std::uint32_t stored, std::span<const std::byte> data) noexcept {
#if defined(FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION)
  static_cast<void>(stored);
  static_cast<void>(data);
  return true;
#else
  return crc32c(data) == stored;
#endif
}

}  // namespace lfr
