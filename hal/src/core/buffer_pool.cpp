#include "lfr/hal/core/buffer_pool.hpp"

namespace lfr::hal {

expected<BufferPool, Error> BufferPool::create(std::size_t count, std::size_t bytes) {
  constexpr std::size_t kMaxBytes = std::size_t{1} << 30;
  if (count == 0 || bytes == 0 || count > kMaxBytes / bytes || count >= (std::size_t{1} << 31)) {
    return unexpected(Error::invalid_configuration);
  }
  BufferPool pool;
  pool.bytes_ = bytes;
  pool.stride_ = (bytes + 63) / 64 * 64;  // each buffer on its own cache lines
  pool.storage_.resize((pool.stride_ * count + 64) / sizeof(std::max_align_t) + 1);
  const auto address = reinterpret_cast<std::uintptr_t>(pool.storage_.data());
  pool.offset_ = (64 - address % 64) % 64;  // the first buffer on a cache line
  pool.free_.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    pool.free_[i] = static_cast<std::uint32_t>(count - 1 - i);  // lowest slots first
  }
  pool.free_count_ = count;
  pool.out_.assign(count, 0);
  return pool;
}

expected<std::size_t, Error> BufferPool::acquire() noexcept {
  const std::lock_guard lock(*mutex_);
  if (free_count_ == 0) {
    return unexpected(Error::pool_exhausted);
  }
  const std::size_t slot = free_[--free_count_];
  out_[slot] = 1;
  return slot;
}

expected<void, Error> BufferPool::release(std::size_t slot) noexcept {
  const std::lock_guard lock(*mutex_);
  if (slot >= out_.size() || out_[slot] == 0) {
    return unexpected(Error::wrong_state);
  }
  out_[slot] = 0;
  free_[free_count_++] = static_cast<std::uint32_t>(slot);
  return {};
}

std::span<std::byte> BufferPool::buffer(std::size_t slot) noexcept {
  auto* base = reinterpret_cast<std::byte*>(storage_.data());
  return {base + offset_ + slot * stride_, bytes_};
}

std::size_t BufferPool::available() const noexcept {
  const std::lock_guard lock(*mutex_);
  return free_count_;
}

}  // namespace lfr::hal
