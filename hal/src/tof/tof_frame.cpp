#include "lfr/hal/tof/tof_frame.hpp"

#include <algorithm>

#include "lfr/platform/byte_io.hpp"
#include "lfr/platform/crc32c.hpp"
#include "lfr/platform/panic.hpp"

namespace lfr::hal {
namespace {

constexpr std::size_t kHeaderCrcAt = 60;
constexpr std::size_t kReservedBytes = 16;  // [44, 60)
constexpr std::uint32_t kMinModulationHz = 1'000;
constexpr std::uint32_t kMaxModulationHz = 500'000'000;

bool header_in_range(const TofFrameHeader& h) noexcept {
  return h.width >= 1 && h.width <= kTofMaxSide && h.height >= 1 && h.height <= kTofMaxSide &&
         h.modulation_hz >= kMinModulationHz && h.modulation_hz <= kMaxModulationHz;
}

}  // namespace

LFR_DEFINE_ERROR_ENUM(TofFrameError, LFR_HAL_TOF_FRAME_ERRORS)

expected<TofFrameView, TofFrameError> parse_tof_frame(
    std::span<const std::uint8_t> bytes) noexcept {
  if (bytes.size() < kTofHeaderBytes) {
    return unexpected(TofFrameError::truncated);
  }
  // The header's fields in file order (the table in tof_frame.hpp); after the size check
  // none of these reads can be refused. They are judged below, in the order that decides
  // which error a bad frame reports.
  ByteReader r(bytes);
  TofFrameView v;
  TofFrameHeader& h = v.header;
  std::array<std::uint8_t, 4> magic{};
  std::uint16_t version = 0;
  std::uint16_t header_bytes = 0;
  std::uint8_t phases = 0;
  std::uint8_t sample_bits = 0;
  std::uint32_t payload_bytes = 0;
  std::span<const std::byte> reserved;
  std::uint32_t header_crc = 0;
  if (!r.read_bytes(std::span(magic)) || !r.read(version) || !r.read(header_bytes) ||
      !r.read(h.sequence) || !r.read(h.device_time_ns) || !r.read(h.trigger_id) ||
      !r.read(h.modulation_hz) || !r.read(h.exposure_us) || !r.read(h.temperature_centi_c) ||
      !r.read(h.width) || !r.read(h.height) || !r.read(phases) || !r.read(sample_bits) ||
      !r.read(payload_bytes) || !r.take(kReservedBytes, reserved) || !r.read(header_crc)) {
    return unexpected(TofFrameError::truncated);
  }
  if (magic != kTofMagic) {
    return unexpected(TofFrameError::bad_magic);
  }
  if (version != kTofVersion) {
    return unexpected(TofFrameError::bad_version);
  }
  if (!crc32c_matches(header_crc, std::as_bytes(bytes.first(kHeaderCrcAt)))) {
    return unexpected(TofFrameError::header_checksum);
  }
  const std::size_t payload = kTofPhases * std::size_t{h.width} * h.height * 2;
  const bool reserved_zero =
      std::all_of(reserved.begin(), reserved.end(), [](std::byte b) { return b == std::byte{0}; });
  if (header_bytes != kTofHeaderBytes || phases != kTofPhases || sample_bits != kTofSampleBits ||
      !header_in_range(h) || payload_bytes != payload || !reserved_zero) {
    return unexpected(TofFrameError::bad_header);
  }
  std::span<const std::byte> samples;
  std::uint32_t payload_crc = 0;
  if (!r.take(payload, samples) || !r.read(payload_crc)) {
    return unexpected(TofFrameError::truncated);
  }
  v.payload = bytes.data() + kTofHeaderBytes;
  if (!crc32c_matches(payload_crc, samples)) {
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
  ByteWriter w(out.first(total));
  w.write_bytes(std::span(kTofMagic));
  w.write(kTofVersion);
  w.write(static_cast<std::uint16_t>(kTofHeaderBytes));
  w.write(h.sequence);
  w.write(h.device_time_ns);
  w.write(h.trigger_id);
  w.write(h.modulation_hz);
  w.write(h.exposure_us);
  w.write(h.temperature_centi_c);
  w.write(h.width);
  w.write(h.height);
  w.write(static_cast<std::uint8_t>(kTofPhases));
  w.write(static_cast<std::uint8_t>(kTofSampleBits));
  w.write(static_cast<std::uint32_t>(2 * count));
  w.write_zeros(kReservedBytes);
  w.write(crc32c(w.written()));
  for (const std::uint16_t s : samples) {
    w.write(s);
  }
  w.write(crc32c(w.written().subspan(kTofHeaderBytes)));
  // `out` was checked to hold `total`, and the layout adds up to it.
  LFR_ASSERT(w.ok() && w.remaining() == 0, "ToF frame layout does not add up");
  return total;
}

}  // namespace lfr::hal
