#pragma once
// The minimal solver under PnpRansac: the poses that put three model points on three
// viewing rays (Grunert 1841, as reviewed by Haralick et al. 1994). Private to recog.
//
// With depths s1, s2, s3 along unit bearings f1, f2, f3, the law of cosines on each pair
// gives three quadratics; substituting s2 = u s1, s3 = v s1 and eliminating u leaves a
// quartic in v. Each positive real root gives the depths, polished by Gauss-Newton on the
// three original equations, and the pose follows from aligning the model triangle with the
// camera-frame one. Doubles throughout: the quartic's coefficients lose digits fast.

#include <array>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

namespace lfr::recog::p3p {

struct Solution {
  glm::dmat3 rotation{1.0};
  glm::dvec3 translation{0.0};
};

// The real roots of c[0] + c[1] x + ... + c[4] x^4, ascending; returns how many (0 to 4).
// A leading coefficient that is negligible next to the others lowers the degree. Roots of
// even multiplicity (the polynomial touches zero without crossing) may be missed.
int real_roots(const std::array<double, 5>& c, std::array<double, 4>& roots) noexcept;

// Poses x_cam = R x_model + t with every model point in front of the camera on its bearing
// (unit vectors, camera frame); returns how many (0 to 4). 0 as well for a degenerate
// triangle (collinear or coincident points) or bearings in one plane through the centre.
int solve(const std::array<glm::dvec3, 3>& model, const std::array<glm::dvec3, 3>& bearings,
          std::array<Solution, 4>& out) noexcept;

}  // namespace lfr::recog::p3p
