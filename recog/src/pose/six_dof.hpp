#pragma once
// Six-parameter pose algebra shared by the solvers that move a pose by small steps (PnP's
// Levenberg-Marquardt, the depth alignment's Gauss-Newton): a rotation vector w applied in
// the camera frame and a translation step d, so a camera point X = R x + t moves by
// w x (R x) + d. In doubles: the normal equations of a few hundred points lose digits in
// floats.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

namespace lfr::recog::detail {

using Vector6 = std::array<double, 6>;
using Matrix6 = std::array<Vector6, 6>;

struct DoublePose {
  glm::dmat3 r{1.0};
  glm::dvec3 t{0.0};
};

// The normal equations J^T J, J^T r and the cost sum r^2 at one pose.
struct Normal {
  Matrix6 h{};
  Vector6 g{};
  double cost = 0.0;
  std::size_t used = 0;  // correspondences in front of the camera
};

inline glm::dmat3 skew(const glm::dvec3& w) noexcept {
  // glm is column-major: these are the columns of [w]x.
  return {glm::dvec3(0.0, w.z, -w.y), glm::dvec3(-w.z, 0.0, w.x), glm::dvec3(w.y, -w.x, 0.0)};
}

// Rodrigues' formula; its series near zero, where sin(a) / a loses precision.
inline glm::dmat3 exp_so3(const glm::dvec3& w) noexcept {
  const double a2 = glm::dot(w, w);
  const double a = std::sqrt(a2);
  const double s = a2 < 1e-8 ? 1.0 - a2 / 6.0 : std::sin(a) / a;
  const double c = a2 < 1e-8 ? 0.5 - a2 / 24.0 : (1.0 - std::cos(a)) / a2;
  const glm::dmat3 k = skew(w);
  return glm::dmat3(1.0) + s * k + c * (k * k);
}

inline void accumulate(Normal& n, const Vector6& j, double r) noexcept {
  for (std::size_t row = 0; row < 6; ++row) {
    for (std::size_t col = 0; col <= row; ++col) {
      n.h[row][col] += j[row] * j[col];
    }
    n.g[row] += j[row] * r;
  }
  n.cost += r * r;
}

// a x = b by LDL^T (a symmetric); false where a is not positive definite.
inline bool solve_ldlt(Matrix6 a, Vector6 b, Vector6& x) noexcept {
  for (std::size_t j = 0; j < 6; ++j) {
    for (std::size_t p = 0; p < j; ++p) {
      a[j][j] -= a[j][p] * a[j][p] * a[p][p];
    }
    if (!(a[j][j] > 0.0)) {
      return false;
    }
    for (std::size_t i = j + 1; i < 6; ++i) {
      for (std::size_t p = 0; p < j; ++p) {
        a[i][j] -= a[i][p] * a[j][p] * a[p][p];
      }
      a[i][j] /= a[j][j];
    }
  }
  for (std::size_t i = 0; i < 6; ++i) {
    for (std::size_t p = 0; p < i; ++p) {
      b[i] -= a[i][p] * b[p];
    }
  }
  for (std::size_t i = 6; i-- > 0;) {
    b[i] /= a[i][i];
    for (std::size_t p = i + 1; p < 6; ++p) {
      b[i] -= a[p][i] * b[p];
    }
  }
  x = b;
  return true;
}

inline DoublePose moved_by(const DoublePose& pose, const Vector6& step) noexcept {
  const glm::dmat3 r = exp_so3({step[0], step[1], step[2]});
  return {r * pose.r, pose.t + glm::dvec3(step[3], step[4], step[5])};
}

// a x = b (a symmetric positive semi-definite) in a's eigenbasis (cyclic Jacobi), leaving
// out the directions whose eigenvalue is below `keep` times the largest: what the data leave
// undetermined (a symmetric shape's turn about its axis) is not moved at all, instead of by
// whatever noise divided by next to nothing gives. False when a is all zero.
inline bool solve_determined(Matrix6 a, const Vector6& b, double keep, Vector6& x) noexcept {
  Matrix6 v{};
  for (std::size_t i = 0; i < 6; ++i) {
    v[i][i] = 1.0;
  }
  for (int sweep = 0; sweep < 12; ++sweep) {
    double off = 0.0;
    for (std::size_t p = 0; p < 6; ++p) {
      for (std::size_t q = p + 1; q < 6; ++q) {
        off += a[p][q] * a[p][q];
      }
    }
    if (off < 1e-30) {
      break;
    }
    for (std::size_t p = 0; p < 6; ++p) {
      for (std::size_t q = p + 1; q < 6; ++q) {
        if (std::fabs(a[p][q]) < 1e-300) {
          continue;
        }
        const double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
        const double t =
            (theta >= 0.0 ? 1.0 : -1.0) / (std::fabs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0);
        const double s = t * c;
        for (std::size_t k = 0; k < 6; ++k) {  // columns p and q
          const double akp = a[k][p];
          const double akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (std::size_t k = 0; k < 6; ++k) {  // rows p and q
          const double apk = a[p][k];
          const double aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (std::size_t k = 0; k < 6; ++k) {
          const double vkp = v[k][p];
          const double vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
      }
    }
  }
  double largest = 0.0;
  for (std::size_t i = 0; i < 6; ++i) {
    largest = std::max(largest, a[i][i]);
  }
  if (!(largest > 0.0)) {
    return false;
  }
  x = {};
  for (std::size_t i = 0; i < 6; ++i) {  // x = sum over kept i of v_i (v_i . b) / lambda_i
    if (!(a[i][i] > keep * largest)) {
      continue;
    }
    double vb = 0.0;
    for (std::size_t k = 0; k < 6; ++k) {
      vb += v[k][i] * b[k];
    }
    for (std::size_t k = 0; k < 6; ++k) {
      x[k] += v[k][i] * vb / a[i][i];
    }
  }
  return true;
}

// Mirrors the lower triangle that accumulate() fills into the upper.
inline void symmetrise(Matrix6& h) noexcept {
  for (std::size_t row = 0; row < 6; ++row) {
    for (std::size_t col = row + 1; col < 6; ++col) {
      h[row][col] = h[col][row];
    }
  }
}

}  // namespace lfr::recog::detail
