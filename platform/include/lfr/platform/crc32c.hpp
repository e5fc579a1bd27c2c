#pragma once
// CRC32C (Castagnoli), the checksum of every section in lfr's files. Table-driven,
// slice-by-8, so that checking a 40 MB light field at load costs milliseconds.

#include <cstddef>
#include <cstdint>
#include <span>

namespace lfr {

// `crc` continues a previous call (pass the previous result); start with 0.
[[nodiscard]] std::uint32_t crc32c(std::span<const std::byte> data, std::uint32_t crc = 0) noexcept;

// Whether `data` has the stored checksum: what every loader asks. In fuzzing builds
// (FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION) always true, because a mutated byte would fail
// its checksum and hide every check behind it from the fuzzer.
[[nodiscard]] bool crc32c_matches(std::uint32_t stored, std::span<const std::byte> data) noexcept;

}  // namespace lfr
