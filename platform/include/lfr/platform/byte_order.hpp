#pragma once
// Fixed-width fields of file and wire formats, read and written byte by byte: no alignment
// needed, and the same bytes on every host, whatever its own byte order. Big-endian (network
// order) for GVCP/GVSP, little-endian for the .lf and .lfm files and the ToF frame protocol.
// On a little-endian host a field is read at run time as one memcpy (and a byte swap where it
// is big-endian): GCC 12 does not fold the byte loops into single loads (measured where the
// CPU renderer reads a block-coded map's words per texel, lfr/lf/storage/block_texels.hpp and
// etc_texels.hpp); constant evaluation and big-endian hosts take the byte loops, which give
// the same values.
// ByteReader and ByteWriter (byte_io.hpp) put a bounded cursor on top.
//
// Every function takes a pointer to any one-byte type (std::byte, std::uint8_t, char), so the
// formats' spans of either kind need no casts at the call site. The caller guarantees that
// the bytes exist; bounds are ByteReader's and ByteWriter's business.

#include <bit>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

namespace lfr {

// The byte types a format's buffer may be made of.
template <class B>
concept ByteLike =
    std::same_as<std::remove_cv_t<B>, std::byte> || std::same_as < std::remove_cv_t<B>,
unsigned char > || std::same_as<std::remove_cv_t<B>, signed char> ||
    std::same_as<std::remove_cv_t<B>, char>;

// The values a format stores: integers of 1, 2, 4 or 8 bytes and IEEE float and double
// (bool is not one: its byte value is not a format's business).
template <class T>
concept ByteField = (std::integral<T> && !std::same_as<T, bool>) || std::same_as<T, float> ||
                    std::same_as<T, double>;

static_assert(sizeof(float) == 4 && sizeof(double) == 8 && std::numeric_limits<float>::is_iec559 &&
                  std::numeric_limits<double>::is_iec559,
              "formats store IEEE 754 binary32/binary64");

namespace detail {

template <ByteLike B>
[[nodiscard]] constexpr std::uint8_t byte_at(const B* p, std::size_t i) noexcept {
  return static_cast<std::uint8_t>(p[i]);
}

template <ByteLike B>
constexpr void set_byte(B* p, std::size_t i, std::uint64_t v) noexcept {
  p[i] = static_cast<B>(static_cast<std::uint8_t>(v & 0xFFU));
}

// The unsigned integer of a field's width, through which every field is read and written.
template <std::size_t N>
using UnsignedOf = std::conditional_t<
    N == 1, std::uint8_t,
    std::conditional_t<N == 2, std::uint16_t,
                       std::conditional_t<N == 4, std::uint32_t, std::uint64_t>>>;

template <std::unsigned_integral U, ByteLike B>
[[nodiscard]] constexpr U load_le(const B* p) noexcept {
  if constexpr (std::endian::native == std::endian::little) {
    if (!std::is_constant_evaluated()) {
      U host = 0;
      std::memcpy(&host, p, sizeof host);
      return host;
    }
  }
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < sizeof(U); ++i) {
    v |= std::uint64_t{byte_at(p, i)} << (8 * i);
  }
  return static_cast<U>(v);
}

// U's bytes in the other order (GCC and Clang make each one instruction).
template <std::unsigned_integral U>
[[nodiscard]] constexpr U byte_swapped(U v) noexcept {
  if constexpr (sizeof(U) == 1) {
    return v;
  } else if constexpr (sizeof(U) == 2) {
    return __builtin_bswap16(v);
  } else if constexpr (sizeof(U) == 4) {
    return __builtin_bswap32(v);
  } else {
    return __builtin_bswap64(v);
  }
}

template <std::unsigned_integral U, ByteLike B>
[[nodiscard]] constexpr U load_be(const B* p) noexcept {
  if constexpr (std::endian::native == std::endian::little) {
    if (!std::is_constant_evaluated()) {
      U host = 0;
      std::memcpy(&host, p, sizeof host);
      return byte_swapped(host);
    }
  }
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < sizeof(U); ++i) {
    v = (v << 8) | byte_at(p, i);
  }
  return static_cast<U>(v);
}

template <std::unsigned_integral U, ByteLike B>
constexpr void store_le(B* p, U v) noexcept {
  for (std::size_t i = 0; i < sizeof(U); ++i) {
    set_byte(p, i, std::uint64_t{v} >> (8 * i));
  }
}

template <std::unsigned_integral U, ByteLike B>
constexpr void store_be(B* p, U v) noexcept {
  for (std::size_t i = 0; i < sizeof(U); ++i) {
    set_byte(p, i, std::uint64_t{v} >> (8 * (sizeof(U) - 1 - i)));
  }
}

}  // namespace detail

// Little-endian.
template <ByteLike B>
[[nodiscard]] constexpr std::uint16_t get_le16(const B* p) noexcept {
  return detail::load_le<std::uint16_t>(p);
}
template <ByteLike B>
[[nodiscard]] constexpr std::uint32_t get_le32(const B* p) noexcept {
  return detail::load_le<std::uint32_t>(p);
}
template <ByteLike B>
[[nodiscard]] constexpr std::uint64_t get_le64(const B* p) noexcept {
  return detail::load_le<std::uint64_t>(p);
}
template <ByteLike B>
constexpr void put_le16(B* p, std::uint16_t v) noexcept {
  detail::store_le(p, v);
}
template <ByteLike B>
constexpr void put_le32(B* p, std::uint32_t v) noexcept {
  detail::store_le(p, v);
}
template <ByteLike B>
constexpr void put_le64(B* p, std::uint64_t v) noexcept {
  detail::store_le(p, v);
}

// Big-endian (network order).
template <ByteLike B>
[[nodiscard]] constexpr std::uint16_t get_be16(const B* p) noexcept {
  return detail::load_be<std::uint16_t>(p);
}
template <ByteLike B>
[[nodiscard]] constexpr std::uint32_t get_be32(const B* p) noexcept {
  return detail::load_be<std::uint32_t>(p);
}
template <ByteLike B>
[[nodiscard]] constexpr std::uint64_t get_be64(const B* p) noexcept {
  return detail::load_be<std::uint64_t>(p);
}
template <ByteLike B>
constexpr void put_be16(B* p, std::uint16_t v) noexcept {
  detail::store_be(p, v);
}
template <ByteLike B>
constexpr void put_be32(B* p, std::uint32_t v) noexcept {
  detail::store_be(p, v);
}
template <ByteLike B>
constexpr void put_be64(B* p, std::uint64_t v) noexcept {
  detail::store_be(p, v);
}

// Any field type, little-endian: signed integers as their two's complement bits, float and
// double as their IEEE bits (std::bit_cast, so a NaN's payload survives the round trip).
// The generic forms are what ByteReader and ByteWriter use, so that the type of the variable
// read into or written from fixes the width and a field cannot be read at the wrong one.
template <ByteField T, ByteLike B>
[[nodiscard]] constexpr T get_le(const B* p) noexcept {
  using U = detail::UnsignedOf<sizeof(T)>;
  const U bits = detail::load_le<U>(p);
  if constexpr (std::floating_point<T>) {
    return std::bit_cast<T>(bits);
  } else {
    return static_cast<T>(bits);  // modulo 2^N: two's complement for signed T
  }
}
template <ByteField T, ByteLike B>
constexpr void put_le(B* p, T v) noexcept {
  using U = detail::UnsignedOf<sizeof(T)>;
  if constexpr (std::floating_point<T>) {
    detail::store_le(p, std::bit_cast<U>(v));
  } else {
    detail::store_le(p, static_cast<U>(v));
  }
}

}  // namespace lfr
