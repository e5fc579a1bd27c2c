#pragma once
// FixedVector<T, N>: a vector whose capacity N is part of its type and lives inside the
// object. Growing past N is an error value, never a reallocation. (std::inplace_vector is
// C++26; until then, this.)

#include <cstddef>
#include <span>
#include <type_traits>
#include <utility>

#include "lfr/platform/detail/slot_array.hpp"
#include "lfr/platform/error.hpp"
#include "lfr/platform/expected.hpp"
#include "lfr/platform/panic.hpp"

namespace lfr {

template <class T, std::size_t N>
class FixedVector {
  static_assert(N > 0, "a FixedVector needs room for at least one element");

 public:
  using value_type = T;
  using iterator = T*;
  using const_iterator = const T*;

  FixedVector() = default;
  FixedVector(const FixedVector& other) { append_from(other); }
  FixedVector(FixedVector&& other) noexcept(std::is_nothrow_move_constructible_v<T>) {
    for (auto& v : other) {
      slots_.construct(size_++, std::move(v));
    }
    other.clear();
  }
  FixedVector& operator=(const FixedVector& other) {
    if (this != &other) {
      clear();
      append_from(other);
    }
    return *this;
  }
  FixedVector& operator=(FixedVector&& other) noexcept(std::is_nothrow_move_constructible_v<T>) {
    if (this != &other) {
      clear();
      for (auto& v : other) {
        slots_.construct(size_++, std::move(v));
      }
      other.clear();
    }
    return *this;
  }
  ~FixedVector() { clear(); }

  static constexpr std::size_t capacity() noexcept { return N; }
  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] bool empty() const noexcept { return size_ == 0; }
  [[nodiscard]] bool full() const noexcept { return size_ == N; }

  template <class... Args>
  expected<void, Error> emplace_back(Args&&... args) {
    if (full()) {
      return unexpected(Error::capacity_exceeded);
    }
    slots_.construct(size_, std::forward<Args>(args)...);
    ++size_;
    return {};
  }
  expected<void, Error> push_back(const T& v) { return emplace_back(v); }
  expected<void, Error> push_back(T&& v) { return emplace_back(std::move(v)); }

  expected<void, Error> pop_back() noexcept {
    if (empty()) {
      return unexpected(Error::empty);
    }
    slots_.destroy(--size_);
    return {};
  }

  // Grows with value-initialised elements or shrinks; beyond capacity nothing changes.
  expected<void, Error> resize(std::size_t n) {
    if (n > N) {
      return unexpected(Error::capacity_exceeded);
    }
    while (size_ > n) {
      slots_.destroy(--size_);
    }
    while (size_ < n) {
      slots_.construct(size_++);
    }
    return {};
  }

  // O(1) removal that moves the last element into the hole (order is not kept).
  expected<void, Error> erase_unordered(std::size_t i) {
    if (i >= size_) {
      return unexpected(Error::invalid_argument);
    }
    if (i != size_ - 1) {
      *slots_.slot(i) = std::move(*slots_.slot(size_ - 1));
    }
    slots_.destroy(--size_);
    return {};
  }

  void clear() noexcept {
    while (size_ > 0) {
      slots_.destroy(--size_);
    }
  }

  T& operator[](std::size_t i) {
    LFR_ASSERT(i < size_, "FixedVector index out of range");
    return *slots_.slot(i);
  }
  const T& operator[](std::size_t i) const {
    LFR_ASSERT(i < size_, "FixedVector index out of range");
    return *slots_.slot(i);
  }
  T& front() { return (*this)[0]; }
  T& back() {
    LFR_ASSERT(size_ > 0, "FixedVector::back() on an empty vector");
    return *slots_.slot(size_ - 1);
  }

  T* data() noexcept { return slots_.slot(0); }
  const T* data() const noexcept { return slots_.slot(0); }
  iterator begin() noexcept { return data(); }
  iterator end() noexcept { return data() + size_; }
  const_iterator begin() const noexcept { return data(); }
  const_iterator end() const noexcept { return data() + size_; }
  std::span<T> span() noexcept { return {data(), size_}; }
  std::span<const T> span() const noexcept { return {data(), size_}; }

 private:
  void append_from(const FixedVector& other) {
    for (const auto& v : other) {
      slots_.construct(size_++, v);
    }
  }

  detail::SlotArray<T, N> slots_;
  std::size_t size_ = 0;
};

}  // namespace lfr
