#pragma once
// A simulated PMD-style time-of-flight sensor: from what a pixel sees (radial distance and
// reflectance, rendered by the caller: analytic scenes now, the mesh renderer later) it
// synthesises the four raw phase images the sensor would deliver and writes them as a wire
// frame (tof_frame.hpp), so that the decoder, the USB backend and the HIL runner see what a
// real device sends.
//
// The model, per pixel and phase k (sample units; the paper's ToF camera was simulated by a
// framework emulating such characteristics):
//   A      = amplitude_at_1m * reflectance / d^2       (active light falls with distance^2)
//   phi    = 4 pi f d / c + wiggle * sin(4 * that)     (the cyclic "wiggling" error)
//   a_k    = dark + ambient + A + A cos(phi + k pi / 2) (correlation of the modulated light)
//   noise  = shot noise (variance (a_k - dark) / electrons_per_unit) + read noise
//   a_k is rounded to an integer and clipped to the 12-bit range (saturation).
// Optional multipath at concave edges (multipath > 0): where the surface is continuous but
// creased away from the sensor (a pixel farther than the mean of its neighbours `reach` pixels
// either side, a corner seen from inside), each neighbour's surface lights the pixel's too,
// and that light comes back along the longer path sensor -> neighbour -> pixel -> sensor:
//   A_mp  = multipath * A_neighbour * reflectance,  half path (d_n + |n p| + d_p) / 2,
// with |n p| from the two distances and the pixels' angle apart; added to the direct light as
// a second phasor, it biases the decoded depth long near the crease, as real sensors do.
// Decoding its output recovers d within predicted_sigma_m (a statistical test checks it).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "lfr/hal/error.hpp"
#include "lfr/hal/tof/tof_frame.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr::hal {

struct TofSensorModel {
  std::uint32_t modulation_hz = 20'000'000;  // unambiguous range 7.49 m
  std::uint32_t exposure_us = 1000;
  float amplitude_at_1m = 1500.0f;  // sample units for reflectance 1 at 1 m
  float ambient = 120.0f;           // background light, sample units
  float dark = 64.0f;               // the level with no light at all
  float electrons_per_unit = 4.0f;
  float read_noise = 2.0f;  // sample units, standard deviation
  float wiggling_m = 0.0f;  // amplitude of the cyclic error, metres
  float multipath = 0.0f;   // share of a neighbour's light bounced onto a creased pixel (0: off)
  std::uint32_t multipath_reach_px = 3;  // neighbours this far either side light the pixel
  float pixel_angle_rad = 0.0035f;       // angle between adjacent pixels' rays (~64 deg / 320)
  float crease_min_m = 0.002f;           // bulge that counts as a crease, metres
  float edge_max_m = 0.05f;              // a larger step to a neighbour is an occlusion edge
};

class TofSimulator {
 public:
  // Fails with invalid_configuration for sizes outside 1 .. 2048 or a model out of range.
  static expected<TofSimulator, Error> create(const TofSensorModel& model, std::uint16_t width,
                                              std::uint16_t height, std::uint64_t seed = 1);

  // One frame of the scene: `distance_m` (radial, per sensor pixel; <= 0: nothing there, no
  // active light returns) and `reflectance` (0 .. 1), both width * height. `stamp` gives the
  // sequence, time and trigger id; its size and modulation fields are the simulator's.
  // Returns the frame's size in `out`. Allocates nothing.
  expected<std::size_t, Error> synthesise(std::span<const float> distance_m,
                                          std::span<const float> reflectance,
                                          const TofFrameHeader& stamp,
                                          std::span<std::uint8_t> out) noexcept;

  // What decoding should give for a surface at distance d: the distance the wiggling shifts
  // it to (wrapped into the unambiguous range), and the standard deviation of the decoded
  // distance from the noise (both in metres, radial).
  // The exposure of the frames to come relative to the model's (> 0; 1 at create()): what an
  // auto-exposure sets so that near, bright surfaces do not saturate.
  void set_exposure(float relative) noexcept {
    if (relative > 0.0f && std::isfinite(relative)) {
      exposure_ = relative;
    }
  }
  [[nodiscard]] float exposure() const noexcept { return exposure_; }
  [[nodiscard]] double expected_distance_m(double d) const noexcept;
  [[nodiscard]] double predicted_sigma_m(double d, double reflectance) const noexcept;

  [[nodiscard]] const TofSensorModel& model() const noexcept { return model_; }
  [[nodiscard]] std::size_t frame_bytes() const noexcept {
    return tof_frame_bytes(width_, height_);
  }

 private:
  TofSimulator(const TofSensorModel& model, std::uint16_t width, std::uint16_t height,
               std::uint64_t seed)
      : model_(model), width_(width), height_(height), rng_(seed) {}

  TofSensorModel model_;
  std::uint16_t width_;
  std::uint16_t height_;
  std::mt19937_64 rng_;
  float exposure_ = 1.0f;
  std::normal_distribution<float> normal_{0.0f, 1.0f};
  std::vector<std::uint16_t> samples_;
};

}  // namespace lfr::hal
