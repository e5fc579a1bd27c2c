#pragma once
// What the commands that evaluate on meshes (lfr eval pose, lfr hil) load per object: its
// light field (cached), its mesh, points sampled on its surface for ADD, whether it is
// symmetric (ADD-S), and its name, in class order; and the pose error they score by.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "lfr/lf/geometry/view.hpp"
#include "lfr/platform/expected.hpp"
#include "pose_scene.hpp"

namespace lfr::tools {

struct EvalObjects {
  std::vector<std::string> light_fields;
  std::vector<SceneObject> objects;
  std::vector<std::vector<glm::vec3>> points;
  std::vector<bool> symmetric;
  std::vector<std::string> names;
};

// `models` as find_models() takes them; `symmetric` names the objects scored by ADD-S.
expected<EvalObjects, std::string> load_eval_objects(const std::vector<std::string>& models,
                                                     std::uint32_t cameras,
                                                     std::uint32_t resolution,
                                                     const std::vector<std::string>& symmetric,
                                                     const std::string& cache);

// ADD, or ADD-S for a symmetric object (metres).
[[nodiscard]] double pose_error(const lf::Pose& estimate, const lf::Pose& truth,
                                std::span<const glm::vec3> points, bool symmetric);

// Where light fields and databases are cached: $XDG_CACHE_HOME/lfr, ~/.cache/lfr, or
// .lfr-cache.
[[nodiscard]] std::string default_cache();

}  // namespace lfr::tools
