#include "pose_error.hpp"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>

#include "median.hpp"
#include "split_mix.hpp"

namespace lfr::tools {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;
constexpr double kAddThreshold = 0.1;  // of the diameter
constexpr double kMmPerM = 1000.0;
constexpr double kP95 = 0.95;
constexpr double kP99 = 0.99;

glm::dvec3 apply(const lf::Pose& pose, const glm::vec3& x) {
  return glm::dmat3(pose.rotation) * glm::dvec3(x) + glm::dvec3(pose.translation);
}

}  // namespace

double rotation_error_deg(const lf::Pose& a, const lf::Pose& b) {
  const glm::dmat3 d = glm::transpose(glm::dmat3(a.rotation)) * glm::dmat3(b.rotation);
  // atan2 of the sine and cosine is accurate at 0 and 180 degrees, where acos of the
  // trace alone loses half the digits. glm is column-major: d[c][r].
  const double c = (d[0][0] + d[1][1] + d[2][2] - 1.0) / 2.0;
  const glm::dvec3 axis(d[1][2] - d[2][1], d[2][0] - d[0][2], d[0][1] - d[1][0]);
  const double s = glm::length(axis) / 2.0;
  return std::atan2(s, c) * kDegPerRad;
}

double translation_error_m(const lf::Pose& a, const lf::Pose& b) {
  return glm::length(glm::dvec3(a.translation) - glm::dvec3(b.translation));
}

double add_error(const lf::Pose& estimate, const lf::Pose& truth,
                 std::span<const glm::vec3> model_points) {
  if (model_points.empty()) {
    return 0.0;
  }
  double sum = 0.0;
  for (const glm::vec3& x : model_points) {
    sum += glm::length(apply(estimate, x) - apply(truth, x));
  }
  return sum / static_cast<double>(model_points.size());
}

double adds_error(const lf::Pose& estimate, const lf::Pose& truth,
                  std::span<const glm::vec3> model_points) {
  if (model_points.empty()) {
    return 0.0;
  }
  const std::size_t stride = (model_points.size() + kAddsMaxPoints - 1) / kAddsMaxPoints;
  std::vector<glm::dvec3> moved_truth;
  std::vector<glm::dvec3> moved_estimate;
  for (std::size_t i = 0; i < model_points.size(); i += stride) {
    moved_truth.push_back(apply(truth, model_points[i]));
    moved_estimate.push_back(apply(estimate, model_points[i]));
  }
  double sum = 0.0;
  for (const glm::dvec3& e : moved_estimate) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const glm::dvec3& t : moved_truth) {
      const glm::dvec3 d = e - t;
      nearest = std::min(nearest, glm::dot(d, d));
    }
    sum += std::sqrt(nearest);
  }
  return sum / static_cast<double>(moved_estimate.size());
}

std::vector<glm::vec3> sample_model_points(const lf::Mesh& mesh, std::size_t n,
                                           std::uint64_t seed) {
  std::vector<double> cumulative;
  cumulative.reserve(mesh.triangles.size());
  double total = 0.0;
  for (const auto& t : mesh.triangles) {
    const glm::vec3& a = mesh.positions[t[0]];
    total += 0.5 * glm::length(
                       glm::dvec3(glm::cross(mesh.positions[t[1]] - a, mesh.positions[t[2]] - a)));
    cumulative.push_back(total);
  }
  std::vector<glm::vec3> points;
  if (!(total > 0.0)) {
    return points;
  }
  SplitMix s(seed);
  points.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), s.uniform() * total);
    const auto& t = mesh.triangles[static_cast<std::size_t>(std::min<std::ptrdiff_t>(
        it - cumulative.begin(), static_cast<std::ptrdiff_t>(cumulative.size()) - 1))];
    // sqrt of one uniform makes the barycentrics uniform over the triangle's area.
    const auto r1 = static_cast<float>(std::sqrt(s.uniform()));
    const auto r2 = static_cast<float>(s.uniform());
    const glm::vec3& a = mesh.positions[t[0]];
    const glm::vec3& b = mesh.positions[t[1]];
    const glm::vec3& c = mesh.positions[t[2]];
    points.push_back((1.0f - r1) * a + r1 * (1.0f - r2) * b + r1 * r2 * c);
  }
  return points;
}

double percentile(std::vector<double> values, double p) {
  if (values.empty()) {
    return 0.0;
  }
  const double rank = std::ceil(std::clamp(p, 0.0, 1.0) * static_cast<double>(values.size()));
  const auto i = static_cast<std::size_t>(std::max(rank, 1.0)) - 1;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(i), values.end());
  return values[i];
}

void PoseErrorSummary::add(bool class_ok, double add, double diameter, double rot_deg,
                           double trans_m, double ms) {
  class_ok_ += class_ok ? 1 : 0;
  add_ok_ += class_ok && add < kAddThreshold * diameter ? 1 : 0;
  rot_deg_.push_back(rot_deg);
  trans_m_.push_back(trans_m);
  ms_.push_back(ms);
}

PoseErrorStats PoseErrorSummary::stats() const {
  PoseErrorStats s;
  s.n = ms_.size();
  if (s.n == 0) {
    return s;
  }
  const auto n = static_cast<double>(s.n);
  s.class_accuracy = static_cast<double>(class_ok_) / n;
  s.add_01d = static_cast<double>(add_ok_) / n;
  s.rot_err_deg_median = median(rot_deg_);
  s.rot_err_deg_p95 = percentile(rot_deg_, kP95);
  s.trans_err_mm_median = median(trans_m_) * kMmPerM;
  s.ms_p50 = median(ms_);
  s.ms_p99 = percentile(ms_, kP99);
  return s;
}

nlohmann::ordered_json PoseErrorSummary::to_json() const {
  const PoseErrorStats s = stats();
  return {{"n", s.n},
          {"class_accuracy", s.class_accuracy},
          {"add_01d", s.add_01d},
          {"rot_err_deg_median", s.rot_err_deg_median},
          {"rot_err_deg_p95", s.rot_err_deg_p95},
          {"trans_err_mm_median", s.trans_err_mm_median},
          {"ms_p50", s.ms_p50},
          {"ms_p99", s.ms_p99}};
}

}  // namespace lfr::tools
