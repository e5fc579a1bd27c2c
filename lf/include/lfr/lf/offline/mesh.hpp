#pragma once
// A textured triangle mesh in metres: what light fields are acquired from and what the
// ground-truth renderer draws. Plain data; loading from files (assimp) lives in the tools.
//
// Appearance is unlit albedo: a texel of the material's texture where the mesh has UVs and
// the material a texture, else the per-vertex colour, else the material's diffuse colour.
// Unlit keeps the light field view-independent, which is what its interpolation assumes.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace lfr::lf {

struct Texture {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::vector<std::uint8_t> rgb;  // row 0 at v = 0 (UVs are flipped to image order at load)

  // Bilinear, wrapping (UVs outside [0, 1] repeat); colour in [0, 1].
  [[nodiscard]] glm::vec3 sample(const glm::vec2& uv) const noexcept;
};

struct MeshMaterial {
  glm::vec3 diffuse{0.8f};
  int texture = -1;  // index into Mesh::textures, or -1
};

struct BoundingSphere {
  glm::vec3 centre{};
  float radius = 0.0f;
};

struct Mesh {
  std::vector<glm::vec3> positions;  // metres
  std::vector<glm::vec2> uvs;        // empty, or one per position
  std::vector<glm::vec3> colours;    // empty, or one per position, [0, 1]
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::uint32_t> triangle_materials;  // one per triangle
  std::vector<MeshMaterial> materials;            // at least one
  std::vector<Texture> textures;

  // Colour of the surface at barycentric (b1, b2) of triangle t (weight of corner 0 is
  // 1 - b1 - b2).
  [[nodiscard]] glm::vec3 surface_colour(std::uint32_t t, float b1, float b2) const noexcept;
  // A tight sphere around every vertex (Ritter's method, then grown to cover all).
  [[nodiscard]] BoundingSphere bounding_sphere() const noexcept;
  // Indices, materials and attribute counts are consistent (loaders check this).
  [[nodiscard]] bool is_consistent() const noexcept;
};

}  // namespace lfr::lf
