#pragma once
// The ToF camera's stream, between the transport (USB bulk transfers, or a simulator) and the
// consumer: each completed transfer is parsed, checked against the sequence so far, decoded
// into a buffer from a pool sized at create(), and delivered, or dropped with a reason.
// Every frame is accounted for: received == completed + sum(dropped), where frames the
// sequence numbers show missing count as received and dropped (sequence_gap), except those
// already counted as transfers that could not be parsed.
//
// One transport thread calls on_transfer / on_transfer_failed; the consumer may release
// frames from another.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>

#include "lfr/hal/core/buffer_pool.hpp"
#include "lfr/hal/core/frame.hpp"
#include "lfr/hal/tof/tof_decoder.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr::hal {

struct TofStreamConfig {
  TofDecoderConfig decoder;
  std::size_t buffers = 4;  // frames the consumer may hold at once, plus one in flight
  std::uint16_t sensor_id = 1;
  StreamStats* stats = nullptr;  // count here (a camera's statistics); null: the stream's own
};

// A delivered frame: its description and its images (width * height each), valid until
// released.
struct DepthFrame {
  FrameInfo info;  // format depth_m32f
  std::span<float> depth_m;
  std::span<float> amplitude;
  std::span<float> intensity;
  TofDecodeStats pixels;
  std::size_t slot = 0;
};

class TofStream {
 public:
  static expected<TofStream, Error> create(const TofStreamConfig& config);

  // One completed transfer, received at `host_time`: the frame, or why it was dropped.
  // Allocates nothing and throws nothing (not noexcept only because expected's accessors
  // check their contract through the replaceable panic handler).
  expected<DepthFrame, DropReason> on_transfer(std::span<const std::uint8_t> bytes,
                                               Timestamp host_time);
  // The transport lost a transfer it had started (timeout, cancelled, device gone).
  void on_transfer_failed() noexcept;
  // Hands a delivered frame's buffer back; wrong_state if it was not out.
  expected<void, Error> release(const DepthFrame& frame) noexcept;
  // Forget the last sequence number (after a reconnect the device starts again).
  void restart() noexcept;

  [[nodiscard]] const StreamStats& stats() const noexcept {
    return config_.stats != nullptr ? *config_.stats : *stats_;
  }
  [[nodiscard]] std::size_t buffers_free() const noexcept { return pool_.available(); }

 private:
  TofStream(TofDecoder decoder, BufferPool pool, const TofStreamConfig& config)
      : decoder_(std::move(decoder)), pool_(std::move(pool)), config_(config) {}
  void account_gap(std::uint32_t sequence) noexcept;
  StreamStats& counts() noexcept { return config_.stats != nullptr ? *config_.stats : *stats_; }

  TofDecoder decoder_;
  BufferPool pool_;
  TofStreamConfig config_;
  std::unique_ptr<StreamStats> stats_ = std::make_unique<StreamStats>();  // atomics: not movable
  std::optional<std::uint32_t> last_sequence_;
  std::uint64_t unparsed_since_last_ = 0;  // dropped transfers whose sequence is unknown
};

}  // namespace lfr::hal
