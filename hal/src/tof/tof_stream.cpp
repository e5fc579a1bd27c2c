#include "lfr/hal/tof/tof_stream.hpp"

#include <utility>

#include "lfr/platform/panic.hpp"

namespace lfr::hal {
namespace {

DropReason reason(TofFrameError e) noexcept {
  switch (e) {
    case TofFrameError::truncated:
      return DropReason::incomplete_transfer;
    case TofFrameError::header_checksum:
    case TofFrameError::payload_checksum:
      return DropReason::bad_checksum;
    case TofFrameError::bad_magic:
    case TofFrameError::bad_version:
    case TofFrameError::bad_header:
    case TofFrameError::sample_range:
      return DropReason::protocol_error;
  }
  return DropReason::protocol_error;
}

}  // namespace

expected<TofStream, Error> TofStream::create(const TofStreamConfig& config) {
  auto decoder = TofDecoder::create(config.decoder);
  if (!decoder) {
    return unexpected(decoder.error());
  }
  const std::size_t n = std::size_t{config.decoder.width} * config.decoder.height;
  auto pool = BufferPool::create(config.buffers, 3 * n * sizeof(float));
  if (!pool) {
    return unexpected(pool.error());
  }
  return TofStream(std::move(*decoder), std::move(*pool), config);
}

void TofStream::account_gap(std::uint32_t sequence) noexcept {
  // A repeated or earlier number, or a jump no stream could lose, means the device started
  // counting again (a reset or reconnect): nothing is counted missing then.
  constexpr std::uint32_t kLargestGap = 1U << 16;
  const std::uint32_t step = last_sequence_ ? sequence - *last_sequence_ : 0;
  if (step >= 1 && step <= kLargestGap) {
    // Frames between the last good one and this, less the transfers already dropped
    // unparsed (they were some of those frames).
    const std::uint64_t between = step - 1;
    if (between > unparsed_since_last_) {
      counts().drop(DropReason::sequence_gap, between - unparsed_since_last_);
    }
  }
  last_sequence_ = sequence;
  unparsed_since_last_ = 0;
}

expected<DepthFrame, DropReason> TofStream::on_transfer(std::span<const std::uint8_t> bytes,
                                                        Timestamp host_time) {
  const auto frame = parse_tof_frame(bytes);
  if (!frame) {
    ++unparsed_since_last_;
    counts().drop(reason(frame.error()));
    return unexpected(reason(frame.error()));
  }
  const TofFrameHeader& h = frame->header;
  account_gap(h.sequence);
  if (h.width != config_.decoder.width || h.height != config_.decoder.height) {
    counts().drop(DropReason::wrong_geometry);
    return unexpected(DropReason::wrong_geometry);
  }
  const auto slot = pool_.acquire();
  if (!slot) {
    counts().drop(DropReason::pool_exhausted);
    return unexpected(DropReason::pool_exhausted);
  }
  const std::size_t n = std::size_t{h.width} * h.height;
  const std::span<std::byte> memory = pool_.buffer(*slot);
  const std::span<float> images(reinterpret_cast<float*>(memory.data()), 3 * n);
  DepthFrame out;
  out.slot = *slot;
  out.depth_m = images.first(n);
  out.amplitude = images.subspan(n, n);
  out.intensity = images.subspan(2 * n, n);
  const auto pixels = decoder_.decode(*frame, {out.depth_m, out.amplitude, out.intensity});
  if (!pixels) {  // cannot happen for a frame of the configured size; kept as a drop
    const bool released = pool_.release(*slot).has_value();
    LFR_ASSERT(released, "a slot acquired just now goes back");
    counts().drop(DropReason::wrong_geometry);
    return unexpected(DropReason::wrong_geometry);
  }
  out.pixels = *pixels;
  FrameInfo& info = out.info;
  info.sensor_id = config_.sensor_id;
  info.sequence = h.sequence;
  info.device_time_ns = h.device_time_ns;
  info.host_time = host_time;
  info.trigger_id = h.trigger_id;
  info.format = PixelFormat::depth_m32f;
  info.width = h.width;
  info.height = h.height;
  info.stride = std::size_t{h.width} * sizeof(float);
  info.status = FrameStatus::complete;
  counts().complete();
  return out;
}

void TofStream::on_transfer_failed() noexcept {
  ++unparsed_since_last_;
  counts().drop(DropReason::incomplete_transfer);
}

expected<void, Error> TofStream::release(const DepthFrame& frame) noexcept {
  return pool_.release(frame.slot);
}

void TofStream::restart() noexcept {
  last_sequence_.reset();
  unparsed_since_last_ = 0;
}

}  // namespace lfr::hal
