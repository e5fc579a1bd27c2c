#include "eval_objects.hpp"

#include <algorithm>
#include <cstdlib>

#include "mesh_loader.hpp"
#include "model_cache.hpp"
#include "pose_error.hpp"

namespace lfr::tools {

expected<EvalObjects, std::string> load_eval_objects(const std::vector<std::string>& models,
                                                     std::uint32_t cameras,
                                                     std::uint32_t resolution,
                                                     const std::vector<std::string>& symmetric,
                                                     const std::string& cache) {
  auto found = find_models(models);
  if (!found) {
    return unexpected(found.error());
  }
  EvalObjects out;
  for (const std::string& m : *found) {
    auto lf = cached_light_field(m, cameras, resolution, cache);
    if (!lf) {
      return unexpected(lf.error());
    }
    out.light_fields.push_back(*lf);
    auto mesh = load_mesh(m, 1.0f);
    if (!mesh) {
      return unexpected(m + ": " + mesh.error());
    }
    const std::string name = model_name(m);
    out.points.push_back(sample_model_points(*mesh, 1000, 7));
    out.symmetric.push_back(std::find(symmetric.begin(), symmetric.end(), name) != symmetric.end());
    out.names.push_back(name);
    const lf::BoundingSphere sphere = mesh->bounding_sphere();
    out.objects.push_back({std::move(*mesh), name, sphere});
  }
  return out;
}

double pose_error(const lf::Pose& estimate, const lf::Pose& truth,
                  std::span<const glm::vec3> points, bool symmetric) {
  return symmetric ? adds_error(estimate, truth, points) : add_error(estimate, truth, points);
}

std::string default_cache() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0') {
    return std::string(xdg) + "/lfr";
  }
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
    return std::string(home) + "/.cache/lfr";
  }
  return ".lfr-cache";
}

}  // namespace lfr::tools
