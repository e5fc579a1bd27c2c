#include "lfr/platform/arena.hpp"

#include <cstdint>

namespace lfr {

expected<Arena, Error> Arena::create(std::size_t capacity_bytes) {
  if (capacity_bytes == 0) {
    return unexpected(Error::invalid_argument);
  }
  auto* block =
      static_cast<std::byte*>(::operator new[](capacity_bytes, kBlockAlignment, std::nothrow));
  if (block == nullptr) {
    return unexpected(Error::out_of_memory);
  }
  return Arena(std::unique_ptr<std::byte[], FreeBlock>(block), block, capacity_bytes);
}

expected<Arena, Error> Arena::over(std::span<std::byte> buffer) {
  if (buffer.empty()) {
    return unexpected(Error::invalid_argument);
  }
  return Arena(nullptr, buffer.data(), buffer.size());
}

expected<void*, Error> Arena::allocate(std::size_t bytes, std::size_t alignment) {
  if (alignment == 0 || (alignment & (alignment - 1)) != 0) {
    return unexpected(Error::invalid_argument);
  }
  // Align the address, not the offset: a caller's buffer may start anywhere.
  const auto base = reinterpret_cast<std::uintptr_t>(base_);
  const std::uintptr_t current = base + used_;
  const std::uintptr_t aligned = (current + (alignment - 1)) & ~(std::uintptr_t{alignment} - 1);
  const std::size_t padding = aligned - current;
  if (base_ == nullptr || aligned < current || padding > remaining() ||
      bytes > remaining() - padding) {
    return unexpected(Error::capacity_exceeded);
  }
  used_ += padding + bytes;
  if (used_ > high_water_) {
    high_water_ = used_;
  }
  return static_cast<void*>(base_ + (aligned - base));
}

expected<void, Error> Arena::rewind(Mark m) noexcept {
  if (m.offset > used_) {
    return unexpected(Error::invalid_argument);
  }
  used_ = m.offset;
  return {};
}

}  // namespace lfr
