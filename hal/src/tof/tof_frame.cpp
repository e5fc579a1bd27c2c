#include "lfr/hal/tof/tof_frame.hpp"

#include <algorithm>

#include "lfr/platform/crc32c.hpp"

namespace lfr::hal {
namespace {

constexpr std::size_t kHeaderCrcAt = 60;
constexpr std::uint32_t kMinModulationHz = 1'000;
constexpr std::uint32_t kMaxModulationHz = 500'000'000;

std::uint16_t get16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
std::uint32_t get32(const std::uint8_t* p) noexcept {
  return std::uint32_t{p[0]} | (std::uint32_t{p[1]} << 8) | (std::uint32_t{p[2]} << 16) |
         (std::uint32_t{p[3]} << 24);
}
std::uint64_t get64(const std::uint8_t* p) noexcept {
  return std::uint64_t{get32(p)} | (std::uint64_t{get32(p + 4)} << 32);
}
void put16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void put32(std::uint8_t* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) {
    p[i] = static_cast<std::uint8_t>(v >> (8 * i));
  }
}
void put64(std::uint8_t* p, std::uint64_t v) noexcept {
  put32(p, static_cast<std::uint32_t>(v));
  put32(p + 4, static_cast<std::uint32_t>(v >> 32));
}

std::uint32_t crc_of(const std::uint8_t* p, std::size_t n) noexcept {
  return crc32c(std::as_bytes(std::span(p, n)));
}

bool header_in_range(const TofFrameHeader& h) noexcept {
  return h.width >= 1 && h.width <= kTofMaxSide && h.height >= 1 && h.height <= kTofMaxSide &&
         h.modulation_hz >= kMinModulationHz && h.modulation_hz <= kMaxModulationHz;
}

}  // namespace

LFR_DEFINE_ERROR_ENUM(TofFrameError, LFR_HAL_TOF_FRAME_ERRORS)

expected<TofFrameView, TofFrameError> parse_tof_frame(
    std::span<const std::uint8_t> bytes) noexcept {
  const std::uint8_t* b = bytes.data();
  if (bytes.size() < kTofHeaderBytes) {
    return unexpected(TofFrameError::truncated);
  }
  if (!std::equal(kTofMagic.begin(), kTofMagic.end(), b)) {
    return unexpected(TofFrameError::bad_magic);
  }
  if (get16(b + 4) != kTofVersion) {
    return unexpected(TofFrameError::bad_version);
  }
  if (!crc32c_matches(get32(b + kHeaderCrcAt), std::as_bytes(bytes.first(kHeaderCrcAt)))) {
    return unexpected(TofFrameError::header_checksum);
  }
  TofFrameView v;
  TofFrameHeader& h = v.header;
  h.sequence = get32(b + 8);
  h.device_time_ns = get64(b + 12);
  h.trigger_id = get32(b + 20);
  h.modulation_hz = get32(b + 24);
  h.exposure_us = get32(b + 28);
  h.temperature_centi_c = static_cast<std::int16_t>(get16(b + 32));
  h.width = get16(b + 34);
  h.height = get16(b + 36);
  const std::size_t payload = kTofPhases * std::size_t{h.width} * h.height * 2;
  bool reserved_zero = true;
  for (std::size_t i = 44; i < kHeaderCrcAt; ++i) {
    reserved_zero = reserved_zero && b[i] == 0;
  }
  if (get16(b + 6) != kTofHeaderBytes || b[38] != kTofPhases || b[39] != kTofSampleBits ||
      !header_in_range(h) || get32(b + 40) != payload || !reserved_zero) {
    return unexpected(TofFrameError::bad_header);
  }
  if (bytes.size() < kTofHeaderBytes + payload + 4) {
    return unexpected(TofFrameError::truncated);
  }
  v.payload = b + kTofHeaderBytes;
  if (!crc32c_matches(get32(v.payload + payload),
                      std::as_bytes(bytes.subspan(kTofHeaderBytes, payload)))) {
    return unexpected(TofFrameError::payload_checksum);
  }
  for (std::size_t i = 1; i < payload; i += 2) {
    if ((v.payload[i] >> (kTofSampleBits - 8)) != 0) {
      return unexpected(TofFrameError::sample_range);
    }
  }
  return v;
}

expected<std::size_t, Error> write_tof_frame(const TofFrameHeader& h,
                                             std::span<const std::uint16_t> samples,
                                             std::span<std::uint8_t> out) noexcept {
  if (!header_in_range(h)) {
    return unexpected(Error::invalid_configuration);
  }
  const std::size_t count = kTofPhases * std::size_t{h.width} * h.height;
  const std::size_t total = tof_frame_bytes(h.width, h.height);
  if (samples.size() != count || out.size() < total ||
      std::any_of(samples.begin(), samples.end(),
                  [](std::uint16_t s) { return s > kTofMaxSample; })) {
    return unexpected(Error::invalid_configuration);
  }
  std::uint8_t* b = out.data();
  std::fill(b, b + kTofHeaderBytes, std::uint8_t{0});
  std::copy(kTofMagic.begin(), kTofMagic.end(), b);
  put16(b + 4, kTofVersion);
  put16(b + 6, static_cast<std::uint16_t>(kTofHeaderBytes));
  put32(b + 8, h.sequence);
  put64(b + 12, h.device_time_ns);
  put32(b + 20, h.trigger_id);
  put32(b + 24, h.modulation_hz);
  put32(b + 28, h.exposure_us);
  put16(b + 32, static_cast<std::uint16_t>(h.temperature_centi_c));
  put16(b + 34, h.width);
  put16(b + 36, h.height);
  b[38] = static_cast<std::uint8_t>(kTofPhases);
  b[39] = static_cast<std::uint8_t>(kTofSampleBits);
  put32(b + 40, static_cast<std::uint32_t>(2 * count));
  put32(b + kHeaderCrcAt, crc_of(b, kHeaderCrcAt));
  std::uint8_t* p = b + kTofHeaderBytes;
  for (std::size_t i = 0; i < count; ++i) {
    put16(p + 2 * i, samples[i]);
  }
  put32(p + 2 * count, crc_of(p, 2 * count));
  return total;
}

}  // namespace lfr::hal
