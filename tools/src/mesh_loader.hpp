#pragma once
// Loads a mesh with its materials for the offline tools: OBJ + MTL + textures and PLY with
// vertex colours, through assimp; textures through OpenCV. Positions are scaled to metres.

#include <string>

#include "lfr/lf/offline/mesh.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr::tools {

// `scale`: metres per model unit. Errors are messages for people.
[[nodiscard]] expected<lf::Mesh, std::string> load_mesh(const std::string& path, float scale);

}  // namespace lfr::tools
