#include "lfr/hal/sync/frame_sync.hpp"

#include <cstdlib>

#include "lfr/platform/steady_clock.hpp"

namespace lfr::hal {
namespace {

const SteadyClock kSteadyClock;

SyncStream other(SyncStream s) noexcept {
  return s == SyncStream::colour ? SyncStream::depth : SyncStream::colour;
}

}  // namespace

expected<FrameSync, Error> FrameSync::create(const FrameSyncConfig& config) {
  if (config.capacity == 0 || config.window.count() < 0 || config.max_wait.count() <= 0) {
    return unexpected(Error::invalid_configuration);
  }
  return FrameSync(config);
}

FrameSync::FrameSync(const FrameSyncConfig& config)
    : config_(config), clock_(config.clock != nullptr ? config.clock : &kSteadyClock) {
  colour_.ring.resize(config.capacity);
  depth_.ring.resize(config.capacity);
  // One call drops at most: the other queue's frames overtaken by a match, or one frame
  // pushed out of a full queue, or (expire, flush) both queues.
  dropped_.resize(2 * config.capacity);
}

std::int64_t FrameSync::time_ns(const FrameInfo& info) const noexcept {
  return config_.time == SyncTime::device ? static_cast<std::int64_t>(info.device_time_ns)
                                          : to_ns(info.host_time);
}

void FrameSync::drop_front(SyncStream s) noexcept {
  Queue& q = queue(s);
  dropped_[dropped_count_++] = q.at(0).frame;
  q.pop_front();
  stream_stats(s).drop(DropReason::unpaired);
}

SyncResult FrameSync::result() noexcept {
  SyncResult r;
  r.dropped = dropped_.data();
  r.dropped_count = dropped_count_;
  return r;
}

SyncResult FrameSync::push(SyncStream stream, const SyncFrame& frame) noexcept {
  dropped_count_ = 0;
  Queue& partners = queue(other(stream));
  // The partner: the same trigger where both frames carry one, else the closest in time
  // within the window.
  std::size_t match = partners.count;
  bool by_trigger = false;
  std::int64_t best = config_.window.count();
  for (std::size_t i = 0; i < partners.count; ++i) {
    const FrameInfo& p = partners.at(i).frame.info;
    if (frame.info.trigger_id != 0 && p.trigger_id != 0) {
      if (p.trigger_id == frame.info.trigger_id) {
        match = i;
        by_trigger = true;
        break;
      }
      continue;
    }
    const std::int64_t d = std::llabs(time_ns(p) - time_ns(frame.info));
    if (d <= best) {
      best = d;
      match = i;
    }
  }
  if (match == partners.count) {
    Queue& own = queue(stream);
    if (own.count == own.ring.size()) {
      drop_front(stream);  // the oldest has waited longest
    }
    own.at(own.count) = {frame, clock_->now()};
    own.at(own.count).frame.stream = stream;
    ++own.count;
    return result();
  }
  // Frames of the other stream that arrived before the match can no longer pair: their
  // stream has moved past them.
  for (std::size_t i = 0; i < match; ++i) {
    drop_front(other(stream));
  }
  SyncResult r = result();
  r.paired = true;
  const SyncFrame partner = partners.at(0).frame;
  partners.pop_front();
  SyncFrame own = frame;
  own.stream = stream;
  r.pair = stream == SyncStream::colour ? SyncPair{own, partner} : SyncPair{partner, own};
  stats_->colour.complete();
  stats_->depth.complete();
  (by_trigger ? stats_->pairs_by_trigger : stats_->pairs_by_time).add();
  return r;
}

SyncResult FrameSync::expire() noexcept {
  dropped_count_ = 0;
  const Timestamp now = clock_->now();
  for (const SyncStream s : {SyncStream::colour, SyncStream::depth}) {
    Queue& q = queue(s);
    while (q.count > 0 && now - q.at(0).arrived > config_.max_wait) {
      drop_front(s);
    }
  }
  return result();
}

SyncResult FrameSync::flush() noexcept {
  dropped_count_ = 0;
  for (const SyncStream s : {SyncStream::colour, SyncStream::depth}) {
    while (queue(s).count > 0) {
      drop_front(s);
    }
  }
  return result();
}

std::size_t FrameSync::waiting(SyncStream stream) const noexcept {
  return stream == SyncStream::colour ? colour_.count : depth_.count;
}

}  // namespace lfr::hal
