#pragma once
// Frame buffers for a stream: `count` buffers of `bytes` each, allocated once at configure
// time and recycled: a backend acquires one per frame, the consumer releases it when done.
// Safe to use from the backend's thread and the consumer's at once (a mutex held for a few
// instructions; nothing allocates after create()).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include "lfr/hal/error.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr::hal {

class BufferPool {
 public:
  // Fails with invalid_configuration for no buffers, empty buffers, or more than 1 GiB.
  static expected<BufferPool, Error> create(std::size_t count, std::size_t bytes);

  // A free buffer's slot, or pool_exhausted.
  expected<std::size_t, Error> acquire() noexcept;
  // Returns a slot; wrong_state when it is not out (released twice, or never acquired).
  expected<void, Error> release(std::size_t slot) noexcept;

  // The slot's memory, on a 64-byte boundary (a cache line; any scalar or SIMD type).
  [[nodiscard]] std::span<std::byte> buffer(std::size_t slot) noexcept;
  [[nodiscard]] std::size_t count() const noexcept { return out_.size(); }
  [[nodiscard]] std::size_t bytes() const noexcept { return bytes_; }
  [[nodiscard]] std::size_t available() const noexcept;

 private:
  BufferPool() = default;

  std::size_t bytes_ = 0;
  std::size_t stride_ = 0;  // bytes between buffers, a multiple of 64
  std::size_t offset_ = 0;  // of the first buffer into storage_
  std::vector<std::max_align_t> storage_;
  std::vector<std::uint32_t> free_;  // a stack of free slots
  std::size_t free_count_ = 0;
  std::vector<std::uint8_t> out_;                                       // per slot: handed out
  std::unique_ptr<std::mutex> mutex_ = std::make_unique<std::mutex>();  // movable pool
};

}  // namespace lfr::hal
