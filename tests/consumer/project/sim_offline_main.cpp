// The components beside the runtime: a simulated device (lfr::hal_sim) and offline mesh code
// (lfr::lf_offline), found through the package's `sim` and `offline` components (or
// lfr-sim.pc and lfr-offline.pc).
#include <array>
#include <cstddef>
#include <cstdio>

#include "lfr/hal/sim/test_pattern.hpp"
#include "lfr/lf/offline/mesh.hpp"

int main() {
  std::array<std::byte, 16 * 4> image{};
  lfr::hal::fill_test_pattern(image, 16, 4, lfr::hal::PixelFormat::mono8, 42);
  const auto index = lfr::hal::check_test_pattern(image, 16, 4, lfr::hal::PixelFormat::mono8);
  lfr::lf::Mesh mesh;
  mesh.positions = {{0.0f, 0.0f, 0.0f}, {0.1f, 0.0f, 0.0f}, {0.0f, 0.1f, 0.0f}};
  mesh.triangles = {{0, 1, 2}};
  mesh.triangle_materials = {0};
  mesh.materials.resize(1);
  if (index.value_or(0) != 42 || !mesh.is_consistent()) {
    std::puts("lfr consumer (sim, offline): misbehaves");
    return 1;
  }
  std::printf("lfr consumer (sim, offline) ok: pattern frame %llu, mesh radius %.3f\n",
              static_cast<unsigned long long>(*index), double(mesh.bounding_sphere().radius));
  return 0;
}
