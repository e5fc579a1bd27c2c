#pragma once
// Pairs colour and depth frames into RGBz pairs: by trigger id where both frames carry one
// (the GPIO edge that started both exposures), else by timestamp within a window. Frames
// arrive in order on each stream; one that a later frame of its own stream overtook in
// pairing, one that waited longer than max_wait, or one pushed out of a full queue, is dropped
// as `unpaired` and handed back so that its buffer can be released.
//
// Timestamps may jump (a device clock reset, a resynchronisation): matching looks only at
// differences between the two frames, and ageing uses this object's own Clock, which is
// monotonic by contract, so a jump costs the frames that cannot match and nothing else.
//
// Capacity is fixed at create(); nothing allocates afterwards. Not thread-safe: one
// synchronising thread feeds both streams.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "lfr/hal/core/frame.hpp"
#include "lfr/hal/error.hpp"
#include "lfr/platform/clock.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr::hal {

enum class SyncStream : std::uint8_t { colour, depth };

enum class SyncTime : std::uint8_t {
  device,  // FrameInfo::device_time_ns: both devices on one clock (PTP, or a shared trigger)
  host,    // FrameInfo::host_time: when each frame arrived
};

struct FrameSyncConfig {
  Duration window = std::chrono::milliseconds(5);      // largest time difference of a pair
  Duration max_wait = std::chrono::milliseconds(100);  // longest a frame waits for its partner
  std::size_t capacity = 8;                            // frames waiting, per stream
  SyncTime time = SyncTime::host;
  const Clock* clock = nullptr;  // ageing; null: the steady clock
};

// A frame as the synchroniser sees it: its description and the buffer slot to release.
struct SyncFrame {
  FrameInfo info;
  std::size_t slot = 0;
  SyncStream stream = SyncStream::colour;  // set by push(): which camera to hand a drop back to
};

struct SyncPair {
  SyncFrame colour;
  SyncFrame depth;
};

// What one call produced: at most one pair, and the frames it dropped (release their slots).
struct SyncResult {
  bool paired = false;
  SyncPair pair;
  std::size_t dropped_count = 0;
  // The dropped frames: at most both queues' worth, so a fixed array would do; a view into the
  // synchroniser's own storage, valid until its next call.
  const SyncFrame* dropped = nullptr;
  [[nodiscard]] std::span<const SyncFrame> drops() const noexcept {
    return {dropped, dropped_count};
  }
};

struct FrameSyncStats {
  StreamStats colour;  // completed: paired
  StreamStats depth;
  Counter pairs_by_trigger;
  Counter pairs_by_time;
};

class FrameSync {
 public:
  static expected<FrameSync, Error> create(const FrameSyncConfig& config);

  // A new frame on `stream`: pairs it if its partner is waiting, else queues it.
  SyncResult push(SyncStream stream, const SyncFrame& frame) noexcept;
  // Drops what has waited longer than max_wait (call when idle, e.g. on a pop timeout).
  SyncResult expire() noexcept;
  // Drops everything waiting (at stop).
  SyncResult flush() noexcept;

  [[nodiscard]] std::size_t waiting(SyncStream stream) const noexcept;
  [[nodiscard]] const FrameSyncStats& stats() const noexcept { return *stats_; }
  // The clock it ages frames by (the configured one, or the steady clock).
  [[nodiscard]] const Clock& clock() const noexcept { return *clock_; }

 private:
  struct Waiting {
    SyncFrame frame;
    Timestamp arrived{};
  };
  struct Queue {
    std::vector<Waiting> ring;
    std::size_t head = 0;
    std::size_t count = 0;
    [[nodiscard]] Waiting& at(std::size_t i) noexcept { return ring[(head + i) % ring.size()]; }
    void pop_front() noexcept {
      head = (head + 1) % ring.size();
      --count;
    }
  };

  explicit FrameSync(const FrameSyncConfig& config);
  Queue& queue(SyncStream s) noexcept { return s == SyncStream::colour ? colour_ : depth_; }
  StreamStats& stream_stats(SyncStream s) noexcept {
    return s == SyncStream::colour ? stats_->colour : stats_->depth;
  }
  void drop_front(SyncStream s) noexcept;
  [[nodiscard]] std::int64_t time_ns(const FrameInfo& info) const noexcept;
  SyncResult result() noexcept;

  FrameSyncConfig config_;
  const Clock* clock_ = nullptr;
  Queue colour_;
  Queue depth_;
  std::vector<SyncFrame> dropped_;  // this call's drops, capacity fixed at create()
  std::size_t dropped_count_ = 0;
  std::unique_ptr<FrameSyncStats> stats_ = std::make_unique<FrameSyncStats>();  // atomics
};

}  // namespace lfr::hal
