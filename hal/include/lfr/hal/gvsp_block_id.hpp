#pragma once
// GVSP block ids (frame ids) with standard 16-bit ids count 1..65535 and then start again at
// 1: 0 is never used. The number of frames missing between two consecutive ids, and what
// counts as the device starting over rather than frames lost.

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

}  // namespace lfr::hal
