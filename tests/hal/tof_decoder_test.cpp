// ToF decoding and the simulated sensor: known answers from hand-made samples, the
// invalidations, the flying-pixel filter, undistortion, and a statistical test that decoding
// the simulator's frames recovers the scene within the noise its model predicts.
#include "lfr/hal/tof/tof_decoder.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <vector>

#include "lfr/hal/sim/tof_simulator.hpp"

namespace {

using lfr::hal::TofDecoder;
using lfr::hal::TofDecoderConfig;
using lfr::hal::TofFrameHeader;
using lfr::hal::TofSimulator;

constexpr std::uint16_t kW = 80;
constexpr std::uint16_t kH = 60;
constexpr std::size_t kN = std::size_t{kW} * kH;

lfr::hal::Intrinsics intrinsics() {
  return {70.0f, 70.0f, 39.5f, 29.5f};
}

TofDecoderConfig config() {
  TofDecoderConfig c;
  c.width = kW;
  c.height = kH;
  c.intrinsics = intrinsics();
  c.undistort = false;
  c.flying_pixel_ratio = 0.0f;
  return c;
}

// A frame whose every pixel has amplitude a and background b at radial distance d.
std::vector<std::uint8_t> ideal_frame(double d, double a, double b, std::uint32_t f_hz,
                                      std::uint16_t w = kW, std::uint16_t h = kH) {
  const double phase = 4.0 * std::numbers::pi * f_hz * d / lfr::hal::kSpeedOfLight;
  std::vector<std::uint16_t> samples(4 * std::size_t{w} * h);
  for (std::size_t k = 0; k < 4; ++k) {
    const double v = b + a * std::cos(phase + double(k) * std::numbers::pi / 2.0);
    for (std::size_t i = 0; i < std::size_t{w} * h; ++i) {
      samples[k * w * h + i] =
          static_cast<std::uint16_t>(std::clamp(std::lround(v), 0L, long{lfr::hal::kTofMaxSample}));
    }
  }
  TofFrameHeader header;
  header.width = w;
  header.height = h;
  header.modulation_hz = f_hz;
  std::vector<std::uint8_t> bytes(lfr::hal::tof_frame_bytes(w, h));
  EXPECT_TRUE(lfr::hal::write_tof_frame(header, samples, bytes));
  return bytes;
}

struct Decoded {
  std::vector<float> depth = std::vector<float>(kN);
  std::vector<float> amplitude = std::vector<float>(kN);
  std::vector<float> intensity = std::vector<float>(kN);
  lfr::hal::TofDecodeStats stats;
};

Decoded decode(TofDecoder& dec, const std::vector<std::uint8_t>& bytes) {
  Decoded out;
  const auto frame = lfr::hal::parse_tof_frame(bytes).value();
  out.stats = dec.decode(frame, {out.depth, out.amplitude, out.intensity}).value();
  return out;
}

// The z of the ray through pixel i for radial distance r (pinhole, no distortion).
double z_of(std::size_t i, double r) {
  const auto k = intrinsics();
  const double x = (double(i % kW) - k.cx) / k.fx;
  const double y = (double(i / kW) - k.cy) / k.fy;
  return r / std::sqrt(x * x + y * y + 1.0);
}

TEST(TofDecoder, RefusesNonsenseConfigurations) {
  TofDecoderConfig c = config();
  c.width = 0;
  EXPECT_FALSE(TofDecoder::create(c));
  c = config();
  c.intrinsics.fx = 0.0f;
  EXPECT_FALSE(TofDecoder::create(c));
  c = config();
  c.flying_pixel_ratio = 1.5f;
  EXPECT_FALSE(TofDecoder::create(c));
}

TEST(TofDecoder, RefusesFramesOfAnotherSizeAndWrongOutputs) {
  auto dec = TofDecoder::create(config()).value();
  const auto other = ideal_frame(1.0, 300, 900, 20'000'000, 8, 8);
  std::vector<float> depth(kN);
  EXPECT_FALSE(dec.decode(lfr::hal::parse_tof_frame(other).value(), {depth, {}, {}}));
  const auto right = ideal_frame(1.0, 300, 900, 20'000'000);
  std::vector<float> small(kN - 1);
  EXPECT_FALSE(dec.decode(lfr::hal::parse_tof_frame(right).value(), {small, {}, {}}));
}

TEST(TofDecoder, RecoversDistanceAmplitudeAndIntensityOfIdealSamples) {
  auto dec = TofDecoder::create(config()).value();
  for (const double d : {0.4, 1.0, 2.5, 5.0, 7.0}) {
    const Decoded out = decode(dec, ideal_frame(d, 500.0, 1500.0, 20'000'000));
    EXPECT_EQ(out.stats.valid, kN);
    for (const std::size_t i : {std::size_t{0}, kN / 2 + kW / 2, kN - 1}) {
      // Rounding the samples to integers moves the phase by up to ~1 / 500 rad: 2.4 mm.
      EXPECT_NEAR(out.depth[i], z_of(i, d), 2.5e-3) << d;
      EXPECT_NEAR(out.amplitude[i], 500.0, 1.0);
      EXPECT_NEAR(out.intensity[i], 1500.0, 0.5);
    }
  }
}

TEST(TofDecoder, DistancesBeyondTheUnambiguousRangeWrap) {
  auto dec = TofDecoder::create(config()).value();
  const double range = lfr::hal::unambiguous_range_m(20'000'000);
  EXPECT_NEAR(range, 7.4948, 1e-3);
  const Decoded out = decode(dec, ideal_frame(range + 1.25, 500.0, 1500.0, 20'000'000));
  const std::size_t centre = kN / 2 + kW / 2;
  EXPECT_NEAR(out.depth[centre], z_of(centre, 1.25), 2e-3);
  // The frame's own modulation frequency sets the scale: at 60 MHz the range is a third.
  const Decoded fast = decode(dec, ideal_frame(3.0, 500.0, 1500.0, 60'000'000));
  EXPECT_NEAR(fast.depth[centre], z_of(centre, 3.0 - lfr::hal::unambiguous_range_m(60'000'000)),
              2e-3);
}

TEST(TofDecoder, SaturatedAndDarkPixelsAreInvalid) {
  auto dec = TofDecoder::create(config()).value();
  const Decoded bright = decode(dec, ideal_frame(1.0, 2000.0, 3000.0, 20'000'000));  // up to 5000
  EXPECT_EQ(bright.stats.saturated, kN);
  EXPECT_EQ(bright.stats.valid, 0u);
  EXPECT_EQ(bright.depth[100], 0.0f);
  const Decoded dark = decode(dec, ideal_frame(1.0, 3.0, 800.0, 20'000'000));
  EXPECT_EQ(dark.stats.low_amplitude, kN);
  EXPECT_EQ(dark.depth[100], 0.0f);
}

TEST(TofDecoder, FlyingPixelsBetweenTwoSurfacesAreRemoved) {
  // 1 m | one column at 2 m | 3 m: the middle column sees both surfaces.
  std::vector<float> depth(kN);
  for (std::size_t i = 0; i < kN; ++i) {
    const std::size_t x = i % kW;
    depth[i] = x < 40 ? 1.0f : (x == 40 ? 2.0f : 3.0f);
  }
  std::vector<float> scratch(kN);
  const std::size_t marked = lfr::hal::filter_flying_pixels(depth, kW, kH, 0.03f, scratch);
  EXPECT_EQ(marked, std::size_t{kH});
  for (std::size_t y = 0; y < kH; ++y) {
    EXPECT_EQ(depth[y * kW + 40], 0.0f);
    EXPECT_EQ(depth[y * kW + 39], 1.0f);  // the edges of both surfaces stay
    EXPECT_EQ(depth[y * kW + 41], 3.0f);
  }
  // A clean step, and a smooth slope, keep every pixel.
  for (std::size_t i = 0; i < kN; ++i) {
    depth[i] = (i % kW) < 40 ? 1.0f : 3.0f;
  }
  EXPECT_EQ(lfr::hal::filter_flying_pixels(depth, kW, kH, 0.03f, scratch), 0u);
  for (std::size_t i = 0; i < kN; ++i) {
    depth[i] = 1.0f + 0.005f * float(i % kW);
  }
  EXPECT_EQ(lfr::hal::filter_flying_pixels(depth, kW, kH, 0.03f, scratch), 0u);
}

// A fronto-parallel plane at z through a lens with distortion `dist`: per sensor pixel, the
// radial distance along the ray the lens bends to it.
std::vector<float> plane_distances(double z, const lfr::hal::Distortion& dist) {
  const auto k = intrinsics();
  std::vector<float> d(kN);
  for (std::size_t i = 0; i < kN; ++i) {
    const auto [x, y] =
        lfr::hal::undistort(dist, (double(i % kW) - k.cx) / k.fx, (double(i / kW) - k.cy) / k.fy);
    d[i] = static_cast<float>(z * std::sqrt(x * x + y * y + 1.0));
  }
  return d;
}

TEST(TofDecoder, UndistortionMakesAPlaneFlat) {
  lfr::hal::Distortion dist;
  dist.k1 = -0.25f;
  dist.k2 = 0.08f;
  dist.p1 = 0.002f;
  lfr::hal::TofSensorModel model;
  model.read_noise = 0.0f;
  model.electrons_per_unit = 1e6f;  // next to no noise: the geometry is under test
  auto sim = TofSimulator::create(model, kW, kH).value();
  std::vector<std::uint8_t> bytes(sim.frame_bytes());
  const std::vector<float> reflectance(kN, 0.8f);
  ASSERT_TRUE(sim.synthesise(plane_distances(1.2, dist), reflectance, {}, bytes));
  TofDecoderConfig c = config();
  c.distortion = dist;
  c.undistort = true;
  auto dec = TofDecoder::create(c).value();
  const Decoded out = decode(dec, bytes);
  EXPECT_GT(out.stats.valid, kN * 9 / 10);
  double worst = 0.0;
  for (std::size_t i = 0; i < kN; ++i) {
    if (out.depth[i] > 0.0f) {
      // Nearest-pixel remapping puts a pixel's depth on a ray up to half a pixel away.
      worst = std::max(worst, std::fabs(out.depth[i] - 1.2));
    }
  }
  EXPECT_LT(worst, 0.01);
  // Left in the sensor's geometry, each pixel's own ray gives the same plane too.
  c.undistort = false;
  auto raw = TofDecoder::create(c).value();
  const Decoded same = decode(raw, bytes);
  for (const std::size_t i : {std::size_t{0}, kN / 3, kN - 1}) {
    EXPECT_NEAR(same.depth[i], 1.2, 2e-3);
  }
}

TEST(TofSimulator, DecodedDistanceMatchesTheModelsNoise) {
  // A plane at 1.5 m (radial, every pixel), reflectance 0.5: many frames, every pixel.
  lfr::hal::TofSensorModel model;
  auto sim = TofSimulator::create(model, kW, kH, 42).value();
  auto dec = TofDecoder::create(config()).value();
  const double d = 1.5;
  const std::vector<float> distance(kN, float(d));
  const std::vector<float> reflectance(kN, 0.5f);
  std::vector<std::uint8_t> bytes(sim.frame_bytes());
  double sum = 0.0;
  double sum2 = 0.0;
  std::size_t count = 0;
  for (std::uint32_t f = 0; f < 10; ++f) {
    TofFrameHeader stamp;
    stamp.sequence = f;
    ASSERT_TRUE(sim.synthesise(distance, reflectance, stamp, bytes));
    const Decoded out = decode(dec, bytes);
    ASSERT_EQ(out.stats.valid, kN);
    for (std::size_t i = 0; i < kN; ++i) {
      const double radial = out.depth[i] / z_of(i, 1.0);
      const double e = radial - d;
      sum += e;
      sum2 += e * e;
      ++count;
    }
  }
  const double mean = sum / double(count);
  const double sd = std::sqrt(sum2 / double(count) - mean * mean);
  const double predicted = sim.predicted_sigma_m(d, 0.5);
  EXPECT_GT(predicted, 0.005);  // the test has noise to measure, 1-3 % of the distance
  EXPECT_LT(predicted, 0.05);
  std::printf("plane at %.2f m: bias %.5f m, spread %.5f m, predicted %.5f m (%zu samples)\n", d,
              mean, sd, predicted, count);
  // Unbiased within 4 standard errors, spread within 10 % of the prediction.
  EXPECT_LT(std::fabs(mean), 4.0 * predicted / std::sqrt(double(count)) + 1e-4);
  EXPECT_NEAR(sd / predicted, 1.0, 0.10);
}

TEST(TofDecoder, TwoFrequenciesUnwrapBeyondEitherRange) {
  // 9.3 m lies beyond both 7.49 m (20 MHz) and 5.00 m (30 MHz); together they reach 15 m.
  lfr::hal::TofSensorModel model;
  model.amplitude_at_1m = 60000.0f;  // a bright far target, so noise stays small at 9 m
  auto dec = TofDecoder::create(config()).value();
  std::vector<float> depth[2] = {std::vector<float>(kN), std::vector<float>(kN)};
  const std::uint32_t freq[2] = {20'000'000, 30'000'000};
  const std::vector<float> distance(kN, 9.3f);
  const std::vector<float> reflectance(kN, 1.0f);
  for (int f = 0; f < 2; ++f) {
    model.modulation_hz = freq[f];
    auto sim = TofSimulator::create(model, kW, kH, 7 + f).value();
    std::vector<std::uint8_t> bytes(sim.frame_bytes());
    ASSERT_TRUE(sim.synthesise(distance, reflectance, {}, bytes));
    ASSERT_TRUE(dec.decode(lfr::hal::parse_tof_frame(bytes).value(), {depth[f], {}, {}}));
  }
  const std::size_t centre = kN / 2 + kW / 2;
  EXPECT_NEAR(depth[0][centre] / z_of(centre, 1.0), 9.3 - 7.4948, 0.05);  // each one wraps
  std::vector<float> out(kN);
  const std::size_t n = dec.unwrap(depth[0], freq[0], depth[1], freq[1], 14.9f, 0.25f, out).value();
  EXPECT_GT(n, kN * 99 / 100);
  std::size_t right = 0;
  for (std::size_t i = 0; i < kN; ++i) {
    right += std::fabs(out[i] / z_of(i, 1.0) - 9.3) < 0.05 ? 1U : 0U;
  }
  EXPECT_GT(right, kN * 99 / 100);
  EXPECT_FALSE(dec.unwrap(depth[0], freq[0], depth[1], freq[0], 14.9f, 0.25f, out));
}

TEST(TofSimulator, WigglingShiftsDistanceAsModelled) {
  lfr::hal::TofSensorModel model;
  model.wiggling_m = 0.02f;
  model.electrons_per_unit = 1e6f;
  model.read_noise = 0.0f;
  auto sim = TofSimulator::create(model, kW, kH).value();
  auto dec = TofDecoder::create(config()).value();
  std::vector<std::uint8_t> bytes(sim.frame_bytes());
  const std::vector<float> reflectance(kN, 0.8f);
  const std::size_t centre = kN / 2 + kW / 2;
  double largest_shift = 0.0;
  for (const double d : {0.9, 1.1, 1.3, 1.5, 1.7}) {
    ASSERT_TRUE(sim.synthesise(std::vector<float>(kN, float(d)), reflectance, {}, bytes));
    const Decoded out = decode(dec, bytes);
    const double radial = out.depth[centre] / z_of(centre, 1.0);
    // Within what rounding the samples costs (amplitude 200-700 here).
    EXPECT_NEAR(radial, sim.expected_distance_m(d), 4e-3) << d;
    largest_shift = std::max(largest_shift, std::fabs(sim.expected_distance_m(d) - d));
  }
  EXPECT_GT(largest_shift, 0.01);  // the cyclic error is there to see
}

// Multipath: a concave crease (a corner seen from inside: the middle column farthest) reads
// long near the crease when multipath is on, and nothing changes on a convex ridge, at an
// occlusion step, or away from the crease.
TEST(TofSimulator, MultipathBiasesConcaveCreasesLongAndNothingElse) {
  const auto profile = [](double centre, double slope, bool step) {
    std::vector<float> d(kN);
    for (std::size_t i = 0; i < kN; ++i) {
      const double u = double(i % kW) - 39.5;
      d[i] = static_cast<float>(step ? (u < 0 ? centre : centre + 0.4)
                                     : centre + slope * std::fabs(u));
    }
    return d;
  };
  const std::vector<float> reflectance(kN, 0.9f);
  const auto decoded_radial = [&](const std::vector<float>& distance, float multipath) {
    lfr::hal::TofSensorModel model;
    model.read_noise = 0.0f;
    model.electrons_per_unit = 1e6f;  // no noise: the bias is under test
    model.multipath = multipath;
    auto sim = TofSimulator::create(model, kW, kH).value();
    std::vector<std::uint8_t> bytes(sim.frame_bytes());
    EXPECT_TRUE(sim.synthesise(distance, reflectance, {}, bytes));
    auto dec = TofDecoder::create(config()).value();
    const Decoded out = decode(dec, bytes);
    std::vector<double> radial(kN);
    for (std::size_t i = 0; i < kN; ++i) {
      const double x = (double(i % kW) - 39.5) / 70.0;
      const double y = (double(i / kW) - 29.5) / 70.0;
      radial[i] = out.depth[i] * std::sqrt(x * x + y * y + 1.0);
    }
    return radial;
  };
  const std::size_t row = 30 * kW;
  const auto concave = profile(2.0, -0.01, false);  // the middle farthest: a corner's inside
  const auto with = decoded_radial(concave, 0.3f);
  const auto without = decoded_radial(concave, 0.0f);
  const double crease_bias = with[row + 40] - without[row + 40];
  // Between the direct path and the bounce's: the neighbours 3 px away are 3 cm nearer and
  // 3.65 cm from the crease (law of cosines, 0.0105 rad apart), so the bounce's half path is
  // (1.97 + 0.0365 + 2.0) / 2 = 2.0033 m: at most 3.3 mm long.
  EXPECT_GT(crease_bias, 0.0005) << "the crease reads long";
  EXPECT_LT(crease_bias, 0.0033) << "longer than the bounce itself";
  EXPECT_NEAR(with[row + 10], without[row + 10], 1e-4) << "away from the crease: unchanged";
  for (const auto& scene : {profile(2.0, 0.01, false), profile(2.0, 0.0, true)}) {  // ridge, step
    const auto a = decoded_radial(scene, 0.3f);
    const auto b = decoded_radial(scene, 0.0f);
    for (std::size_t u = 0; u < kW; ++u) {
      EXPECT_NEAR(a[row + u], b[row + u], 1e-4) << u;
    }
  }
  std::printf("multipath 0.3 at a 2 m concave crease: %.1f mm long\n", crease_bias * 1000.0);
}

TEST(TofSimulator, CloseBrightSurfacesSaturateAndFarDarkOnesFade) {
  lfr::hal::TofSensorModel model;
  auto sim = TofSimulator::create(model, kW, kH).value();
  TofDecoderConfig c = config();
  // Noise alone gives an amplitude of about 4 here (Rayleigh): the threshold sits well above.
  c.min_amplitude = 30.0f;
  auto dec = TofDecoder::create(c).value();
  std::vector<std::uint8_t> bytes(sim.frame_bytes());
  ASSERT_TRUE(
      sim.synthesise(std::vector<float>(kN, 0.3f), std::vector<float>(kN, 1.0f), {}, bytes));
  EXPECT_EQ(decode(dec, bytes).stats.saturated, kN);
  ASSERT_TRUE(
      sim.synthesise(std::vector<float>(kN, 7.0f), std::vector<float>(kN, 0.05f), {}, bytes));
  EXPECT_EQ(decode(dec, bytes).stats.low_amplitude, kN);
}

TEST(TofSimulator, WritesTheStampItIsGivenAndRefusesWrongSizes) {
  auto sim = TofSimulator::create({}, kW, kH).value();
  std::vector<std::uint8_t> bytes(sim.frame_bytes());
  TofFrameHeader stamp;
  stamp.sequence = 12;
  stamp.trigger_id = 34;
  stamp.device_time_ns = 56;
  ASSERT_TRUE(
      sim.synthesise(std::vector<float>(kN, 1.0f), std::vector<float>(kN, 0.5f), stamp, bytes));
  const auto frame = lfr::hal::parse_tof_frame(bytes).value();
  EXPECT_EQ(frame.header.sequence, 12u);
  EXPECT_EQ(frame.header.trigger_id, 34u);
  EXPECT_EQ(frame.header.device_time_ns, 56u);
  EXPECT_EQ(frame.header.width, kW);
  EXPECT_EQ(frame.header.modulation_hz, sim.model().modulation_hz);
  EXPECT_FALSE(
      sim.synthesise(std::vector<float>(kN - 1, 1.0f), std::vector<float>(kN, 0.5f), stamp, bytes));
  EXPECT_FALSE(TofSimulator::create({}, 0, kH));
  lfr::hal::TofSensorModel bad;
  bad.electrons_per_unit = 0.0f;
  EXPECT_FALSE(TofSimulator::create(bad, kW, kH));
}

}  // namespace
