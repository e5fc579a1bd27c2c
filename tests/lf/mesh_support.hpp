#pragma once
// Meshes with known answers for the light-field tests.

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>

#include "lfr/lf/geometry/icosphere.hpp"
#include "lfr/lf/geometry/view.hpp"
#include "lfr/lf/offline/acquisition.hpp"
#include "lfr/lf/offline/codec_encoder.hpp"
#include "lfr/lf/offline/mesh.hpp"
#include "lfr/lf/render/view_image.hpp"
#include "lfr/lf/storage/light_field_file.hpp"

namespace lfr::testing {

// A tessellated sphere (icosphere of `level`) of `radius` around `centre`; each vertex
// coloured by its direction, so colours vary smoothly and are known everywhere.
inline lf::Mesh sphere_mesh(const glm::vec3& centre, float radius, int level = 4) {
  const auto ico = lf::Icosphere::create(level).value();
  lf::Mesh m;
  for (const glm::vec3& v : ico.vertices()) {
    m.positions.push_back(centre + radius * v);
    m.colours.push_back(v * 0.5f + 0.5f);
  }
  for (const auto& t : ico.triangles()) {
    m.triangles.push_back(t.v);
    m.triangle_materials.push_back(0);
  }
  m.materials.push_back({});
  return m;
}

// Appends `b` to `a` (one mesh of several parts, e.g. objects that occlude each other).
inline void append_mesh(lf::Mesh& a, const lf::Mesh& b) {
  const auto base = static_cast<std::uint32_t>(a.positions.size());
  a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
  a.colours.insert(a.colours.end(), b.colours.begin(), b.colours.end());
  for (std::size_t i = 0; i < b.triangles.size(); ++i) {
    const auto& t = b.triangles[i];
    a.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
    a.triangle_materials.push_back(b.triangle_materials[i]);
  }
}

// A mesh's light field as the bytes of a .lf file and the file parsed in place (held by
// pointer, so the parsed view never outlives or loses its bytes).
struct AcquiredLightField {
  std::string bytes;
  std::optional<lf::LightFieldFile> parsed;
  [[nodiscard]] const lf::LightFieldFile& file() const { return *parsed; }
};

// Acquired raw, then stored in `codec`.
inline std::unique_ptr<AcquiredLightField> acquire_file(const lf::Mesh& mesh, int level,
                                                        std::uint32_t resolution,
                                                        lf::Codec codec = lf::Codec::raw) {
  lf::AcquisitionOptions o;
  o.level = level;
  o.resolution = resolution;
  auto lf = lf::acquire(mesh, o).value();
  const auto maps =
      lf::encode_maps(codec, lf.info.resolution, lf.info.cameras, lf.colour, lf.depth, 1).value();
  lf.info.codec = codec;
  auto out = std::make_unique<AcquiredLightField>();
  out->bytes = lf::serialise_light_field(lf.info, maps.colour, maps.depth).value();
  out->parsed = lf::LightFieldFile::parse(
                    std::as_bytes(std::span<const char>(out->bytes.data(), out->bytes.size())))
                    .value();
  return out;
}

// A mesh and its light field, acquired once per test program and shared read-only.
struct MeshLightField {
  lf::Mesh mesh;
  std::unique_ptr<AcquiredLightField> acquired;
  const lf::LightFieldFile& file;
  MeshLightField(lf::Mesh m, int level, std::uint32_t resolution)
      : mesh(std::move(m)),
        acquired(acquire_file(mesh, level, resolution)),
        file(acquired->file()) {}
};

// Colour, depth and mask of one rendered view.
using Image = lf::ViewImage;

}  // namespace lfr::testing
