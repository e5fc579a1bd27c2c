#pragma once
// Trigger ids for a camera whose frames do not carry one (GigE Vision: GVSP has no field for
// it). The thread that waits on the trigger records each strobe of the camera's line here;
// the camera's delivery thread stamps each frame, as it arrives, with the oldest strobe that
// came before it. Frames and strobes are both in exposure order, so this pairs them one to
// one — however late a frame arrives (resends can hold one back for several periods) —
// provided the frames that never arrived are skipped: the stream's block ids say how many
// were lost before this one (`skipped`), and that many strobes are passed over first. A
// strobe older than `window` is passed over too (its frame was lost unseen: the last ones
// before a disconnect); a frame with no strobe before it keeps trigger id 0.
//
// One recording thread and one stamping thread (a wait-free queue between them); capacity
// fixed; nothing allocates after create().
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>

#include "lfr/hal/error.hpp"
#include "lfr/hal/gpio/trigger.hpp"
#include "lfr/platform/clock.hpp"
#include "lfr/platform/counter.hpp"
#include "lfr/platform/expected.hpp"
#include "lfr/platform/spsc_queue.hpp"

namespace lfr::hal {

struct StrobeStampStats {
  Counter recorded;   // strobes recorded
  Counter overflow;   // strobes not recorded: kCapacity waited unclaimed
  Counter stamped;    // frames given a trigger id
  Counter unclaimed;  // strobes passed over: their frames lost, or older than the window
  Counter unstamped;  // frames with no strobe before them
};

class StrobeStamps {
 public:
  static constexpr std::size_t kCapacity = 64;

  // invalid_configuration for a window that is not positive.
  static expected<std::unique_ptr<StrobeStamps>, Error> create(Duration window);
  StrobeStamps(const StrobeStamps&) = delete;
  StrobeStamps& operator=(const StrobeStamps&) = delete;
  ~StrobeStamps() = default;

  // The recording thread: a strobe of this camera's line. False (and counted) when full.
  bool record(const StrobeEvent& strobe) noexcept;
  // The stamping thread: the trigger id of a frame that arrived at `arrived`, `skipped`
  // frames after the last one stamped (those lost on the way); 0 for none.
  std::uint32_t stamp(Timestamp arrived, std::uint64_t skipped = 0) noexcept;

  [[nodiscard]] const StrobeStampStats& stats() const noexcept { return stats_; }
  [[nodiscard]] Duration window() const noexcept { return window_; }

 private:
  explicit StrobeStamps(Duration window) noexcept : window_(window) {}

  Duration window_;
  SpscQueue<StrobeEvent, kCapacity> queue_;
  std::optional<StrobeEvent> held_;  // taken from the queue, later than the last frame
  StrobeStampStats stats_;
};

}  // namespace lfr::hal
