#pragma once
// CRC32C (Castagnoli), the checksum of every section in lfr's files. Table-driven,
// slice-by-8, so that checking a 40 MB light field at load costs milliseconds.

#include <cstddef>
#include <cstdint>
#include <span>

namespace lfr {

// `crc` continues a previous call (pass the previous result); start with 0.
[[nodiscard]] std::uint32_t crc32c(std::span<const std::byte> data, std::uint32_t crc = 0) noexcept;

}  // namespace lfr
