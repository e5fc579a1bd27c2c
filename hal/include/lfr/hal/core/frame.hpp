#pragma once
// What every camera delivers: a frame's description (sensor, sequence, times, trigger,
// format, geometry, status) and, for streams, the closed list of reasons a frame is dropped
// and the counters that account for every frame: received == completed + sum(dropped).

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "lfr/platform/clock.hpp"
#include "lfr/platform/counter.hpp"
#include "lfr/platform/named_enum.hpp"

namespace lfr::hal {

#define LFR_HAL_PIXEL_FORMATS(X)                                           \
  X(rgb8, "3 bytes per pixel, R G B")                                      \
  X(bgr8, "3 bytes per pixel, B G R")                                      \
  X(bayer_rg8, "1 byte per pixel, RGGB mosaic (debayered before use)")     \
  X(mono8, "1 byte per pixel")                                             \
  X(mono16, "2 bytes per pixel")                                           \
  X(depth_mm16, "2 bytes per pixel, z in millimetres, 0 invalid")          \
  X(depth_m32f, "4 bytes per pixel, float z in metres, 0 invalid")         \
  X(amplitude32f, "4 bytes per pixel, float ToF amplitude (sample units)") \
  X(tof_raw12x4, "8 bytes per pixel: four 12-bit correlation samples (ToF payload)")
LFR_DECLARE_NAMED_ENUM(PixelFormat, std::uint8_t, LFR_HAL_PIXEL_FORMATS);

[[nodiscard]] std::size_t bytes_per_pixel(PixelFormat f) noexcept;

enum class FrameStatus : std::uint8_t {
  complete,    // every byte arrived and checked
  incomplete,  // delivered although parts are missing (only where a stream is told to)
};

struct FrameInfo {
  std::uint16_t sensor_id = 0;
  std::uint32_t sequence = 0;        // the device's
  std::uint64_t device_time_ns = 0;  // the device's clock
  Timestamp host_time{};             // when the host had the whole frame (lfr::Clock)
  std::uint32_t trigger_id = 0;      // the GPIO edge that started it; 0: free-running
  PixelFormat format = PixelFormat::mono8;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::size_t stride = 0;  // bytes per row
  FrameStatus status = FrameStatus::complete;
};

// Why a frame never reached the consumer (names and messages side by side, so none lacks one).
#define LFR_HAL_DROP_REASONS(X)                                                 \
  X(incomplete_transfer, "the transport ended before the whole frame arrived")  \
  X(bad_checksum, "a checksum did not match")                                   \
  X(protocol_error, "magic, version, a field or a sample out of range")         \
  X(sequence_gap, "never arrived: the next frame's sequence number skipped it") \
  X(wrong_geometry, "a size or format other than configured")                   \
  X(pool_exhausted, "no free buffer (the consumer holds them all)")             \
  X(unpaired, "synchronisation found no partner for it in time")                \
  X(stopped, "the stream stopped before the consumer took it")                  \
  X(deadline_missed, "its deadline came before its processing could start")
LFR_DECLARE_ERROR_ENUM(DropReason, LFR_HAL_DROP_REASONS);
inline constexpr std::size_t kDropReasons = kAllDropReasons.size();

// A stream's accounting; counters are safe to read from any thread.
struct StreamStats {
  Counter received;   // frames the device sent, as far as the host can tell
  Counter completed;  // delivered to the consumer
  std::array<Counter, kDropReasons> dropped;

  void drop(DropReason r, std::uint64_t n = 1) noexcept {
    received.add(n);
    dropped[static_cast<std::size_t>(r)].add(n);
  }
  void complete() noexcept {
    received.add();
    completed.add();
  }
  [[nodiscard]] std::uint64_t dropped_total() const noexcept;
  [[nodiscard]] std::uint64_t dropped_for(DropReason r) const noexcept {
    return dropped[static_cast<std::size_t>(r)].value();
  }
  // received == completed + sum(dropped): read when the stream is quiet (stopped), since
  // the counters are updated one after the other.
  [[nodiscard]] bool conserved() const noexcept {
    return received.value() == completed.value() + dropped_total();
  }
};

}  // namespace lfr::hal
