#pragma once
// Arena: a bump allocator over one block obtained at init. Allocation is a pointer bump;
// memory comes back all at once (reset) or back to a mark (rewind), e.g. once per frame.
//
// Why not std::pmr::monotonic_buffer_resource over a fixed buffer with
// null_memory_resource() upstream? On exhaustion it throws std::bad_alloc, and no
// exception may cross the real-time path; here exhaustion is an error value. The arena
// also reports its high-water mark, which sizes the block for the next configuration.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <span>
#include <type_traits>
#include <utility>

#include "lfr/platform/error.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr {

class Arena {
 public:
  // A position to rewind to; only valid for the arena that made it.
  struct Mark {
    std::size_t offset;
  };

  // Allocates the block once. Capacity 0 is an error (it could never serve a request).
  static expected<Arena, Error> create(std::size_t capacity_bytes);
  // Uses caller-owned memory (static buffers, a pool carved out at boot); nothing is freed.
  static expected<Arena, Error> over(std::span<std::byte> buffer);

  // A moved-from arena is empty (capacity 0), never a second owner of the block.
  Arena(Arena&& other) noexcept { *this = std::move(other); }
  Arena& operator=(Arena&& other) noexcept {
    if (this != &other) {
      owned_ = std::move(other.owned_);
      base_ = std::exchange(other.base_, nullptr);
      capacity_ = std::exchange(other.capacity_, 0);
      used_ = std::exchange(other.used_, 0);
      high_water_ = std::exchange(other.high_water_, 0);
    }
    return *this;
  }
  Arena(const Arena&) = delete;
  Arena& operator=(const Arena&) = delete;
  ~Arena() = default;

  // `alignment` must be a power of two; size 0 yields a valid, unique-enough pointer.
  expected<void*, Error> allocate(std::size_t bytes, std::size_t alignment);

  // Uninitialised-then-value-initialised array of n T's.
  template <class T>
  expected<std::span<T>, Error> make_array(std::size_t n) {
    static_assert(std::is_trivially_destructible_v<T>,
                  "an arena never runs destructors; store trivially destructible types");
    if (n > SIZE_MAX / sizeof(T)) {  // n * sizeof(T) would wrap
      return unexpected(Error::capacity_exceeded);
    }
    return allocate(n * sizeof(T), alignof(T)).transform([n](void* p) {
      T* first = static_cast<T*>(p);
      for (std::size_t i = 0; i < n; ++i) {
        std::construct_at(first + i);
      }
      return std::span<T>(first, n);
    });
  }

  template <class T, class... Args>
  expected<T*, Error> make(Args&&... args) {
    static_assert(std::is_trivially_destructible_v<T>,
                  "an arena never runs destructors; store trivially destructible types");
    return allocate(sizeof(T), alignof(T)).transform([&](void* p) {
      return std::construct_at(static_cast<T*>(p), std::forward<Args>(args)...);
    });
  }

  [[nodiscard]] Mark mark() const noexcept { return Mark{used_}; }
  // Frees everything allocated after `m`; a mark beyond the current position is misuse.
  expected<void, Error> rewind(Mark m) noexcept;
  void reset() noexcept { used_ = 0; }

  [[nodiscard]] std::size_t capacity() const noexcept { return capacity_; }
  [[nodiscard]] std::size_t used() const noexcept { return used_; }
  [[nodiscard]] std::size_t remaining() const noexcept { return capacity_ - used_; }
  [[nodiscard]] std::size_t high_water() const noexcept { return high_water_; }

 private:
  struct FreeBlock {
    void operator()(std::byte* p) const noexcept { ::operator delete[](p, kBlockAlignment); }
  };
  static constexpr std::align_val_t kBlockAlignment{64};

  Arena(std::unique_ptr<std::byte[], FreeBlock> owned, std::byte* base,
        std::size_t capacity) noexcept
      : owned_(std::move(owned)), base_(base), capacity_(capacity) {}

  std::unique_ptr<std::byte[], FreeBlock> owned_;
  std::byte* base_ = nullptr;
  std::size_t capacity_ = 0;
  std::size_t used_ = 0;
  std::size_t high_water_ = 0;
};

}  // namespace lfr
