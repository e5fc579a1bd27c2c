#pragma once
// Four-phase time-of-flight decoding, the real-time path from a raw frame (tof_frame.hpp) to
// depth, amplitude and intensity images.
//
// Sample k of a pixel is the correlation at phase offset k * 90 degrees,
// a_k = B + A cos(phi + k pi / 2), so
//   phi = atan2(a3 - a1, a0 - a2)   wrapped to [0, 2 pi)
//   A   = sqrt((a3 - a1)^2 + (a0 - a2)^2) / 2     (amplitude)
//   B   = (a0 + a1 + a2 + a3) / 4                 (intensity)
//   d   = c / (4 pi f_mod) * phi                  (radial distance, within c / (2 f_mod))
// Pixels with a saturated sample or an amplitude too low for a trustworthy phase are
// invalid (depth 0), as are flying pixels: at a depth edge a pixel that sees both surfaces
// reports a depth between them, unlike both neighbours on one axis. The output is the
// undistorted pinhole image of the same intrinsics, through a table built at create(), and
// its depth is z along the optical axis (what registration into the RGB camera needs).

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "lfr/hal/core/lens.hpp"
#include "lfr/hal/error.hpp"
#include "lfr/hal/tof/tof_frame.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr::hal {

inline constexpr double kSpeedOfLight = 299'792'458.0;  // m/s

// The distance at which the phase wraps: c / (2 f_mod).
[[nodiscard]] constexpr double unambiguous_range_m(std::uint32_t modulation_hz) noexcept {
  return kSpeedOfLight / (2.0 * modulation_hz);
}

struct TofDecoderConfig {
  std::uint16_t width = 0;  // of the sensor and of the output
  std::uint16_t height = 0;
  Intrinsics intrinsics{};  // the sensor's
  Distortion distortion{};
  bool undistort = true;                     // false: output in the sensor's own geometry
  float min_amplitude = 8.0f;                // sample units
  std::uint16_t saturation = kTofMaxSample;  // a sample at or above it invalidates the pixel
  // Relative depth step to both neighbours that marks a flying pixel (0: no filter); it must
  // stand clear of the noise between neighbours (about 1.5 % of the distance at 1 m here).
  float flying_pixel_ratio = 0.06f;
};

// Caller-owned output images, width * height each; any may be empty (not wanted), but
// depth is required for the flying-pixel filter.
struct TofImages {
  std::span<float> depth_m;    // z along the optical axis; 0 where invalid
  std::span<float> amplitude;  // sample units
  std::span<float> intensity;  // sample units
};

struct TofDecodeStats {
  std::size_t valid = 0;
  std::size_t saturated = 0;
  std::size_t low_amplitude = 0;
  std::size_t flying = 0;
  std::size_t outside = 0;  // output pixels that no sensor pixel covers (undistortion)
};

class TofDecoder {
 public:
  // Fails with invalid_configuration for sizes outside 1 .. 2048, non-positive focal
  // lengths or thresholds out of range.
  static expected<TofDecoder, Error> create(const TofDecoderConfig& config);

  // Decodes `frame` (of the configured size, else invalid_configuration; output spans of
  // the wrong size too). The modulation frequency is the frame's own. Allocates nothing.
  expected<TofDecodeStats, Error> decode(const TofFrameView& frame, TofImages out) noexcept;

  // Dual-frequency unwrapping: the depth images of two frames of the same scene taken at
  // modulation frequencies f1 and f2 (each wrapped within its own range) give depth up to
  // `max_range_m` of radial distance (at most where both wraps meet again, e.g. 15 m for 20
  // and 30 MHz): per pixel the pair of wrap counts whose distances agree best, if within
  // `tolerance_m`, else 0; invalid where either input is. All spans width * height; `out`
  // may be one of the inputs. Returns the pixels unwrapped. Allocates nothing.
  expected<std::size_t, Error> unwrap(std::span<const float> depth_f1, std::uint32_t f1,
                                      std::span<const float> depth_f2, std::uint32_t f2,
                                      float max_range_m, float tolerance_m,
                                      std::span<float> out) const noexcept;

  [[nodiscard]] const TofDecoderConfig& config() const noexcept { return config_; }

 private:
  explicit TofDecoder(const TofDecoderConfig& config) : config_(config) {}

  TofDecoderConfig config_;
  std::vector<std::uint32_t> source_;  // per output pixel, its sensor pixel or kOutside
  std::vector<float> z_per_radial_;    // per output pixel, z / radial distance along its ray
  std::vector<float> scratch_;         // the depth before the flying-pixel filter
};

// Marks flying pixels invalid (0) in `depth`: a pixel whose depth differs by more than
// `ratio` of its own from both neighbours on the same row, or on the same column. `before`
// is scratch of the same size. Returns how many were marked.
std::size_t filter_flying_pixels(std::span<float> depth, std::uint16_t width, std::uint16_t height,
                                 float ratio, std::span<float> before) noexcept;

}  // namespace lfr::hal
