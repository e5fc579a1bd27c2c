#pragma once
// RingBuffer<T, N>: a single-threaded FIFO of fixed capacity N inside the object.
// push() refuses when full; push_overwrite() drops the oldest element instead (for
// histories such as "the last N frame timings"). For two threads use SpscQueue.

#include <cstddef>
#include <utility>

#include "lfr/platform/detail/slot_array.hpp"
#include "lfr/platform/error.hpp"
#include "lfr/platform/expected.hpp"
#include "lfr/platform/panic.hpp"

namespace lfr {

template <class T, std::size_t N>
class RingBuffer {
  static_assert(N > 0, "a RingBuffer needs room for at least one element");

 public:
  RingBuffer() = default;
  RingBuffer(const RingBuffer&) = delete;
  RingBuffer& operator=(const RingBuffer&) = delete;
  ~RingBuffer() { clear(); }

  static constexpr std::size_t capacity() noexcept { return N; }
  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] bool empty() const noexcept { return size_ == 0; }
  [[nodiscard]] bool full() const noexcept { return size_ == N; }

  template <class U>
  expected<void, Error> push(U&& v) {
    if (full()) {
      return unexpected(Error::full);
    }
    slots_.construct(wrap(head_ + size_), std::forward<U>(v));
    ++size_;
    return {};
  }

  // Always succeeds; returns true when the oldest element had to make room.
  template <class U>
  bool push_overwrite(U&& v) {
    if (!full()) {
      slots_.construct(wrap(head_ + size_), std::forward<U>(v));
      ++size_;
      return false;
    }
    *slots_.slot(head_) = std::forward<U>(v);
    head_ = wrap(head_ + 1);
    return true;
  }

  expected<T, Error> pop() {
    if (empty()) {
      return unexpected(Error::empty);
    }
    T out = std::move(*slots_.slot(head_));
    slots_.destroy(head_);
    head_ = wrap(head_ + 1);
    --size_;
    return out;
  }

  // i = 0 is the oldest element.
  T& operator[](std::size_t i) {
    LFR_ASSERT(i < size_, "RingBuffer index out of range");
    return *slots_.slot(wrap(head_ + i));
  }
  const T& operator[](std::size_t i) const {
    LFR_ASSERT(i < size_, "RingBuffer index out of range");
    return *slots_.slot(wrap(head_ + i));
  }
  T& front() { return (*this)[0]; }
  T& back() {
    LFR_ASSERT(size_ > 0, "RingBuffer::back() on an empty buffer");
    return (*this)[size_ - 1];
  }

  void clear() noexcept {
    while (size_ > 0) {
      slots_.destroy(head_);
      head_ = wrap(head_ + 1);
      --size_;
    }
    head_ = 0;
  }

 private:
  static constexpr std::size_t wrap(std::size_t i) noexcept { return i % N; }

  detail::SlotArray<T, N> slots_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace lfr
