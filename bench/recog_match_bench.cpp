// Exact nearest-two descriptor search (DescriptorDatabase::match): 500 query descriptors
// against 5 000, 20 000 and 80 000 entries, SIMD path against its scalar twin. The counter
// "per_cmp" is the time per descriptor comparison (query x entry). And the PnP + RANSAC pose
// initialiser (PnpRansac::solve) on 100 correspondences with 40 % outliers and 1 px noise,
// cycling through 64 scenes.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <random>
#include <vector>

#include "../tests/recog/pnp_scenes.hpp"
#include "lfr/recog/match/descriptor_database.hpp"
#include "lfr/recog/pose/pnp.hpp"

namespace {

using lfr::recog::Descriptor;
using lfr::recog::DescriptorDatabase;
using lfr::recog::DistanceKernel;
using lfr::recog::Match;
using lfr::recog::TrainingFeature;

constexpr std::size_t kQueries = 500;

Descriptor random_descriptor(std::mt19937& rng) {
  // SIFT-like: mostly small values, a few large ones.
  std::uniform_int_distribution<int> v(0, 255);
  Descriptor d{};
  for (auto& b : d) {
    const int x = v(rng);
    b = static_cast<std::uint8_t>((x * x) >> 8);
  }
  return d;
}

void BM_NearestTwo(benchmark::State& state) {
  const auto entries = static_cast<std::size_t>(state.range(0));
  const auto kernel = state.range(1) == 0 ? DistanceKernel::simd : DistanceKernel::scalar;
  std::mt19937 rng(1);
  std::vector<TrainingFeature> features(entries);
  for (std::size_t i = 0; i < entries; ++i) {
    features[i].class_id = static_cast<std::uint16_t>(i % 100);
    features[i].view_id = static_cast<std::uint16_t>((i / 100) % 72);
    features[i].yaw = static_cast<std::uint16_t>(5 * ((i / 100) % 72));
    features[i].keypoint.sigma = 2.0f;
    features[i].descriptor = random_descriptor(rng);
  }
  auto db = DescriptorDatabase::build(features).value();
  db.set_kernel(kernel);
  std::vector<Descriptor> query(kQueries);
  for (auto& q : query) {
    q = random_descriptor(rng);
  }
  std::vector<Match> out(kQueries);
  for (auto _ : state) {
    benchmark::DoNotOptimize(db.match(query, {}, 0.8f, out));
    benchmark::ClobberMemory();
  }
  const double comparisons = double(kQueries) * double(entries);
  state.counters["per_cmp"] = benchmark::Counter(
      comparisons, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetLabel(kernel == DistanceKernel::simd ? "simd" : "scalar");
}

BENCHMARK(BM_NearestTwo)
    ->ArgsProduct({{5000, 20000, 80000}, {0, 1}})
    ->ArgNames({"entries", "scalar"})
    ->Unit(benchmark::kMillisecond);

void BM_PnpRansac(benchmark::State& state) {
  std::mt19937 rng(1);
  std::vector<lfr::testing::pnp::Scene> scenes;
  for (int i = 0; i < 64; ++i) {
    scenes.push_back(lfr::testing::pnp::make_scene(
        rng, {.points = 100, .outlier_ratio = 0.4, .noise_px = 1.0f}));
  }
  auto pnp = lfr::recog::PnpRansac::create(100).value();
  const auto k = lfr::testing::pnp::vga_camera();
  std::size_t next = 0;
  for (auto _ : state) {
    const auto& s = scenes[next++ % scenes.size()];
    benchmark::DoNotOptimize(pnp.solve(s.object, s.image, k));
  }
}

BENCHMARK(BM_PnpRansac)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
