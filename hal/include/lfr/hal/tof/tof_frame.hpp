#pragma once
// The raw-frame protocol of lfr's time-of-flight camera (a PMD-style sensor on USB): one
// frame per bulk transfer, little-endian throughout.
//
//   offset  size  field
//        0     4  magic "LTOF" (bytes 4C 54 4F 46)
//        4     2  version (1)
//        6     2  header size in bytes (64)
//        8     4  sequence number (increments by one per frame; a gap means frames were lost)
//       12     8  device timestamp, nanoseconds
//       20     4  trigger id (the GPIO trigger edge that started the exposure; 0: free-running)
//       24     4  modulation frequency, Hz (1 kHz .. 500 MHz)
//       28     4  exposure, microseconds
//       32     2  sensor temperature, 0.01 degrees Celsius (signed)
//       34     2  width (1 .. 2048)
//       36     2  height (1 .. 2048)
//       38     1  phases (4: correlation samples at 0, 90, 180 and 270 degrees)
//       39     1  bits per sample (12)
//       40     4  payload size in bytes (phases * width * height * 2)
//       44    16  reserved, zero
//       60     4  CRC32C of bytes 0 .. 59
//       64     n  payload: the phase images one after the other, rows top to bottom, each
//                 sample a 16-bit word whose upper 4 bits are zero
//   64 + n     4  CRC32C of the payload
//
// A frame is accepted only when every field is in range and both checksums match; anything
// else is a frame dropped with a reason (TofFrameError), never a crash.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "lfr/hal/error.hpp"
#include "lfr/platform/byte_order.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr::hal {

inline constexpr std::array<std::uint8_t, 4> kTofMagic = {'L', 'T', 'O', 'F'};
inline constexpr std::uint16_t kTofVersion = 1;
inline constexpr std::size_t kTofHeaderBytes = 64;
inline constexpr std::size_t kTofPhases = 4;
inline constexpr int kTofSampleBits = 12;
inline constexpr std::uint16_t kTofMaxSample = (1U << kTofSampleBits) - 1;
inline constexpr std::uint16_t kTofMaxSide = 2048;

struct TofFrameHeader {
  std::uint32_t sequence = 0;
  std::uint64_t device_time_ns = 0;
  std::uint32_t trigger_id = 0;
  std::uint32_t modulation_hz = 20'000'000;
  std::uint32_t exposure_us = 1000;
  std::int16_t temperature_centi_c = 2500;
  std::uint16_t width = 0;
  std::uint16_t height = 0;
};

// Bytes of a whole frame (header, payload, payload checksum) of this size.
[[nodiscard]] constexpr std::size_t tof_frame_bytes(std::uint16_t width,
                                                    std::uint16_t height) noexcept {
  return kTofHeaderBytes + kTofPhases * std::size_t{width} * height * 2 + 4;
}

// Why a frame was refused: the closed list a ToF stream counts drops by.
#define LFR_HAL_TOF_FRAME_ERRORS(X)                                    \
  X(truncated, "fewer bytes than the header, or than the header says") \
  X(bad_magic, "not a frame of this protocol")                         \
  X(bad_version, "a version this code does not read")                  \
  X(bad_header, "a header field out of range or inconsistent")         \
  X(header_checksum, "the header's CRC32C does not match")             \
  X(payload_checksum, "the payload's CRC32C does not match")           \
  X(sample_range, "a sample uses more than 12 bits")
LFR_DECLARE_ERROR_ENUM(TofFrameError, LFR_HAL_TOF_FRAME_ERRORS);

// A parsed frame: the header and a view of the caller's bytes (valid while they are).
struct TofFrameView {
  TofFrameHeader header;
  const std::uint8_t* payload = nullptr;  // phases * width * height little-endian words

  // Sample of phase p at pixel index i (row-major).
  [[nodiscard]] std::uint16_t sample(std::size_t p, std::size_t i) const noexcept {
    const std::uint8_t* s = payload + 2 * (p * std::size_t{header.width} * header.height + i);
    return get_le16(s);
  }
};

// Checks and parses one frame; `bytes` may be longer than the frame (trailing bytes are
// ignored, as a bulk transfer rounds up). Allocates nothing.
expected<TofFrameView, TofFrameError> parse_tof_frame(std::span<const std::uint8_t> bytes) noexcept;

// Writes a frame with these samples (phase-major, width * height each, <= 12 bits) into
// `out`; returns the bytes written. Fails with invalid_configuration for a header or sample
// count out of range, a sample above 12 bits or too small an `out`. Allocates nothing.
expected<std::size_t, Error> write_tof_frame(const TofFrameHeader& header,
                                             std::span<const std::uint16_t> samples,
                                             std::span<std::uint8_t> out) noexcept;

}  // namespace lfr::hal
