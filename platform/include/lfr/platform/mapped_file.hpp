#pragma once
// A read-only file mapped into memory (mmap), so that a light field or model of tens of
// megabytes is used in place, without a copy. The mapping lives as long as the object.

#include <cstddef>
#include <span>
#include <string>

#include "lfr/platform/error.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr {

class MappedFile {
 public:
  // Errors: io_error when the file cannot be opened, stat'ed or mapped. An empty file maps
  // to an empty span (mmap cannot map zero bytes).
  static expected<MappedFile, Error> open(const std::string& path);

  MappedFile(MappedFile&& other) noexcept;
  MappedFile& operator=(MappedFile&& other) noexcept;
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  ~MappedFile();

  [[nodiscard]] std::span<const std::byte> bytes() const noexcept { return {data_, size_}; }
  [[nodiscard]] std::size_t size() const noexcept { return size_; }

  // Gives the mapping's resident pages back (their bytes are not needed in memory for now):
  // the mapping stays valid, and a later read faults the same bytes in again from the file
  // (it is read-only and private, so no page can hold anything else).
  void release_resident() const noexcept;

 private:
  MappedFile(const std::byte* data, std::size_t size) noexcept : data_(data), size_(size) {}
  void unmap() noexcept;

  const std::byte* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace lfr
