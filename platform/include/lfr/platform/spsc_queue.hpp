#pragma once
// SpscQueue<T, N>: a wait-free bounded queue between exactly one producer thread and one
// consumer thread (e.g. camera callback -> recognition thread). N must be a power of two.
// Indices grow monotonically and are masked, so all N slots are usable; each side keeps a
// cached copy of the other side's index to avoid touching the shared cache line per call.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <new>
#include <utility>

#include "lfr/platform/detail/slot_array.hpp"
#include "lfr/platform/error.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr {

// Fixed rather than std::hardware_destructive_interference_size, whose value may differ
// between the library and its user (GCC warns about exactly that).
inline constexpr std::size_t kCacheLine = 64;

template <class T, std::size_t N>
class SpscQueue {
  static_assert(N >= 2 && (N & (N - 1)) == 0, "SpscQueue capacity must be a power of two >= 2");

 public:
  // The slots are raw storage, constructed one by one as values are pushed.
  SpscQueue() = default;  // NOLINT(cppcoreguidelines-pro-type-member-init)
  SpscQueue(const SpscQueue&) = delete;
  SpscQueue& operator=(const SpscQueue&) = delete;
  ~SpscQueue() {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    for (std::uint64_t i = head_.load(std::memory_order_relaxed); i != tail; ++i) {
      slots_.destroy(mask(i));
    }
  }

  static constexpr std::size_t capacity() noexcept { return N; }

  // Producer side.
  template <class U>
  expected<void, Error> try_push(U&& v) {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail - producer_cached_head_ == N) {
      producer_cached_head_ = head_.load(std::memory_order_acquire);
      if (tail - producer_cached_head_ == N) {
        return unexpected(Error::full);
      }
    }
    slots_.construct(mask(tail), std::forward<U>(v));
    tail_.store(tail + 1, std::memory_order_release);
    return {};
  }

  // Consumer side.
  expected<T, Error> try_pop() {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head == consumer_cached_tail_) {
      consumer_cached_tail_ = tail_.load(std::memory_order_acquire);
      if (head == consumer_cached_tail_) {
        return unexpected(Error::empty);
      }
    }
    T out = std::move(*slots_.slot(mask(head)));
    slots_.destroy(mask(head));
    head_.store(head + 1, std::memory_order_release);
    return out;
  }

  // Approximate when called while the other side is active; exact when it is not.
  [[nodiscard]] std::size_t size() const noexcept {
    const std::uint64_t head = head_.load(std::memory_order_acquire);
    const std::uint64_t tail = tail_.load(std::memory_order_acquire);
    return static_cast<std::size_t>(tail - head);
  }
  [[nodiscard]] bool empty() const noexcept { return size() == 0; }

 private:
  static constexpr std::size_t mask(std::uint64_t i) noexcept {
    return static_cast<std::size_t>(i & (N - 1));
  }

  // One cache line per side: what a side writes sits with what only it reads.
  alignas(kCacheLine) std::atomic<std::uint64_t> head_{0};  // written by the consumer
  std::uint64_t consumer_cached_tail_ = 0;                  // consumer's view of tail_
  alignas(kCacheLine) std::atomic<std::uint64_t> tail_{0};  // written by the producer
  std::uint64_t producer_cached_head_ = 0;                  // producer's view of head_
  alignas(kCacheLine) detail::SlotArray<T, N> slots_;
};

}  // namespace lfr
