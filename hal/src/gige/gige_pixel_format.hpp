#pragma once
// Pixel formats between lfr and GenICam / Aravis (PFNC codes). Internal to hal.

#include <arv.h>

#include <optional>

#include "lfr/hal/core/frame.hpp"

namespace lfr::hal::detail {

[[nodiscard]] inline std::optional<ArvPixelFormat> to_arv_pixel_format(PixelFormat f) noexcept {
  switch (f) {
    case PixelFormat::mono8:
      return ARV_PIXEL_FORMAT_MONO_8;
    case PixelFormat::mono16:
      return ARV_PIXEL_FORMAT_MONO_16;
    case PixelFormat::rgb8:
      return ARV_PIXEL_FORMAT_RGB_8_PACKED;
    case PixelFormat::bgr8:
      return ARV_PIXEL_FORMAT_BGR_8_PACKED;
    case PixelFormat::bayer_rg8:
      return ARV_PIXEL_FORMAT_BAYER_RG_8;
    default:
      return std::nullopt;  // depth, amplitude, raw ToF: not what a GigE colour camera sends
  }
}

[[nodiscard]] inline std::optional<PixelFormat> from_arv_pixel_format(ArvPixelFormat f) noexcept {
  for (const PixelFormat p : {PixelFormat::mono8, PixelFormat::mono16, PixelFormat::rgb8,
                              PixelFormat::bgr8, PixelFormat::bayer_rg8}) {
    if (to_arv_pixel_format(p) == f) {
      return p;
    }
  }
  return std::nullopt;
}

}  // namespace lfr::hal::detail
