#pragma once
// CRC32C (Castagnoli), the checksum of every section in lfr's files. The CPU's CRC32C
// instruction where it has one (x86-64 with SSE4.2, chosen at run time; AArch64 built for the
// CRC extension), else tables, slice-by-8: a 200 MB light field's check at load costs ~25 ms
// with the instruction, ~150 ms without.

#include <cstddef>
#include <cstdint>
#include <span>

namespace lfr {

// `crc` continues a previous call (pass the previous result); start with 0.
[[nodiscard]] std::uint32_t crc32c(std::span<const std::byte> data, std::uint32_t crc = 0) noexcept;

// The table-driven path alone (what crc32c() uses without the instruction), for its tests.
[[nodiscard]] std::uint32_t crc32c_portable(std::span<const std::byte> data,
                                            std::uint32_t crc = 0) noexcept;

// Whether crc32c() uses the CPU's instruction on this machine.
[[nodiscard]] bool crc32c_uses_instruction() noexcept;

// Whether `data` has the stored checksum: what every loader asks. In fuzzing builds
// (FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION) always true, because a mutated byte would fail
// its checksum and hide every check behind it from the fuzzer.
[[nodiscard]] bool crc32c_matches(std::uint32_t stored, std::span<const std::byte> data) noexcept;

}  // namespace lfr
