#include "lfr/recog/sift/sift.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sift/float_vector.hpp"
#include "sift/sift_internal.hpp"

// Orientation assignment and the 4 x 4 x 8 descriptor.

namespace lfr::recog {
namespace detail {

void gradients(const float* row, std::ptrdiff_t w, int x0, int n, float* mag, float* ang,
               bool simd) noexcept {
  int i = 0;
  if (simd) {
    for (; i + detail::kLanes <= n; i += detail::kLanes) {
      const float* p = row + x0 + i;
      const detail::f32x4 dx = detail::load4(p + 1) - detail::load4(p - 1);
      const detail::f32x4 dy = detail::load4(p + w) - detail::load4(p - w);
      detail::store4(mag + i, detail::sqrt4(dx * dx + dy * dy));
      detail::store4(ang + i, detail::atan2_4(dy, dx));
    }
  }
  for (; i < n; ++i) {
    const float* p = row + x0 + i;
    const float dx = p[1] - p[-1];
    const float dy = p[w] - p[-w];
    mag[i] = std::sqrt(dx * dx + dy * dy);
    ang[i] = detail::fast_atan2(dy, dx);
  }
}

}  // namespace detail

using namespace detail;  // NOLINT(google-build-using-namespace): this room's own constants

namespace {

// The descriptor histogram has a margin of one bin around the grid and two extra orientation
// bins, so that trilinear spreading never needs a bounds check: kCell floats per cell, kRow
// per row of cells.
constexpr std::ptrdiff_t kCell = kDescriptorBins + 2;
constexpr std::ptrdiff_t kRow = (kDescriptorWidth + 2) * kCell;

// One sample's eight trilinear shares, c[rc * 2 + o] for the cells (r0 + r, c0 + c) and the
// orientation bins o0 + o, into the histogram at its cell (r0, c0, o0).
inline void scatter(float* cell, const float (&c)[8]) noexcept {
  cell[0] += c[0];
  cell[1] += c[1];
  cell[kCell] += c[2];
  cell[kCell + 1] += c[3];
  cell[kRow] += c[4];
  cell[kRow + 1] += c[5];
  cell[kRow + kCell] += c[6];
  cell[kRow + kCell + 1] += c[7];
}

// A sample's weight split over the two rows, two columns and two orientation bins around
// it by its fractions rf, cf and of (the order scatter() takes); T is float or f32x4, so
// that the vector path and its scalar twin share one formula.
template <typename T>
inline void trilinear_shares(T weighted, T rf, T cf, T of, T (&out)[8]) noexcept {
  const T r1 = weighted * rf;
  const T r0 = weighted - r1;
  const T rc11 = r1 * cf;
  const T rc10 = r1 - rc11;
  const T rc01 = r0 * cf;
  const T rc00 = r0 - rc01;
  const T corners[4] = {rc00, rc01, rc10, rc11};
  for (int i = 0; i < 4; ++i) {
    out[2 * i + 1] = corners[i] * of;
    out[2 * i] = corners[i] - out[2 * i + 1];
  }
}

}  // namespace

void Sift::add_orientations(const Candidate& cand, int cx, int cy, Lane& lane) noexcept {
  const Octave& oct = octaves_[static_cast<std::size_t>(cand.octave)];
  const int w = static_cast<int>(oct.width);
  const int h = static_cast<int>(oct.height);
  const float* img = oct.gauss + static_cast<std::size_t>(cand.kp.level) * oct.width * oct.height;
  const float sigma = kOrientationSigma * cand.octave_sigma;
  const int radius =
      std::min(static_cast<int>(std::lround(kOrientationRadius * cand.octave_sigma)), kMaxRadius);
  // The Gaussian weight is separable: one table for both axes.
  float weight[2 * kMaxRadius + 1];
  for (int i = -radius; i <= radius; ++i) {
    weight[i + radius] = std::exp(-0.5f * static_cast<float>(i * i) / (sigma * sigma));
  }
  float hist[kOrientationBins + 4] = {};
  float* bins = hist + 2;
  float* mag = lane.gradient.data();
  float* ang = mag + kWindowRow;
  const int x0 = std::max(cx - radius, 1);
  const int x1 = std::min(cx + radius, w - 2);
  const int y0 = std::max(cy - radius, 1);
  const int y1 = std::min(cy + radius, h - 2);
  constexpr float to_bins = kOrientationBins / kTwoPi;
  for (int y = y0; y <= y1; ++y) {
    const float* row = img + static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
    gradients(row, w, x0, x1 - x0 + 1, mag, ang, options_.simd);
    const float wy = weight[y - cy + radius];
    const float* wx = weight + (x0 - cx + radius);
    for (int j = 0; j <= x1 - x0; ++j) {
      // Nearest bin: the angle is >= 0, so truncating angle + 0.5 rounds.
      // NOLINTNEXTLINE(bugprone-incorrect-roundings): the angle is >= 0
      int bin = static_cast<int>(ang[j] * to_bins + 0.5f);
      bin = bin >= kOrientationBins ? bin - kOrientationBins : bin;
      bins[bin] += wy * wx[j] * mag[j];
    }
  }
  // Circular smoothing with [1 4 6 4 1] / 16, as OpenCV (Lowe smooths six times by 3 taps).
  hist[0] = bins[kOrientationBins - 2];
  hist[1] = bins[kOrientationBins - 1];
  bins[kOrientationBins] = bins[0];
  bins[kOrientationBins + 1] = bins[1];
  float smooth[kOrientationBins];
  float peak = 0.0f;
  for (int i = 0; i < kOrientationBins; ++i) {
    smooth[i] = (bins[i - 2] + bins[i + 2]) * (1.0f / 16) +
                (bins[i - 1] + bins[i + 1]) * (4.0f / 16) + bins[i] * (6.0f / 16);
    peak = std::max(peak, smooth[i]);
  }
  const float threshold = kPeakRatio * peak;
  for (int i = 0; i < kOrientationBins; ++i) {
    const float left = smooth[(i + kOrientationBins - 1) % kOrientationBins];
    const float right = smooth[(i + 1) % kOrientationBins];
    const float c = smooth[i];
    if (c <= left || c <= right || c < threshold) {
      continue;
    }
    float bin = static_cast<float>(i) + 0.5f * (left - right) / (left - 2.0f * c + right);
    if (bin < 0.0f) {
      bin += kOrientationBins;
    } else if (bin >= kOrientationBins) {
      bin -= kOrientationBins;
    }
    Candidate k = cand;
    k.kp.orientation = bin * (kTwoPi / kOrientationBins);
    if (k.kp.orientation >= kTwoPi) {
      k.kp.orientation = 0.0f;
    }
    push(lane, k);
    ++lane.passed;
  }
}

void Sift::describe() noexcept {
  // Chunks of keypoints, each described independently into its own slot.
  constexpr std::size_t kChunk = 16;
  const std::span<const Candidate> candidates(lanes_[0].heap.data(), count_);
  auto task = [&](std::size_t chunk, std::size_t lane) {
    const std::size_t end = std::min(count_, (chunk + 1) * kChunk);
    for (std::size_t k = chunk * kChunk; k < end; ++k) {
      describe_one(candidates[k], descriptors_[k], lanes_[lane]);
    }
  };
  parallel((count_ + kChunk - 1) / kChunk, task);
}

namespace {

// The two histograms summed, the orientation wrap folded in, and Lowe's normalisation: unit
// length, clipped at kDescriptorClip, unit length again, scaled to bytes.
void finish_descriptor(float* hist, Descriptor& out) noexcept {
  constexpr int d = kDescriptorWidth;
  constexpr int n = kDescriptorBins;
  constexpr std::ptrdiff_t kHist = (d + 2) * kRow;
  for (int i = 0; i < (d + 2) * (d + 2) * (n + 2); ++i) {
    hist[i] += hist[kHist + i];
  }
  float v[d * d * n];
  float norm2 = 0.0f;
  for (int i = 0; i < d; ++i) {
    for (int j = 0; j < d; ++j) {
      float* cell = hist + (i + 1) * kRow + (j + 1) * kCell;
      cell[0] += cell[n];
      cell[1] += cell[n + 1];
      for (int o = 0; o < n; ++o) {
        const float value = cell[o];
        v[(i * d + j) * n + o] = value;
        norm2 += value * value;
      }
    }
  }
  const float clip = kDescriptorClip * std::sqrt(norm2);
  norm2 = 0.0f;
  for (float& value : v) {
    value = std::min(value, clip);
    norm2 += value * value;
  }
  const float scale = 512.0f / std::max(std::sqrt(norm2), 1e-12f);
  for (int i = 0; i < d * d * n; ++i) {
    out[static_cast<std::size_t>(i)] =
        static_cast<std::uint8_t>(std::min(255.0f, std::round(v[i] * scale)));
  }
}

}  // namespace

// One loop over the window's samples with its vector path and scalar twin side by side, so
// that the two cannot drift apart: longer than the function-size limit on purpose.
// NOLINTNEXTLINE(readability-function-size)
void Sift::describe_one(const Candidate& cand, Descriptor& out, Lane& lane) const noexcept {
  constexpr int d = kDescriptorWidth;
  constexpr int n = kDescriptorBins;
  constexpr float centre = 0.5f * static_cast<float>(d - 1);  // grid centre, in bins
  const Octave& oct = octaves_[static_cast<std::size_t>(cand.octave)];
  const int w = static_cast<int>(oct.width);
  const int h = static_cast<int>(oct.height);
  const float* img = oct.gauss + static_cast<std::size_t>(cand.kp.level) * oct.width * oct.height;
  const float bin_width = kDescriptorBinWidth * cand.octave_sigma;
  const int radius = std::min(
      static_cast<int>(std::lround(bin_width * std::numbers::sqrt2_v<float> * (d + 1) * 0.5f)),
      kMaxRadius);
  const int px = static_cast<int>(std::lround(cand.ox));
  const int py = static_cast<int>(std::lround(cand.oy));
  const float fx = cand.ox - static_cast<float>(px);
  const float fy = cand.oy - static_cast<float>(py);
  const float cos_t = std::cos(cand.kp.orientation) / bin_width;
  const float sin_t = std::sin(cand.kp.orientation) / bin_width;
  // The window weight exp(-|offset|^2 / (2 (d/2)^2)) in bins, separable in x and y since
  // the rotation keeps lengths.
  const float exp_scale = -1.0f / (0.5f * d * d * bin_width * bin_width);
  float wx[2 * kMaxRadius + 1];
  float wy[2 * kMaxRadius + 1];
  for (int i = -radius; i <= radius; ++i) {
    const float ax = static_cast<float>(i) - fx;
    const float ay = static_cast<float>(i) - fy;
    wx[i + radius] = std::exp(ax * ax * exp_scale);
    wy[i + radius] = std::exp(ay * ay * exp_scale);
  }
  // Two histograms in one array (the vector path alternates between them); the first is
  // the result once the second is added in.
  constexpr std::ptrdiff_t kHist = (d + 2) * kRow;
  float hist[2 * kHist] = {};
  const float bins_per_rad = n / kTwoPi;
  float* mag = lane.gradient.data();
  float* ang = mag + kWindowRow;
  for (int i = -radius; i <= radius; ++i) {
    const int y = py + i;
    if (y <= 0 || y >= h - 1) {
      continue;
    }
    const float oy = static_cast<float>(i) - fy;
    // The pixels of this row inside the rotated 4 x 4 grid: cbin and rbin are linear in
    // the column offset, so each bounds it to an interval (widened by one pixel, the
    // exact test below decides).
    float lo = -static_cast<float>(radius);
    float hi = static_cast<float>(radius);
    const auto clip_to = [&](float slope, float at_zero) {
      // -1 < slope * ox + at_zero < d
      if (std::fabs(slope) < 1e-12f) {
        if (at_zero <= -1.0f || at_zero >= d) {
          hi = lo - 1.0f;
        }
        return;
      }
      float a = (-1.0f - at_zero) / slope;
      float b = (static_cast<float>(d) - at_zero) / slope;
      if (a > b) {
        std::swap(a, b);
      }
      lo = std::max(lo, a - 1.0f);
      hi = std::min(hi, b + 1.0f);
    };
    clip_to(cos_t, oy * sin_t + centre);   // cbin
    clip_to(-sin_t, oy * cos_t + centre);  // rbin
    const int j0 = std::max({static_cast<int>(std::floor(lo + fx)), -radius, 1 - px});
    const int j1 = std::min({static_cast<int>(std::ceil(hi + fx)), radius, w - 2 - px});
    if (j1 < j0) {
      continue;
    }
    const float* row = img + static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
    gradients(row, w, px + j0, j1 - j0 + 1, mag, ang, options_.simd);
    const float wyi = wy[i + radius];
    int j = j0;
    if (options_.simd) {
      // Four samples at a time up to the scatter: bins, fractions and the eight trilinear
      // weights as vectors; the scatter alternates between two histograms so that
      // neighbouring samples, which mostly hit the same cells, do not wait on each other.
      using detail::f32x4;
      using detail::i32x4;
      const f32x4 step{0.0f, 1.0f, 2.0f, 3.0f};
      const float c_at = oy * sin_t + centre;
      const float r_at = oy * cos_t + centre;
      for (; j + detail::kLanes - 1 <= j1; j += detail::kLanes) {
        const f32x4 ox = (static_cast<float>(j) - fx) + step;
        const f32x4 cbin = ox * cos_t + c_at;
        const f32x4 rbin = -ox * sin_t + r_at;
        const auto inside = (rbin > -1.0f) & (rbin < float(d)) & (cbin > -1.0f) & (cbin < float(d));
        const int at = j - j0;
        const f32x4 weighted = detail::load4(mag + at) * detail::load4(wx + j + radius) * wyi;
        f32x4 obin = (detail::load4(ang + at) - cand.kp.orientation) * bins_per_rad;
        obin = obin < 0.0f ? obin + float(n) : obin;
        obin = obin >= float(n) ? obin - float(n) : obin;
        // Clamped before the conversion so that lanes outside the grid stay defined.
        const f32x4 rb = (inside ? rbin : 0.0f) + 1.0f;
        const f32x4 cb = (inside ? cbin : 0.0f) + 1.0f;
        // r0 + 1 and c0 + 1 (floor, as rb, cb > 0). A bin just below d can round up to d
        // when 1 is added, so the cell is capped at the last margin cell (its fraction
        // becomes 1 and the sample lands in the margin, which is dropped).
        i32x4 r1 = __builtin_convertvector(rb, i32x4);
        i32x4 c1 = __builtin_convertvector(cb, i32x4);
        r1 = r1 > d ? d : r1;
        c1 = c1 > d ? d : c1;
        i32x4 o0 = __builtin_convertvector(obin, i32x4);
        const f32x4 rf = rb - __builtin_convertvector(r1, f32x4);
        const f32x4 cf = cb - __builtin_convertvector(c1, f32x4);
        const f32x4 of = obin - __builtin_convertvector(o0, f32x4);
        o0 = o0 >= n ? o0 - n : o0;
        const i32x4 idx = (r1 * (d + 2) + c1) * (n + 2) + o0;
        f32x4 contrib[8];
        trilinear_shares(weighted, rf, cf, of, contrib);
        for (int l = 0; l < detail::kLanes; ++l) {
          if (inside[l] == 0) {
            continue;
          }
          const float shares[8] = {contrib[0][l], contrib[1][l], contrib[2][l], contrib[3][l],
                                   contrib[4][l], contrib[5][l], contrib[6][l], contrib[7][l]};
          scatter(hist + (l & 1) * kHist + idx[l], shares);
        }
      }
    }
    for (; j <= j1; ++j) {
      const float ox = static_cast<float>(j) - fx;
      // The offset rotated by -orientation, in bins, centred on the 4 x 4 grid.
      const float cbin = ox * cos_t + oy * sin_t + centre;
      const float rbin = -ox * sin_t + oy * cos_t + centre;
      if (rbin <= -1.0f || rbin >= d || cbin <= -1.0f || cbin >= d) {
        continue;
      }
      const int at = j - j0;
      const float weighted = mag[at] * wx[j + radius] * wyi;
      float obin = (ang[at] - cand.kp.orientation) * bins_per_rad;
      obin = obin < 0.0f ? obin + n : obin;
      obin = obin >= n ? obin - n : obin;
      // Floor, as rbin, cbin > -1; capped as in the vector path.
      const int r0 = std::min(static_cast<int>(rbin + 1.0f), d) - 1;
      const int c0 = std::min(static_cast<int>(cbin + 1.0f), d) - 1;
      int o0 = static_cast<int>(obin);
      const float rf = rbin - static_cast<float>(r0);
      const float cf = cbin - static_cast<float>(c0);
      const float of = obin - static_cast<float>(o0);
      o0 = o0 >= n ? o0 - n : o0;
      float shares[8];
      trilinear_shares(weighted, rf, cf, of, shares);
      scatter(hist + (r0 + 1) * kRow + (c0 + 1) * kCell + o0, shares);
    }
  }
  finish_descriptor(hist, out);
}

}  // namespace lfr::recog
