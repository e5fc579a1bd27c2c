// Micro-benchmarks of the light-field geometry (direction -> spherical triangle lookup), of
// the two ground-truth mesh renderers (ray casting and rasterising) and of the block codecs'
// decoding (what opening a block-coded light field costs), and of the CPU warp's making of
// coarser depth levels.
//   build/release/bench/lfr_lf_bench --benchmark_repetitions=10
//       --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <optional>
#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include "lfr/lf/geometry/icosphere.hpp"
#include "lfr/lf/offline/codec_encoder.hpp"
#include "lfr/lf/offline/mesh_rasteriser.hpp"
#include "lfr/lf/offline/mesh_renderer.hpp"
#include "lfr/lf/render/warp_levels.hpp"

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

// A ball of 20 480 triangles (icosphere level 5) filling most of a 640 x 480 view.
lfr::lf::Mesh ball() {
  const auto ico = lfr::lf::Icosphere::create(5).value();
  lfr::lf::Mesh m;
  for (const glm::vec3& v : ico.vertices()) {
    m.positions.push_back(0.1f * v);
    m.colours.push_back(0.5f * v + 0.5f);
  }
  for (const auto& t : ico.triangles()) {
    m.triangles.push_back(t.v);
    m.triangle_materials.push_back(0);
  }
  m.materials.push_back({});
  return m;
}

const lfr::lf::Intrinsics kVga{500.0f, 500.0f, 320.0f, 240.0f, 640, 480};

void BM_Mesh_RayCast(benchmark::State& state) {
  const auto mesh = ball();
  const lfr::lf::MeshRenderer rays(mesh);
  std::vector<std::uint8_t> rgb(kVga.pixels() * 3);
  std::vector<float> depth(kVga.pixels());
  const auto pose = lfr::lf::Pose::look_at({0.1f, 0.1f, -0.3f}, {0, 0, 0}, {0, 1, 0});
  for (auto _ : state) {
    benchmark::DoNotOptimize(rays.render(kVga, pose, {rgb, depth, {}}));
  }
}
BENCHMARK(BM_Mesh_RayCast)->Unit(benchmark::kMillisecond);

void BM_Mesh_Rasterise(benchmark::State& state) {
  const auto mesh = ball();
  auto raster = lfr::lf::MeshRasteriser::create(mesh, kVga.width, kVga.height).value();
  std::vector<std::uint8_t> rgb(kVga.pixels() * 3);
  std::vector<float> depth(kVga.pixels());
  const auto pose = lfr::lf::Pose::look_at({0.1f, 0.1f, -0.3f}, {0, 0, 0}, {0, 1, 0});
  for (auto _ : state) {
    benchmark::DoNotOptimize(raster.render(kVga, pose, {rgb, depth, {}}));
  }
}
BENCHMARK(BM_Mesh_Rasterise)->Unit(benchmark::kMillisecond);

// One 256x256 camera map of the ball (colour smooth, a silhouette in every other block row):
// its colour and depth codes (empty off the ball).
constexpr std::uint32_t kRes = 256;
struct BallMap {
  std::vector<std::uint8_t> rgb;
  std::vector<std::uint16_t> codes;
};
// None where the ball did not render (the benchmark then skipped, saying so).
std::optional<BallMap> ball_map(benchmark::State& state) {
  const lfr::lf::Intrinsics k{300.0f, 300.0f, 128.0f, 128.0f, kRes, kRes};
  const auto mesh = ball();
  const lfr::lf::MeshRenderer rays(mesh);
  BallMap m{std::vector<std::uint8_t>(k.pixels() * 3, 0), {}};
  std::vector<float> depth(k.pixels());
  const auto pose = lfr::lf::Pose::look_at({0.05f, 0.1f, -0.3f}, {0, 0, 0}, {0, 1, 0});
  if (!rays.render(k, pose, {m.rgb, depth, {}})) {
    state.SkipWithError("the ball did not render");
    return std::nullopt;
  }
  m.codes.assign(k.pixels(), 0);
  for (std::size_t i = 0; i < m.codes.size(); ++i) {
    m.codes[i] = depth[i] > 0.0f ? static_cast<std::uint16_t>((depth[i] - 0.2f) / 0.2f * 60000.0f)
                                 : lfr::lf::kDepthEmpty;
  }
  return m;
}

// The ball's map, encoded by each codec; decoded into buffers already touched, so that page
// faults (what the first decode of a light field also pays) are not counted.
void BM_DecodeMaps(benchmark::State& state) {
  const auto codec = static_cast<lfr::lf::Codec>(state.range(0));
  const auto rendered = ball_map(state);
  if (!rendered) {
    return;
  }
  const auto& codes = rendered->codes;
  auto maps = lfr::lf::encode_maps(codec, kRes, 1, std::as_bytes(std::span(rendered->rgb)),
                                   std::as_bytes(std::span(codes)), 1);
  if (!maps) {
    state.SkipWithError("codec not encodable in this build");
    return;
  }
  std::vector<std::uint8_t> rgb_out(rendered->rgb.size(), 1);
  std::vector<std::uint16_t> depth_out(codes.size(), 1);
  for (auto _ : state) {
    lfr::lf::decode_maps(codec, kRes, maps->colour, maps->depth, rgb_out, depth_out);
    benchmark::DoNotOptimize(rgb_out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t{kRes} * kRes);
  state.SetLabel(std::string(lfr::lf::name(codec)));
}
BENCHMARK(BM_DecodeMaps)
    ->Arg(static_cast<int>(lfr::lf::Codec::raw))
    ->Arg(static_cast<int>(lfr::lf::Codec::dxt3))
    ->Arg(static_cast<int>(lfr::lf::Codec::bc1_bc4))
    ->Arg(static_cast<int>(lfr::lf::Codec::etc2_eac))
    ->Unit(benchmark::kMicrosecond);

// The warp's levels of detail as views need them: the ball's map made a level coarser, whole
// (WarpLevels::coarsen), and block by block from 4x4 blocks (coarsen_block, as the depth
// cache makes its first level from a block codec's blocks).
constexpr std::uint32_t kToleranceCodes = 300;  // the depth codes averaged with the nearest
void BM_WarpLevels_Coarsen(benchmark::State& state) {
  const auto rendered = ball_map(state);
  if (!rendered) {
    return;
  }
  const auto& codes = rendered->codes;
  std::vector<std::uint16_t> coarse(codes.size() / 4, 1);
  constexpr std::uint32_t kHalf = kRes / 2;
  for (auto _ : state) {
    lfr::lf::WarpLevels::coarsen(codes, kRes, coarse, kToleranceCodes, {0, 0, kHalf, kHalf});
    benchmark::DoNotOptimize(coarse.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t{kHalf} * kHalf);
}
BENCHMARK(BM_WarpLevels_Coarsen)->Unit(benchmark::kMicrosecond);

void BM_WarpLevels_CoarsenBlock(benchmark::State& state) {
  const auto rendered = ball_map(state);
  if (!rendered) {
    return;
  }
  const auto& codes = rendered->codes;
  // The map as 4x4 blocks, row-major within each (decode_depth_block's order).
  std::vector<std::uint16_t> blocks(codes.size());
  for (std::uint32_t y = 0; y < kRes; ++y) {
    for (std::uint32_t x = 0; x < kRes; ++x) {
      const std::size_t b = std::size_t{y / 4} * (kRes / 4) + x / 4;
      blocks[b * 16 + (y % 4) * 4 + x % 4] = codes[std::size_t{y} * kRes + x];
    }
  }
  std::vector<std::uint16_t> coarse(codes.size() / 4, 1);
  for (auto _ : state) {
    for (std::size_t b = 0; b < blocks.size() / 16; ++b) {
      lfr::lf::WarpLevels::coarsen_block(blocks.data() + b * 16, kToleranceCodes,
                                         coarse.data() + b * 4);
    }
    benchmark::DoNotOptimize(coarse.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t{kRes / 2} * (kRes / 2));
}
BENCHMARK(BM_WarpLevels_CoarsenBlock)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
