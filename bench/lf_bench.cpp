// Micro-benchmarks of the light-field geometry: direction -> spherical triangle lookup.
//   build/release/bench/lfr_lf_bench --benchmark_repetitions=10
//       --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include "lfr/lf/icosphere.hpp"

namespace {

std::vector<glm::vec3> random_directions(std::size_t n) {
  std::mt19937 rng(3);
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::vector<glm::vec3> d(n);
  for (auto& v : d) {
    v = glm::normalize(glm::vec3(g(rng), g(rng), g(rng)));
  }
  return d;
}

// Constant time: the cost must not grow with the camera count (levels 2..5 = 162..10242).
void BM_Icosphere_Locate(benchmark::State& state) {
  const auto sphere = lfr::lf::Icosphere::create(static_cast<int>(state.range(0))).value();
  const auto dirs = random_directions(4096);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sphere.locate(dirs[i++ & 4095]));
  }
  state.counters["cameras"] = static_cast<double>(sphere.vertices().size());
}
BENCHMARK(BM_Icosphere_Locate)->DenseRange(2, 5);

// The peer: testing every triangle.
void BM_Icosphere_LocateBruteForce(benchmark::State& state) {
  const auto sphere = lfr::lf::Icosphere::create(static_cast<int>(state.range(0))).value();
  const auto dirs = random_directions(4096);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sphere.locate_brute_force(dirs[i++ & 4095]));
  }
}
BENCHMARK(BM_Icosphere_LocateBruteForce)->DenseRange(2, 5);

}  // namespace

BENCHMARK_MAIN();
