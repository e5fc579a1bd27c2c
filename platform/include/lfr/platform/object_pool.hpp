#pragma once
// ObjectPool<T, N>: N objects' worth of storage reserved up front; acquire() constructs one
// in a free slot, release() destroys it and returns the slot. Handing back a pointer the
// pool does not own, or one already released, is an error value, not heap corruption.
// Single-threaded by design: pass objects between threads through an SpscQueue.

#include <bitset>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>

#include "lfr/platform/detail/slot_array.hpp"
#include "lfr/platform/error.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr {

template <class T, std::size_t N>
class ObjectPool {
  static_assert(N > 0, "an ObjectPool needs room for at least one object");

 public:
  // Deleter for PoolPtr: returns the object to its pool.
  class Releaser {
   public:
    Releaser() = default;
    explicit Releaser(ObjectPool* pool) noexcept : pool_(pool) {}
    void operator()(T* p) const noexcept {
      if (pool_ != nullptr) {
        const bool released = pool_->release(p).has_value();
        LFR_ASSERT(released, "a PoolPtr holds an object of its own pool, released once");
      }
    }

   private:
    ObjectPool* pool_ = nullptr;
  };
  using PoolPtr = std::unique_ptr<T, Releaser>;

  ObjectPool() noexcept {
    for (std::size_t i = 0; i < N; ++i) {
      free_[i] = static_cast<Index>(N - 1 - i);  // lowest slots first
    }
    free_count_ = N;
  }
  ObjectPool(const ObjectPool&) = delete;
  ObjectPool& operator=(const ObjectPool&) = delete;
  ~ObjectPool() {
    for (std::size_t i = 0; i < N; ++i) {
      if (in_use_.test(i)) {
        slots_.destroy(i);
      }
    }
  }

  static constexpr std::size_t capacity() noexcept { return N; }
  [[nodiscard]] std::size_t available() const noexcept { return free_count_; }
  [[nodiscard]] std::size_t in_use() const noexcept { return N - free_count_; }

  template <class... Args>
  expected<T*, Error> acquire(Args&&... args) {
    if (free_count_ == 0) {
      return unexpected(Error::capacity_exceeded);
    }
    const std::size_t i = free_[--free_count_];
    in_use_.set(i);
    return slots_.construct(i, std::forward<Args>(args)...);
  }

  template <class... Args>
  expected<PoolPtr, Error> acquire_unique(Args&&... args) {
    return acquire(std::forward<Args>(args)...).transform([this](T* p) {
      return PoolPtr(p, Releaser(this));
    });
  }

  expected<void, Error> release(T* p) noexcept {
    const std::size_t i = slots_.index_of(p);
    if (i == N) {
      return unexpected(Error::not_owned);
    }
    if (!in_use_.test(i)) {
      return unexpected(Error::double_release);
    }
    slots_.destroy(i);
    in_use_.reset(i);
    free_[free_count_++] = static_cast<Index>(i);
    return {};
  }

  [[nodiscard]] bool owns(const T* p) const noexcept {
    const std::size_t i = slots_.index_of(p);
    return i < N && in_use_.test(i);
  }

 private:
  using Index = std::conditional_t<(N <= 0xFFFFu), std::uint16_t, std::uint32_t>;

  detail::SlotArray<T, N> slots_;
  Index free_[N];
  std::size_t free_count_ = 0;
  std::bitset<N> in_use_;
};

}  // namespace lfr
