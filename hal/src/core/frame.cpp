#include "lfr/hal/core/frame.hpp"

namespace lfr::hal {

LFR_DEFINE_NAMED_ENUM(PixelFormat, LFR_HAL_PIXEL_FORMATS)

std::size_t bytes_per_pixel(PixelFormat f) noexcept {
  switch (f) {
    case PixelFormat::rgb8:
    case PixelFormat::bgr8:
      return 3;
    case PixelFormat::bayer_rg8:
    case PixelFormat::mono8:
      return 1;
    case PixelFormat::mono16:
    case PixelFormat::depth_mm16:
      return 2;
    case PixelFormat::depth_m32f:
    case PixelFormat::amplitude32f:
      return 4;
    case PixelFormat::tof_raw12x4:
      return 8;
  }
  return 0;
}

LFR_DEFINE_ERROR_ENUM(DropReason, LFR_HAL_DROP_REASONS)

std::uint64_t StreamStats::dropped_total() const noexcept {
  std::uint64_t sum = 0;
  for (const Counter& c : dropped) {
    sum += c.value();
  }
  return sum;
}

}  // namespace lfr::hal
