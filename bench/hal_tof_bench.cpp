// The ToF path per frame: parsing and checking a transfer, decoding it (with and without
// undistortion and the flying-pixel filter), and the simulator that feeds the HIL rig.
#include <benchmark/benchmark.h>

#include <vector>

#include "lfr/hal/sim/tof_simulator.hpp"
#include "lfr/hal/tof/tof_decoder.hpp"
#include "lfr/platform/panic.hpp"

namespace {

struct Rig {
  std::uint16_t w;
  std::uint16_t h;
  lfr::hal::TofSimulator sim;
  std::vector<std::uint8_t> bytes;
  std::vector<float> distance;
  std::vector<float> reflectance;

  Rig(std::uint16_t width, std::uint16_t height)
      : w(width),
        h(height),
        sim(lfr::hal::TofSimulator::create({}, width, height).value()),
        bytes(sim.frame_bytes()),
        distance(std::size_t{width} * height),
        reflectance(std::size_t{width} * height, 0.6f) {
    for (std::size_t i = 0; i < distance.size(); ++i) {
      distance[i] = (i % w) < w / 2 ? 1.0f : 2.0f;
    }
    // Benchmarks have no error path but a panic: a rig that cannot be built is a bug.
    const bool synthesised = sim.synthesise(distance, reflectance, {}, bytes).has_value();
    LFR_ASSERT(synthesised, "the simulator synthesises a frame of its own size");
  }
};

void BM_TofParse(benchmark::State& state) {
  Rig rig(static_cast<std::uint16_t>(state.range(0)), static_cast<std::uint16_t>(state.range(1)));
  for (auto _ : state) {
    benchmark::DoNotOptimize(lfr::hal::parse_tof_frame(rig.bytes));
  }
}

void BM_TofDecode(benchmark::State& state) {
  Rig rig(static_cast<std::uint16_t>(state.range(0)), static_cast<std::uint16_t>(state.range(1)));
  lfr::hal::TofDecoderConfig c;
  c.width = rig.w;
  c.height = rig.h;
  c.intrinsics = {0.9f * rig.w, 0.9f * rig.w, 0.5f * rig.w - 0.5f, 0.5f * rig.h - 0.5f};
  c.distortion.k1 = -0.2f;
  c.undistort = state.range(2) != 0;
  c.flying_pixel_ratio = state.range(2) != 0 ? 0.06f : 0.0f;
  auto dec = lfr::hal::TofDecoder::create(c).value();
  const auto frame = lfr::hal::parse_tof_frame(rig.bytes).value();
  std::vector<float> depth(rig.distance.size());
  std::vector<float> amplitude(rig.distance.size());
  for (auto _ : state) {
    benchmark::DoNotOptimize(dec.decode(frame, {depth, amplitude, {}}));
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(depth.size()));
}

void BM_TofSimulate(benchmark::State& state) {
  Rig rig(static_cast<std::uint16_t>(state.range(0)), static_cast<std::uint16_t>(state.range(1)));
  for (auto _ : state) {
    benchmark::DoNotOptimize(rig.sim.synthesise(rig.distance, rig.reflectance, {}, rig.bytes));
  }
}

}  // namespace

BENCHMARK(BM_TofParse)->Args({320, 240})->Args({640, 480});
BENCHMARK(BM_TofDecode)->Args({320, 240, 0})->Args({320, 240, 1})->Args({640, 480, 1});
BENCHMARK(BM_TofSimulate)->Args({320, 240});
BENCHMARK_MAIN();
