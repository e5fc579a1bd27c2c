#pragma once
// Meshes with known answers for the light-field tests.

#include <glm/geometric.hpp>

#include "lfr/lf/icosphere.hpp"
#include "lfr/lf/mesh.hpp"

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

}  // namespace lfr::testing
