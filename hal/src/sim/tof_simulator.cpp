#include "lfr/hal/sim/tof_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "lfr/hal/tof/tof_decoder.hpp"

namespace lfr::hal {
namespace {

constexpr double kPi = std::numbers::pi;

bool valid(const TofSensorModel& m) noexcept {
  return m.modulation_hz >= 1'000 && m.modulation_hz <= 500'000'000 && m.amplitude_at_1m >= 0.0f &&
         m.ambient >= 0.0f && m.dark >= 0.0f && m.dark < float(kTofMaxSample) &&
         m.electrons_per_unit > 0.0f && m.read_noise >= 0.0f && m.wiggling_m >= 0.0f &&
         std::isfinite(m.amplitude_at_1m) && std::isfinite(m.ambient) &&
         std::isfinite(m.wiggling_m) && m.multipath >= 0.0f && m.multipath <= 1.0f &&
         m.multipath_reach_px >= 1 && m.multipath_reach_px <= 64 && m.pixel_angle_rad > 0.0f &&
         m.crease_min_m >= 0.0f && m.edge_max_m > 0.0f;
}

}  // namespace

expected<TofSimulator, Error> TofSimulator::create(const TofSensorModel& model, std::uint16_t width,
                                                   std::uint16_t height, std::uint64_t seed) {
  if (!valid(model) || width < 1 || width > kTofMaxSide || height < 1 || height > kTofMaxSide) {
    return unexpected(Error::invalid_configuration);
  }
  TofSimulator sim(model, width, height, seed);
  sim.samples_.resize(kTofPhases * std::size_t{width} * height);
  return sim;
}

double TofSimulator::expected_distance_m(double d) const noexcept {
  const double to_phase = 4.0 * kPi * model_.modulation_hz / kSpeedOfLight;
  const double phase = d * to_phase;
  double shifted = phase + model_.wiggling_m * to_phase * std::sin(4.0 * phase);
  shifted = std::fmod(shifted, 2.0 * kPi);
  shifted = shifted < 0.0 ? shifted + 2.0 * kPi : shifted;
  return shifted / to_phase;
}

double TofSimulator::predicted_sigma_m(double d, double reflectance) const noexcept {
  // At the exposure set now.
  const double a = double(model_.amplitude_at_1m) * exposure_ * reflectance / (d * d);
  // I = a0 - a2 and Q = a3 - a1 each carry two samples' noise; their light levels add to
  // 2 (ambient + A) whatever the phase. Rounding adds 1/12 per sample.
  const double read = model_.read_noise;
  const double var = 2.0 * (model_.ambient * exposure_ + a) / model_.electrons_per_unit +
                     2.0 * read * read + 2.0 / 12.0;
  const double sigma_phase = std::sqrt(var) / (2.0 * a);  // |(I, Q)| = 2 A
  return sigma_phase * kSpeedOfLight / (4.0 * kPi * model_.modulation_hz);
}

expected<std::size_t, Error> TofSimulator::synthesise(std::span<const float> distance_m,
                                                      std::span<const float> reflectance,
                                                      const TofFrameHeader& stamp,
                                                      std::span<std::uint8_t> out) noexcept {
  const std::size_t n = std::size_t{width_} * height_;
  if (distance_m.size() != n || reflectance.size() != n) {
    return unexpected(Error::invalid_configuration);
  }
  const float to_phase = static_cast<float>(4.0 * kPi * model_.modulation_hz / kSpeedOfLight);
  const float wiggle = model_.wiggling_m * to_phase;
  const float shot = 1.0f / model_.electrons_per_unit;
  // The exposure scales every light the pixel integrates, the active and the ambient.
  const float amplitude_at_1m = model_.amplitude_at_1m * exposure_;
  const float ambient = model_.ambient * exposure_;
  const auto active = [&](std::size_t j) -> float {  // direct amplitude of pixel j
    const float dj = distance_m[j];
    return dj > 0.0f && std::isfinite(dj)
               ? amplitude_at_1m * std::clamp(reflectance[j], 0.0f, 1.0f) / (dj * dj)
               : 0.0f;
  };
  const auto r = static_cast<std::int64_t>(model_.multipath_reach_px);
  for (std::size_t i = 0; i < n; ++i) {
    const float d = distance_m[i];
    float a = 0.0f;
    float phase = 0.0f;
    // The light as a phasor (in-phase, quadrature): direct, then any multipath.
    float re = 0.0f;
    float im = 0.0f;
    if (d > 0.0f && std::isfinite(d)) {
      a = active(i);
      const float p = d * to_phase;
      phase = p + wiggle * std::sin(4.0f * p);
      re = a * std::cos(phase);
      im = a * std::sin(phase);
      if (model_.multipath > 0.0f) {
        const auto x = static_cast<std::int64_t>(i % width_);
        const auto y = static_cast<std::int64_t>(i / width_);
        for (const auto& [dx, dy] : {std::pair{r, 0L}, std::pair{0L, r}}) {
          if (x - dx < 0 || x + dx >= width_ || y - dy < 0 || y + dy >= height_) {
            continue;
          }
          const std::size_t before = static_cast<std::size_t>((y - dy) * width_ + (x - dx));
          const std::size_t after = static_cast<std::size_t>((y + dy) * width_ + (x + dx));
          const float db = distance_m[before];
          const float da = distance_m[after];
          const bool continuous = db > 0.0f && da > 0.0f && std::fabs(db - d) < model_.edge_max_m &&
                                  std::fabs(da - d) < model_.edge_max_m;
          if (!continuous || d - 0.5f * (db + da) < model_.crease_min_m) {
            continue;
          }
          for (const std::size_t j : {before, after}) {
            const float dn = distance_m[j];
            // Law of cosines: the two points' distance from their ranges and the angle apart.
            const float angle = model_.pixel_angle_rad * static_cast<float>(r);
            const float apart =
                std::sqrt(std::max(0.0f, d * d + dn * dn - 2.0f * d * dn * std::cos(angle)));
            const float am = model_.multipath * active(j) * std::clamp(reflectance[i], 0.0f, 1.0f);
            const float pm = 0.5f * (dn + apart + d) * to_phase;
            re += am * std::cos(pm);
            im += am * std::sin(pm);
            a += am;
          }
        }
      }
    }
    for (std::size_t k = 0; k < kTofPhases; ++k) {
      // cos(phase + k pi / 2) of the summed phasor: re, -im, -re, im.
      const float c = k == 0 ? re : k == 1 ? -im : k == 2 ? -re : im;
      const float light = ambient + a + c;
      const float sigma =
          std::sqrt(std::max(light, 0.0f) * shot + model_.read_noise * model_.read_noise);
      const float level = model_.dark + light + sigma * normal_(rng_);
      samples_[k * n + i] = static_cast<std::uint16_t>(
          std::clamp(std::lround(level), 0L, static_cast<long>(kTofMaxSample)));
    }
  }
  TofFrameHeader h = stamp;
  h.width = width_;
  h.height = height_;
  h.modulation_hz = model_.modulation_hz;
  h.exposure_us = static_cast<std::uint32_t>(std::lround(double(model_.exposure_us) * exposure_));
  return write_tof_frame(h, samples_, out);
}

}  // namespace lfr::hal
