#include "pose/p3p.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace lfr::recog::p3p {

namespace {

// A leading coefficient this small next to the largest other one is taken as zero: its
// root lies beyond any depth ratio the solver can use.
constexpr double kNegligibleLeading = 1e-12;
constexpr int kMaxRootSteps = 100;
// Newton stops when a step moves the root by less than this, relative.
constexpr double kRootTolerance = 1e-15;
// A model triangle whose doubled area squared is below this fraction of its longest edge to
// the fourth is a line (or a point): its pose about that line is undetermined.
constexpr double kMinFlatness = 1e-8;
// Bearings this close to one plane through the centre see the triangle edge-on.
constexpr double kMinBearingVolume = 1e-10;
constexpr int kPolishSteps = 3;

double horner(const double* c, int degree, double x) noexcept {
  double r = c[degree];
  for (int i = degree - 1; i >= 0; --i) {
    r = r * x + c[i];
  }
  return r;
}

int effective_degree(const double* c, int degree) noexcept {
  while (degree > 0) {
    double largest = 0.0;
    for (int i = 0; i < degree; ++i) {
      largest = std::max(largest, std::abs(c[i]));
    }
    if (std::abs(c[degree]) > kNegligibleLeading * largest) {
      break;
    }
    --degree;
  }
  return degree;
}

// The root in [lo, hi] of c, whose signs at lo and hi differ: Newton, kept inside the
// bracket, falling back to bisection where it would leave it.
double bracketed_root(const double* c, const double* dc, int degree, double lo,
                      double hi) noexcept {
  const bool lo_negative = horner(c, degree, lo) < 0.0;
  double x = 0.5 * (lo + hi);
  for (int step = 0; step < kMaxRootSteps; ++step) {
    const double f = horner(c, degree, x);
    if (f == 0.0) {
      return x;
    }
    if ((f < 0.0) == lo_negative) {
      lo = x;
    } else {
      hi = x;
    }
    const double df = horner(dc, degree - 1, x);
    double next = df != 0.0 ? x - f / df : lo;
    if (!(next > lo && next < hi)) {
      next = 0.5 * (lo + hi);
    }
    if (std::abs(next - x) <= kRootTolerance * (1.0 + std::abs(x))) {
      return next;
    }
    x = next;
  }
  return x;
}

// The real roots of c (degree >= 1, non-zero leading coefficient), given the sorted real
// roots of its derivative: between two neighbouring critical points (and beyond the outer
// ones, up to Cauchy's bound on the roots) c is monotonic, so it has a root there exactly
// when its sign changes.
int isolate(const double* c, int degree, const double* critical, int critical_count,
            double* roots) noexcept {
  double dc[4] = {};
  for (int i = 1; i <= degree; ++i) {
    dc[i - 1] = i * c[i];
  }
  double bound = 0.0;
  for (int i = 0; i < degree; ++i) {
    bound = std::max(bound, std::abs(c[i] / c[degree]));
  }
  bound += 1.0;
  double points[5] = {};
  int point_count = 0;
  points[point_count++] = -bound;
  for (int i = 0; i < critical_count; ++i) {
    points[point_count++] = std::clamp(critical[i], -bound, bound);
  }
  points[point_count++] = bound;
  int count = 0;
  for (int i = 0; i + 1 < point_count; ++i) {
    const double flo = horner(c, degree, points[i]);
    const double fhi = horner(c, degree, points[i + 1]);
    if (flo == 0.0) {
      if (count == 0 || roots[count - 1] != points[i]) {
        roots[count++] = points[i];
      }
    } else if ((flo < 0.0) != (fhi < 0.0) && fhi != 0.0) {
      roots[count++] = bracketed_root(c, dc, degree, points[i], points[i + 1]);
    }
  }
  if (horner(c, degree, points[point_count - 1]) == 0.0) {
    roots[count++] = points[point_count - 1];
  }
  return count;
}

int quadratic_roots(const double* c, double* roots) noexcept {
  const double disc = c[1] * c[1] - 4.0 * c[2] * c[0];
  if (disc < 0.0) {
    return 0;
  }
  // The form that never subtracts nearly equal numbers.
  const double q = -0.5 * (c[1] + std::copysign(std::sqrt(disc), c[1]));
  if (q == 0.0) {
    roots[0] = 0.0;
    return 1;
  }
  roots[0] = q / c[2];
  roots[1] = c[0] / q;
  if (roots[0] > roots[1]) {
    std::swap(roots[0], roots[1]);
  }
  return 2;
}

int cubic_roots(const double* c, double* roots) noexcept {
  const double dc[3] = {c[1], 2.0 * c[2], 3.0 * c[3]};
  double critical[2] = {};
  const int critical_count = quadratic_roots(dc, critical);
  return isolate(c, 3, critical, critical_count, roots);
}

int quartic_roots(const double* c, double* roots) noexcept {
  const double dc[4] = {c[1], 2.0 * c[2], 3.0 * c[3], 4.0 * c[4]};
  double critical[3] = {};
  const int critical_count = cubic_roots(dc, critical);
  return isolate(c, 4, critical, critical_count, roots);
}

// out = a * b, coefficients lowest first.
template <std::size_t A, std::size_t B>
std::array<double, A + B - 1> multiply(const std::array<double, A>& a,
                                       const std::array<double, B>& b) noexcept {
  std::array<double, A + B - 1> out{};
  for (std::size_t i = 0; i < A; ++i) {
    for (std::size_t j = 0; j < B; ++j) {
      out[i + j] += a[i] * b[j];
    }
  }
  return out;
}

// The triangle's cosines and squared sides, as the three equations
//   s2^2 + s3^2 - 2 s2 s3 cos_a = a2,  s1^2 + s3^2 - 2 s1 s3 cos_b = b2,
//   s1^2 + s2^2 - 2 s1 s2 cos_g = c2.
struct Triangle {
  double a2, b2, c2;
  double cos_a, cos_b, cos_g;
};

// The quartic in v = s3 / s1. With A = a2 / b2, C = c2 / b2 and K(v) = 1 - 2 v cos_b + v^2
// (so that s1^2 K = b2), the first and third equations over the second read
//   u^2 - 2 u cos_g + 1 - C K = 0  and  u^2 - 2 u v cos_a + v^2 - A K = 0;
// their difference is linear in u: u = N(v) / D(v), with N = 1 - v^2 + (A - C) K and
// D = 2 (cos_g - v cos_a). Putting that back into the first, times D^2:
//   N^2 - 2 cos_g N D + (1 - C K) D^2 = 0.
std::array<double, 5> quartic(const Triangle& t) noexcept {
  const double a = t.a2 / t.b2;
  const double c = t.c2 / t.b2;
  const double amc = a - c;
  const std::array<double, 3> n{1.0 + amc, -2.0 * t.cos_b * amc, -1.0 + amc};
  const std::array<double, 2> d{2.0 * t.cos_g, -2.0 * t.cos_a};
  const std::array<double, 3> one_minus_ck{1.0 - c, 2.0 * c * t.cos_b, -c};
  const auto nn = multiply(n, n);
  const auto nd = multiply(n, d);
  const auto rest = multiply(one_minus_ck, multiply(d, d));
  std::array<double, 5> q{};
  for (std::size_t i = 0; i < 5; ++i) {
    q[i] = nn[i] + rest[i] - (i < 4 ? 2.0 * t.cos_g * nd[i] : 0.0);
  }
  return q;
}

// Gauss-Newton on the three equations: the quartic's root carries its rounding into the
// depths, and a few steps here take them back to full precision.
void polish(const Triangle& t, glm::dvec3& s) noexcept {
  const auto residual = [&t](const glm::dvec3& d) {
    return glm::dvec3(d.y * d.y + d.z * d.z - 2.0 * d.y * d.z * t.cos_a - t.a2,
                      d.x * d.x + d.z * d.z - 2.0 * d.x * d.z * t.cos_b - t.b2,
                      d.x * d.x + d.y * d.y - 2.0 * d.x * d.y * t.cos_g - t.c2);
  };
  glm::dvec3 r = residual(s);
  for (int step = 0; step < kPolishSteps; ++step) {
    // Rows of the Jacobian, stored as glm's columns and transposed.
    const glm::dmat3 jt(glm::dvec3(0.0, 2.0 * (s.y - s.z * t.cos_a), 2.0 * (s.z - s.y * t.cos_a)),
                        glm::dvec3(2.0 * (s.x - s.z * t.cos_b), 0.0, 2.0 * (s.z - s.x * t.cos_b)),
                        glm::dvec3(2.0 * (s.x - s.y * t.cos_g), 2.0 * (s.y - s.x * t.cos_g), 0.0));
    const glm::dmat3 j = glm::transpose(jt);
    const double det = glm::determinant(j);
    if (!(std::abs(det) > 0.0)) {
      return;
    }
    const glm::dvec3 next = s - glm::inverse(j) * r;
    const glm::dvec3 next_r = residual(next);
    if (!(glm::dot(next_r, next_r) < glm::dot(r, r))) {
      return;
    }
    s = next;
    r = next_r;
  }
}

// An orthonormal frame of a triangle: first edge, in-plane normal to it, plane normal.
glm::dmat3 frame(const glm::dvec3& p1, const glm::dvec3& p2, const glm::dvec3& p3) noexcept {
  const glm::dvec3 e1 = glm::normalize(p2 - p1);
  const glm::dvec3 n = glm::normalize(glm::cross(p2 - p1, p3 - p1));
  return {e1, glm::cross(n, e1), n};
}

// The rigid motion taking the model triangle onto the camera-frame one.
Solution align(const std::array<glm::dvec3, 3>& model,
               const std::array<glm::dvec3, 3>& camera) noexcept {
  Solution s;
  s.rotation =
      frame(camera[0], camera[1], camera[2]) * glm::transpose(frame(model[0], model[1], model[2]));
  const glm::dvec3 model_centre = (model[0] + model[1] + model[2]) / 3.0;
  const glm::dvec3 camera_centre = (camera[0] + camera[1] + camera[2]) / 3.0;
  s.translation = camera_centre - s.rotation * model_centre;
  return s;
}

double squared_distance(const glm::dvec3& a, const glm::dvec3& b) noexcept {
  return glm::dot(a - b, a - b);
}

bool degenerate(const std::array<glm::dvec3, 3>& model,
                const std::array<glm::dvec3, 3>& bearings) noexcept {
  const glm::dvec3 n = glm::cross(model[1] - model[0], model[2] - model[0]);
  const double longest =
      std::max({squared_distance(model[1], model[2]), squared_distance(model[0], model[2]),
                squared_distance(model[0], model[1])});
  const double volume = glm::dot(bearings[0], glm::cross(bearings[1], bearings[2]));
  return !(glm::dot(n, n) > kMinFlatness * longest * longest) ||
         !(std::abs(volume) > kMinBearingVolume);
}

}  // namespace

int real_roots(const std::array<double, 5>& c, std::array<double, 4>& roots) noexcept {
  switch (effective_degree(c.data(), 4)) {
    case 4:
      return quartic_roots(c.data(), roots.data());
    case 3:
      return cubic_roots(c.data(), roots.data());
    case 2:
      return quadratic_roots(c.data(), roots.data());
    case 1:
      roots[0] = -c[0] / c[1];
      return 1;
    default:
      return 0;
  }
}

int solve(const std::array<glm::dvec3, 3>& model, const std::array<glm::dvec3, 3>& bearings,
          std::array<Solution, 4>& out) noexcept {
  if (degenerate(model, bearings)) {
    return 0;
  }
  const Triangle t{squared_distance(model[1], model[2]), squared_distance(model[0], model[2]),
                   squared_distance(model[0], model[1]), glm::dot(bearings[1], bearings[2]),
                   glm::dot(bearings[0], bearings[2]),   glm::dot(bearings[0], bearings[1])};
  std::array<double, 4> roots{};
  const int root_count = real_roots(quartic(t), roots);
  const double a = t.a2 / t.b2;
  const double c = t.c2 / t.b2;
  int count = 0;
  for (int i = 0; i < root_count; ++i) {
    const double v = roots[static_cast<std::size_t>(i)];
    const double d = 2.0 * (t.cos_g - v * t.cos_a);
    const double k = 1.0 - 2.0 * v * t.cos_b + v * v;
    const double n = 1.0 - v * v + (a - c) * k;
    // v <= 0 or u <= 0: a point behind the camera. D = 0: u is not determined by v.
    if (!(v > 0.0) || !(k > 0.0) || !(std::abs(d) > 1e-12 * (1.0 + std::abs(n)))) {
      continue;
    }
    const double u = n / d;
    if (!(u > 0.0)) {
      continue;
    }
    const double s1 = std::sqrt(t.b2 / k);
    glm::dvec3 s(s1, u * s1, v * s1);
    polish(t, s);
    if (!(s.x > 0.0 && s.y > 0.0 && s.z > 0.0)) {
      continue;
    }
    out[static_cast<std::size_t>(count++)] =
        align(model, {s.x * bearings[0], s.y * bearings[1], s.z * bearings[2]});
  }
  return count;
}

}  // namespace lfr::recog::p3p
