#include "lfr/recog/sift/sift.hpp"

#include <algorithm>
#include <cmath>

#include "sift/float_vector.hpp"
#include "sift/sift_internal.hpp"

// Scale-space extrema: the 26-neighbour test over DoG rows and Lowe's sub-pixel,
// sub-scale refinement with contrast and edge rejection.

namespace lfr::recog {
namespace detail {

// The vector path takes the 3 x 3 maximum and minimum of each plane separably (columns of
// three rows first, then three neighbouring columns); including the centre changes
// nothing, since a sample is never above itself.
void extrema_row(const float* d, std::ptrdiff_t w, std::ptrdiff_t plane, int x0, int x1,
                 float threshold, bool simd, float* rows, std::uint8_t* out) noexcept {
  int x = x0;
  if (simd) {
    using detail::f32x4;
    using detail::load4;
    const std::ptrdiff_t n = x1 - x0 + 2;  // columns x0 - 1 .. x1
    float* col_hi = rows;
    float* col_lo = rows + 3 * n;
    for (int p = 0; p < 3; ++p) {
      const float* mid = d + (p - 1) * plane + (x0 - 1);
      float* hi = col_hi + p * n;
      float* lo = col_lo + p * n;
      std::ptrdiff_t i = 0;
      for (; i + detail::kLanes <= n; i += detail::kLanes) {
        const f32x4 a = load4(mid + i - w);
        const f32x4 b = load4(mid + i);
        const f32x4 c = load4(mid + i + w);
        f32x4 m = a > b ? a : b;
        detail::store4(hi + i, m > c ? m : c);
        m = a < b ? a : b;
        detail::store4(lo + i, m < c ? m : c);
      }
      for (; i < n; ++i) {
        hi[i] = std::max({mid[i - w], mid[i], mid[i + w]});
        lo[i] = std::min({mid[i - w], mid[i], mid[i + w]});
      }
    }
    const f32x4 thr = detail::splat4(threshold);
    for (; x + detail::kLanes <= x1; x += detail::kLanes) {
      const f32x4 v = load4(d + x);
      const int c = x - x0 + 1;  // column of x in the column buffers
      f32x4 hi = load4(col_hi + c);
      f32x4 lo = load4(col_lo + c);
      for (int p = 0; p < 3; ++p) {
        for (int dc = -1; dc <= 1; ++dc) {
          const f32x4 h = load4(col_hi + p * n + c + dc);
          const f32x4 l = load4(col_lo + p * n + c + dc);
          hi = h > hi ? h : hi;
          lo = l < lo ? l : lo;
        }
      }
      const auto keep = ((v > thr) & (v >= hi)) | ((v < -thr) & (v <= lo));
      for (int k = 0; k < detail::kLanes; ++k) {
        out[x + k] = keep[k] != 0 ? 1 : 0;
      }
    }
  }
  for (; x < x1; ++x) {
    const float v = d[x];
    bool keep = v > threshold || v < -threshold;
    for (std::ptrdiff_t p = -plane; p <= plane && keep; p += plane) {
      for (std::ptrdiff_t r = -w; r <= w && keep; r += w) {
        for (std::ptrdiff_t c = -1; c <= 1; ++c) {
          if (p == 0 && r == 0 && c == 0) {
            continue;
          }
          const float n = d[x + p + r + c];
          if ((v > 0.0f && n > v) || (v < 0.0f && n < v)) {
            keep = false;
            break;
          }
        }
      }
    }
    out[x] = keep ? 1 : 0;
  }
}

bool solve3(const float h[3][3], const float b[3], float x[3]) noexcept {
  const double a00 = h[0][0], a01 = h[0][1], a02 = h[0][2];
  const double a10 = h[1][0], a11 = h[1][1], a12 = h[1][2];
  const double a20 = h[2][0], a21 = h[2][1], a22 = h[2][2];
  const double c00 = a11 * a22 - a12 * a21;
  const double c01 = a12 * a20 - a10 * a22;
  const double c02 = a10 * a21 - a11 * a20;
  const double det = a00 * c00 + a01 * c01 + a02 * c02;
  if (std::fabs(det) < 1e-30) {
    return false;
  }
  const double inv[3][3] = {{c00, a02 * a21 - a01 * a22, a01 * a12 - a02 * a11},
                            {c01, a00 * a22 - a02 * a20, a02 * a10 - a00 * a12},
                            {c02, a01 * a20 - a00 * a21, a00 * a11 - a01 * a10}};
  for (int i = 0; i < 3; ++i) {
    x[i] = static_cast<float>((inv[i][0] * b[0] + inv[i][1] * b[1] + inv[i][2] * b[2]) / det);
  }
  return true;
}

}  // namespace detail

using namespace detail;  // NOLINT(google-build-using-namespace): this room's own constants

void Sift::find_candidates(GreyView<std::uint8_t> mask) noexcept {
  for (Lane& lane : lanes_) {
    lane.count = 0;
    lane.passed = 0;
    lane.truncated = false;
  }
  // Tasks: bands of rows of each DoG layer of each octave, in scan order.
  const int s = options_.levels_per_octave;
  const std::size_t lanes = lanes_.size();
  int bands[32] = {};
  int band_rows[32] = {};
  std::size_t tasks = 0;
  for (int o = 0; o < octave_count_; ++o) {
    const int rows = static_cast<int>(octaves_[static_cast<std::size_t>(o)].height) - 2 * kBorder;
    const std::size_t pixels = std::size_t{octaves_[static_cast<std::size_t>(o)].width} *
                               octaves_[static_cast<std::size_t>(o)].height;
    band_rows[o] = lanes == 1 || pixels < kMinParallelPixels
                       ? std::max(rows, 1)
                       : std::max(8, (rows + 4 * int(lanes) - 1) / (4 * int(lanes)));
    bands[o] = rows <= 0 ? 0 : (rows + band_rows[o] - 1) / band_rows[o];
    tasks += static_cast<std::size_t>(bands[o] * s);
  }
  auto task = [&](std::size_t index, std::size_t lane) {
    int i = static_cast<int>(index);
    int o = 0;
    while (i >= bands[o] * s) {
      i -= bands[o] * s;
      ++o;
    }
    const int layer = 1 + i / bands[o];
    const int y0 = kBorder + (i % bands[o]) * band_rows[o];
    const int h = static_cast<int>(octaves_[static_cast<std::size_t>(o)].height);
    scan(o, layer, y0, std::min(y0 + band_rows[o], h - kBorder), mask, lanes_[lane]);
  };
  parallel(tasks, task);
}

void Sift::scan(int o, int layer, int y0, int y1, GreyView<std::uint8_t> mask,
                Lane& lane) noexcept {
  const int s = options_.levels_per_octave;
  const float prefilter = 0.5f * options_.contrast_threshold / static_cast<float>(s);
  const float r = options_.edge_threshold;
  const float edge_limit = (r + 1.0f) * (r + 1.0f) / r;
  const Octave& oct = octaves_[static_cast<std::size_t>(o)];
  const int w = static_cast<int>(oct.width);
  const int h = static_cast<int>(oct.height);
  const auto plane = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  const float to_input = std::ldexp(1.0f, o + first_octave_);
  // A bilinear doubling puts upsampled pixel c at input c / 2 - 1/4; every octave above
  // inherits the shift.
  const float shift = first_octave_ < 0 && options_.doubling == Doubling::bilinear ? -0.25f : 0.0f;
  const float* d = oct.dog + static_cast<std::size_t>(layer) * plane;
  for (int y = y0; y < y1; ++y) {
    const float* row = d + static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
    extrema_row(row, w, static_cast<std::ptrdiff_t>(plane), kBorder, w - kBorder, prefilter,
                options_.simd, lane.line.data(), lane.flags.data());
    for (int x = kBorder; x < w - kBorder; ++x) {
      if (lane.flags[static_cast<std::size_t>(x)] == 0) {
        continue;
      }
      // Sub-pixel, sub-scale refinement: Newton steps on the DoG's quadratic model,
      // moving to the neighbouring sample while the offset exceeds half a sample.
      int cx = x;
      int cy = y;
      int cl = layer;
      float off[3] = {};
      float grad[3] = {};
      float hess[3][3] = {};
      bool converged = false;
      for (int step = 0; step < kMaxRefineSteps; ++step) {
        const float* c = oct.dog + static_cast<std::size_t>(cl) * plane +
                         static_cast<std::size_t>(cy) * static_cast<std::size_t>(w) +
                         static_cast<std::size_t>(cx);
        const auto sw = static_cast<std::ptrdiff_t>(w);
        const auto sp = static_cast<std::ptrdiff_t>(plane);
        grad[0] = 0.5f * (c[1] - c[-1]);
        grad[1] = 0.5f * (c[sw] - c[-sw]);
        grad[2] = 0.5f * (c[sp] - c[-sp]);
        const float v2 = 2.0f * c[0];
        hess[0][0] = c[1] + c[-1] - v2;
        hess[1][1] = c[sw] + c[-sw] - v2;
        hess[2][2] = c[sp] + c[-sp] - v2;
        hess[0][1] = hess[1][0] = 0.25f * (c[sw + 1] - c[sw - 1] - c[-sw + 1] + c[-sw - 1]);
        hess[0][2] = hess[2][0] = 0.25f * (c[sp + 1] - c[sp - 1] - c[-sp + 1] + c[-sp - 1]);
        hess[1][2] = hess[2][1] = 0.25f * (c[sp + sw] - c[sp - sw] - c[-sp + sw] + c[-sp - sw]);
        float x3[3];
        if (!solve3(hess, grad, x3)) {
          break;
        }
        off[0] = -x3[0];
        off[1] = -x3[1];
        off[2] = -x3[2];
        if (std::fabs(off[0]) < 0.5f && std::fabs(off[1]) < 0.5f && std::fabs(off[2]) < 0.5f) {
          converged = true;
          break;
        }
        if (std::fabs(off[0]) > 1e4f || std::fabs(off[1]) > 1e4f || std::fabs(off[2]) > 1e4f) {
          break;
        }
        cx += static_cast<int>(std::lround(off[0]));
        cy += static_cast<int>(std::lround(off[1]));
        cl += static_cast<int>(std::lround(off[2]));
        if (cl < 1 || cl > s || cx < kBorder || cx >= w - kBorder || cy < kBorder ||
            cy >= h - kBorder) {
          break;
        }
      }
      if (!converged) {
        continue;
      }
      const float* c = oct.dog + static_cast<std::size_t>(cl) * plane +
                       static_cast<std::size_t>(cy) * static_cast<std::size_t>(w) +
                       static_cast<std::size_t>(cx);
      const float contrast = c[0] + 0.5f * (grad[0] * off[0] + grad[1] * off[1] + grad[2] * off[2]);
      if (std::fabs(contrast) * static_cast<float>(s) < options_.contrast_threshold) {
        continue;
      }
      const float trace = hess[0][0] + hess[1][1];
      const float det = hess[0][0] * hess[1][1] - hess[0][1] * hess[0][1];
      if (det <= 0.0f || trace * trace >= edge_limit * det) {
        continue;
      }
      Candidate cand;
      cand.octave = o;
      cand.ox = static_cast<float>(cx) + off[0];
      cand.oy = static_cast<float>(cy) + off[1];
      cand.octave_sigma =
          options_.sigma * std::exp2((static_cast<float>(cl) + off[2]) / static_cast<float>(s));
      cand.kp.x = cand.ox * to_input + shift;
      cand.kp.y = cand.oy * to_input + shift;
      cand.kp.sigma = cand.octave_sigma * to_input;
      cand.kp.response = std::fabs(contrast);
      cand.kp.octave = static_cast<std::int16_t>(o + first_octave_);
      cand.kp.level = static_cast<std::int16_t>(cl);
      if (mask.data != nullptr) {
        const long mx = std::lround(cand.kp.x);
        const long my = std::lround(cand.kp.y);
        if (mx < 0 || my < 0 || mx >= long(width_) || my >= long(height_) ||
            mask.data[std::size_t(my) * mask.stride + std::size_t(mx)] == 0) {
          continue;
        }
      }
      add_orientations(cand, cx, cy, lane);
    }
  }
}

}  // namespace lfr::recog
