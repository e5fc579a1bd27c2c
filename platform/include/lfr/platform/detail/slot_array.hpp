#pragma once
// Raw, correctly aligned storage for N objects of T that are constructed and destroyed one
// by one: the common base of the fixed-capacity containers (no default construction of
// unused slots, no heap).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <utility>

namespace lfr::detail {

template <class T, std::size_t N>
class SlotArray {
 public:
  SlotArray() = default;
  SlotArray(const SlotArray&) = delete;
  SlotArray& operator=(const SlotArray&) = delete;

  [[nodiscard]] T* slot(std::size_t i) noexcept {
    return std::launder(reinterpret_cast<T*>(bytes_ + i * sizeof(T)));
  }
  [[nodiscard]] const T* slot(std::size_t i) const noexcept {
    return std::launder(reinterpret_cast<const T*>(bytes_ + i * sizeof(T)));
  }
  template <class... Args>
  T* construct(std::size_t i, Args&&... args) {
    return std::construct_at(reinterpret_cast<T*>(bytes_ + i * sizeof(T)),
                             std::forward<Args>(args)...);
  }
  void destroy(std::size_t i) noexcept { std::destroy_at(slot(i)); }
  // Index of a pointer that lies on a slot boundary inside this array, or N when it does not.
  [[nodiscard]] std::size_t index_of(const T* p) const noexcept {
    // Integer comparison: relational operators on pointers into other objects are unspecified.
    const auto addr = reinterpret_cast<std::uintptr_t>(p);
    const auto base = reinterpret_cast<std::uintptr_t>(bytes_);
    if (addr < base || addr >= base + sizeof(bytes_)) {
      return N;
    }
    const std::size_t offset = addr - base;
    return offset % sizeof(T) == 0 ? offset / sizeof(T) : N;
  }

 private:
  alignas(T) std::byte bytes_[N * sizeof(T)];
};

}  // namespace lfr::detail
