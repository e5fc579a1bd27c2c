#pragma once
// Memory for a table of tens to hundreds of megabytes made once at start and read ever after
// (a block-coded light field's decoded maps): mapped anonymously and, on Linux, advised to
// use transparent huge pages, so that its first touch faults 2 MB at a time instead of 4 KB.
// Measured: decoding a 642-camera bc1_bc4 light field, 0.70 s -> 0.27 s, most of it the page
// faults of 210 MB. Zero-filled (by the kernel) and released at destruction. Trivially
// copyable element types only: nothing is constructed or destroyed in it.

#include <cstddef>
#include <span>
#include <type_traits>
#include <utility>

#include "lfr/platform/error.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr {

namespace detail {
// `bytes` > 0 of zeroed memory, huge pages asked for; nullptr when the system refuses.
[[nodiscard]] void* map_large(std::size_t bytes) noexcept;
void unmap_large(void* p, std::size_t bytes) noexcept;
}  // namespace detail

template <class T>
class LargeBuffer {
  static_assert(std::is_trivially_copyable_v<T>, "LargeBuffer holds plain values");

 public:
  // out_of_memory when the system refuses the mapping; an empty buffer for count 0.
  static expected<LargeBuffer, Error> create(std::size_t count) noexcept {
    if (count == 0) {
      return LargeBuffer();
    }
    if (count > static_cast<std::size_t>(-1) / sizeof(T)) {
      return unexpected(Error::out_of_memory);
    }
    void* p = detail::map_large(count * sizeof(T));
    if (p == nullptr) {
      return unexpected(Error::out_of_memory);
    }
    return LargeBuffer(static_cast<T*>(p), count);
  }

  LargeBuffer() noexcept = default;
  LargeBuffer(LargeBuffer&& other) noexcept
      : data_(std::exchange(other.data_, nullptr)), size_(std::exchange(other.size_, 0)) {}
  LargeBuffer& operator=(LargeBuffer&& other) noexcept {
    if (this != &other) {
      release();
      data_ = std::exchange(other.data_, nullptr);
      size_ = std::exchange(other.size_, 0);
    }
    return *this;
  }
  LargeBuffer(const LargeBuffer&) = delete;
  LargeBuffer& operator=(const LargeBuffer&) = delete;
  ~LargeBuffer() { release(); }

  [[nodiscard]] T* data() noexcept { return data_; }
  [[nodiscard]] const T* data() const noexcept { return data_; }
  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] bool empty() const noexcept { return size_ == 0; }
  [[nodiscard]] std::span<T> span() noexcept { return {data_, size_}; }
  [[nodiscard]] std::span<const T> span() const noexcept { return {data_, size_}; }

 private:
  LargeBuffer(T* data, std::size_t size) noexcept : data_(data), size_(size) {}
  void release() noexcept {
    if (data_ != nullptr) {
      detail::unmap_large(data_, size_ * sizeof(T));
      data_ = nullptr;
      size_ = 0;
    }
  }

  T* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace lfr
