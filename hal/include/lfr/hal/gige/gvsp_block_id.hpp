#pragma once
// GVSP block ids (frame ids) with standard 16-bit ids count 1..65535 and then start again at
// 1: 0 is never used. The number of frames missing between two consecutive ids, and what
// counts as the device starting over rather than frames lost.

#include <algorithm>
#include <cstdint>
#include <optional>

namespace lfr::hal {

// Frames missing between `previous` and `next` (0 when next follows previous), or nothing
// when the step is too large or backwards to be loss: the device restarted its count.
[[nodiscard]] constexpr std::optional<std::uint32_t> gvsp_frames_between(
    std::uint64_t previous, std::uint64_t next) noexcept {
  constexpr std::uint64_t kIds = 65535;    // 1..65535
  constexpr std::uint64_t kMaxGap = 4096;  // more is a restart (over two minutes at 30 fps)
  if (previous == 0 || next == 0 || previous > kIds || next > kIds) {
    return std::nullopt;
  }
  const std::uint64_t step = next > previous ? next - previous : next + kIds - previous;
  if (step == 0 || step > kMaxGap) {
    return std::nullopt;
  }
  return static_cast<std::uint32_t>(step - 1);
}

// Frames that never reached a buffer, told apart from the block ids of those that did: the
// ids skipped between two delivered frames were either refused for want of a free buffer (the
// stream's underrun count rose meanwhile: Aravis counts one per packet it had to ignore) or
// lost on the way.
//
// A failed frame's id cannot always be trusted: Aravis takes it from the frame's leader, so a
// frame whose leader never came (the stream got its buffer back halfway through the frame)
// keeps the id of that buffer's previous frame. A failed frame whose id does not follow the
// last one is therefore left unplaced: counted (by the caller, with its reason) but not moved
// to, and taken off the next gap, which its real id lies in.
struct GvspGaps {
  std::uint64_t no_buffer = 0;  // pool_exhausted
  std::uint64_t lost = 0;       // sequence_gap
};

class GvspGapCounter {
 public:
  // A delivered buffer: its block id, whether it completed, and the stream's underruns so far.
  GvspGaps on_buffer(std::uint64_t block, bool completed, std::uint64_t underruns) noexcept {
    GvspGaps g;
    const auto missing = last_block_ ? gvsp_frames_between(*last_block_, block) : std::nullopt;
    if (!completed && last_block_ && !missing) {
      ++unplaced_;
      return g;
    }
    if (missing) {
      const std::uint64_t skipped = *missing - std::min<std::uint64_t>(*missing, unplaced_);
      const std::uint64_t refused = underruns > underruns_seen_ ? underruns - underruns_seen_ : 0;
      g.no_buffer = std::min(skipped, refused);
      g.lost = skipped - g.no_buffer;
    }
    unplaced_ = 0;
    underruns_seen_ = underruns;
    last_block_ = block;
    return g;
  }

  // A new stream: its ids and underruns start afresh.
  void reset() noexcept { *this = GvspGapCounter{}; }

 private:
  std::optional<std::uint64_t> last_block_;
  std::uint64_t underruns_seen_ = 0;
  std::uint64_t unplaced_ = 0;
};

}  // namespace lfr::hal
