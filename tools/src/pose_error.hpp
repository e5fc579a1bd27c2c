#pragma once
// How far an estimated pose is from the truth, for lfr eval pose: rotation and translation
// errors, ADD and ADD-S (Hinterstoisser et al., ACCV 2012) over points sampled on the
// model's surface, and the summary a run of scenes reports.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>
#include <nlohmann/json_fwd.hpp>

#include "lfr/lf/geometry/view.hpp"
#include "lfr/lf/offline/mesh.hpp"

namespace lfr::tools {

// The angle of R_a^T R_b in degrees, 0 .. 180.
[[nodiscard]] double rotation_error_deg(const lf::Pose& a, const lf::Pose& b);
// |t_a - t_b| in metres.
[[nodiscard]] double translation_error_m(const lf::Pose& a, const lf::Pose& b);
// ADD: the mean distance between each model point moved by the estimate and by the truth
// (metres; 0 for no points).
[[nodiscard]] double add_error(const lf::Pose& estimate, const lf::Pose& truth,
                               std::span<const glm::vec3> model_points);
// ADD-S, for symmetric objects: the mean over the points moved by the estimate of the
// distance to the nearest point moved by the truth. An exact search (quadratic: it is
// offline) over at most kAddsMaxPoints of the points, evenly strided.
inline constexpr std::size_t kAddsMaxPoints = 2000;
[[nodiscard]] double adds_error(const lf::Pose& estimate, const lf::Pose& truth,
                                std::span<const glm::vec3> model_points);
// n points on the mesh's surface, uniform by area (deterministic for a seed); none for a
// mesh without area.
[[nodiscard]] std::vector<glm::vec3> sample_model_points(const lf::Mesh& mesh, std::size_t n,
                                                         std::uint64_t seed);

struct PoseErrorStats {
  std::size_t n = 0;
  double class_accuracy = 0.0;  // fraction of scenes with the right object
  double add_01d = 0.0;         // fraction with the right object and ADD < 0.1 x its diameter
  double rot_err_deg_median = 0.0;
  double rot_err_deg_p95 = 0.0;
  double trans_err_mm_median = 0.0;
  double ms_p50 = 0.0;
  double ms_p99 = 0.0;
};

// Scenes one by one. Rotation and translation errors are over every scene added (the
// caller decides what a scene without an answer enters as, e.g. 180 degrees); medians are
// the upper median of an even count (median.hpp), percentiles by nearest rank.
class PoseErrorSummary {
 public:
  void add(bool class_ok, double add, double diameter, double rot_deg, double trans_m, double ms);
  [[nodiscard]] PoseErrorStats stats() const;
  // The stats under their field names, in that order.
  [[nodiscard]] nlohmann::ordered_json to_json() const;

 private:
  std::size_t class_ok_ = 0;
  std::size_t add_ok_ = 0;
  std::vector<double> rot_deg_;
  std::vector<double> trans_m_;
  std::vector<double> ms_;
};

// The p-th fraction (0 .. 1) of `values` by nearest rank (the smallest value with at least
// p of them at or below it); 0 for none.
[[nodiscard]] double percentile(std::vector<double> values, double p);

}  // namespace lfr::tools
