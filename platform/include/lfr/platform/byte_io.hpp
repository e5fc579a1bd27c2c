#pragma once
// Bounded cursors for reading and writing little-endian file and wire formats (the .lf and
// .lfm files, the ToF frame protocol): ByteReader over bytes the caller keeps alive,
// ByteWriter into a fixed buffer of the caller's, ByteAppender onto a growing std::string
// for the offline serialisers. The type of the variable read into or written from sets each
// field's width, so a format's code reads as its layout: one call per field, in file order.
//
// The reader and the fixed writer never touch a byte outside their span and allocate
// nothing: the parsers that use them run on untrusted input (fuzzed) and on the real-time
// path. A read or write that does not fit is refused whole and reported, never clipped.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "lfr/platform/byte_order.hpp"

namespace lfr {

// Reads fields in order from a span. A read that would run past the end returns false and
// changes neither the cursor nor the destination, so a parser can give up at the first
// false without having consumed half a field.
class ByteReader {
 public:
  constexpr ByteReader() noexcept = default;  // over nothing: every read is refused
  constexpr explicit ByteReader(std::span<const std::byte> bytes) noexcept : bytes_(bytes) {}
  explicit ByteReader(std::span<const std::uint8_t> bytes) noexcept
      : bytes_(std::as_bytes(bytes)) {}

  // One little-endian field: false, and `v` untouched, when fewer than sizeof(T) bytes remain.
  template <ByteField T>
  [[nodiscard]] constexpr bool read(T& v) noexcept {
    if (remaining() < sizeof(T)) {
      return false;
    }
    v = get_le<T>(bytes_.data() + at_);
    at_ += sizeof(T);
    return true;
  }

  // out.size() raw bytes (magic numbers, names, descriptors), copied as they are.
  template <ByteLike B, std::size_t N>
  [[nodiscard]] constexpr bool read_bytes(std::span<B, N> out) noexcept {
    if (remaining() < out.size()) {
      return false;
    }
    for (std::size_t i = 0; i < out.size(); ++i) {
      out[i] = static_cast<B>(bytes_[at_ + i]);
    }
    at_ += out.size();
    return true;
  }

  // The next n bytes in place (no copy): for checksums, reserved runs and payloads that are
  // used where they lie.
  [[nodiscard]] constexpr bool take(std::size_t n, std::span<const std::byte>& out) noexcept {
    if (remaining() < n) {
      return false;
    }
    out = bytes_.subspan(at_, n);
    at_ += n;
    return true;
  }

  [[nodiscard]] constexpr bool skip(std::size_t n) noexcept {
    if (remaining() < n) {
      return false;
    }
    at_ += n;
    return true;
  }

  [[nodiscard]] constexpr std::size_t position() const noexcept { return at_; }
  [[nodiscard]] constexpr std::size_t remaining() const noexcept { return bytes_.size() - at_; }
  [[nodiscard]] constexpr std::size_t size() const noexcept { return bytes_.size(); }
  // Everything read: what a parser asks at the end, so that trailing bytes are an error.
  [[nodiscard]] constexpr bool done() const noexcept { return at_ == bytes_.size(); }

 private:
  std::span<const std::byte> bytes_;
  std::size_t at_ = 0;  // invariant: at_ <= bytes_.size()
};

// Writes fields in order into the caller's fixed buffer. A write that does not fit is
// refused whole (nothing of it is written) and returns false; the refusal sticks, so that
// every later write is refused too (none can land at the wrong offset) and a run of writes
// needs only one check of ok() at its end.
class ByteWriter {
 public:
  constexpr explicit ByteWriter(std::span<std::byte> out) noexcept : out_(out) {}
  explicit ByteWriter(std::span<std::uint8_t> out) noexcept : out_(std::as_writable_bytes(out)) {}

  template <ByteField T>
  constexpr bool write(T v) noexcept {
    if (!fits(sizeof(T))) {
      return false;
    }
    put_le(out_.data() + at_, v);
    at_ += sizeof(T);
    return true;
  }

  template <ByteLike B, std::size_t N>
  constexpr bool write_bytes(std::span<B, N> bytes) noexcept {
    if (!fits(bytes.size())) {
      return false;
    }
    for (std::size_t i = 0; i < bytes.size(); ++i) {
      out_[at_ + i] = static_cast<std::byte>(static_cast<std::uint8_t>(bytes[i]));
    }
    at_ += bytes.size();
    return true;
  }

  constexpr bool write_zeros(std::size_t n) noexcept {
    if (!fits(n)) {
      return false;
    }
    std::fill_n(out_.begin() + static_cast<std::ptrdiff_t>(at_), n, std::byte{0});
    at_ += n;
    return true;
  }

  // No write refused so far.
  [[nodiscard]] constexpr bool ok() const noexcept { return ok_; }
  [[nodiscard]] constexpr std::size_t position() const noexcept { return at_; }
  [[nodiscard]] constexpr std::size_t remaining() const noexcept { return out_.size() - at_; }
  // The bytes written so far, e.g. for a checksum that follows them.
  [[nodiscard]] constexpr std::span<const std::byte> written() const noexcept {
    return out_.first(at_);
  }

 private:
  constexpr bool fits(std::size_t n) noexcept {
    ok_ = ok_ && remaining() >= n;
    return ok_;
  }

  std::span<std::byte> out_;
  std::size_t at_ = 0;  // invariant: at_ <= out_.size()
  bool ok_ = true;
};

// Appends fields to a std::string, which grows as needed: for serialisers that build a whole
// file in memory offline (or at least off the real-time path), where allocation is allowed.
class ByteAppender {
 public:
  explicit ByteAppender(std::string& out) noexcept : out_(&out) {}

  template <ByteField T>
  void write(T v) {
    char b[sizeof(T)] = {};
    put_le(b, v);
    out_->append(b, sizeof(T));
  }

  template <ByteLike B, std::size_t N>
  void write_bytes(std::span<B, N> bytes) {
    for (const B b : bytes) {
      out_->push_back(static_cast<char>(static_cast<std::uint8_t>(b)));
    }
  }

  void write_zeros(std::size_t n) { out_->append(n, '\0'); }

  // Bytes in the string (what was there before included).
  [[nodiscard]] std::size_t size() const noexcept { return out_->size(); }
  // The bytes so far, e.g. for a checksum that follows them.
  [[nodiscard]] std::span<const std::byte> bytes() const noexcept {
    return std::as_bytes(std::span<const char>(out_->data(), out_->size()));
  }

 private:
  std::string* out_;
};

}  // namespace lfr
