#include "offline/etc_encoder.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <span>

#include "lfr/lf/storage/codec.hpp"
#include "lfr/lf/storage/etc_texels.hpp"
#include "lfr/platform/byte_order.hpp"
#include "offline/block_encoder.hpp"

namespace lfr::lf {
namespace {

using etc::index_bit;
using Rgb = std::array<int, 3>;
constexpr long kNever = std::numeric_limits<long>::max();
constexpr unsigned kTransparent = 2;  // the pixel index a block that is not opaque keeps clear
// Squared RGB error of a block (16 texels, 3 channels) 3 levels RMS from its texels.
constexpr long kTwoColourWorth = 16L * 3 * 3 * 3;

int clamp255(int v) {
  return std::clamp(v, 0, 255);
}

// Squared RGB error of the block's used texels after decoding `block`, or kNever where its
// coverage is not `used` exactly: the one measure every candidate is judged by, so that what
// is chosen is what the decoder gives.
long decoded_error(const std::byte block[8], const std::uint8_t rgb[16][3], const bool used[16]) {
  std::uint8_t got[16][3];
  bool opaque[16];
  decode_etc2_a1_block(block, got, opaque);
  long e = 0;
  for (std::size_t t = 0; t < 16; ++t) {
    if (opaque[t] != used[t]) {
      return kNever;
    }
    if (used[t]) {
      for (std::size_t k = 0; k < 3; ++k) {
        const long d = long{got[t][k]} - long{rgb[t][k]};
        e += d * d;
      }
    }
  }
  return e;
}

// Whether texel t lies in half `half` of a block split by `flip` (0: left/right, 1: top/bottom).
bool in_half(unsigned t, bool flip, unsigned half) {
  const unsigned along = flip ? t / 4 : t % 4;
  return (along < 2) == (half == 0);
}

// A half block's fit: its base colour's 5-bit levels, table and error.
struct Half {
  long error = kNever;
  Rgb level{};
  unsigned table = 0;
  bool empty = false;  // no used texel: any base will do
};

int extend5(int level) {
  return etc::extend5(static_cast<unsigned>(level));
}

// The nearest 5-bit level to an 8-bit value.
int nearest_level(float v) {
  int best = 0;
  float best_d = 1e9f;
  const int guess = std::clamp(static_cast<int>(std::lround(v * 31.0f / 255.0f)), 0, 31);
  for (int l = std::max(guess - 1, 0); l <= std::min(guess + 1, 31); ++l) {
    const float d = std::abs(static_cast<float>(extend5(l)) - v);
    if (d < best_d) {
      best_d = d;
      best = l;
    }
  }
  return best;
}

// Error of one half at base `level` with `table`, each texel's best index written to `index`
// (kTransparent for the unused ones of a block that is not opaque); also the mean modifier
// chosen (for the next base estimate).
long half_error(const std::uint8_t rgb[16][3], const bool used[16], bool opaque, bool flip,
                unsigned half, const Rgb& level, unsigned table, unsigned index[16],
                float* mean_mod) {
  const Rgb base{extend5(level[0]), extend5(level[1]), extend5(level[2])};
  long e = 0;
  int mods = 0;
  int n = 0;
  for (unsigned t = 0; t < 16; ++t) {
    if (!in_half(t, flip, half)) {
      continue;
    }
    if (!used[t]) {
      index[t] = opaque ? 0 : kTransparent;
      continue;
    }
    long best = kNever;
    unsigned pick = 0;
    for (unsigned i = 0; i < 4; ++i) {
      if (!opaque && i == kTransparent) {
        continue;
      }
      const int m = etc::modifier(table, i, opaque);
      long d = 0;
      for (std::size_t k = 0; k < 3; ++k) {
        const long c = clamp255(base[k] + m) - int{rgb[t][k]};
        d += c * c;
      }
      if (d < best) {
        best = d;
        pick = i;
      }
    }
    index[t] = pick;
    e += best;
    mods += etc::modifier(table, pick, opaque);
    ++n;
  }
  if (mean_mod != nullptr) {
    *mean_mod = n > 0 ? static_cast<float>(mods) / static_cast<float>(n) : 0.0f;
  }
  return e;
}

// The best base and table for one half: from the used texels' mean, for every table the base
// re-estimated as the mean less the modifiers chosen; then, with the best table, the bases a
// level away from the best in one channel or in all three.
Half fit_half(const std::uint8_t rgb[16][3], const bool used[16], bool opaque, bool flip,
              unsigned half) {
  std::array<float, 3> mean{};
  int n = 0;
  for (unsigned t = 0; t < 16; ++t) {
    if (in_half(t, flip, half) && used[t]) {
      for (std::size_t k = 0; k < 3; ++k) {
        mean[k] += static_cast<float>(rgb[t][k]);
      }
      ++n;
    }
  }
  Half best;
  if (n == 0) {
    best.error = 0;
    best.empty = true;
    return best;
  }
  for (float& m : mean) {
    m /= static_cast<float>(n);
  }
  unsigned index[16];
  for (unsigned table = 0; table < 8; ++table) {
    float shift = 0.0f;
    for (int round = 0; round < 2; ++round) {
      const Rgb level{nearest_level(mean[0] - shift), nearest_level(mean[1] - shift),
                      nearest_level(mean[2] - shift)};
      const long e = half_error(rgb, used, opaque, flip, half, level, table, index, &shift);
      if (e < best.error) {
        best = {e, level, table};
      }
    }
  }
  const Half centre = best;
  constexpr std::array<Rgb, 8> kSteps{{{1, 0, 0},
                                       {-1, 0, 0},
                                       {0, 1, 0},
                                       {0, -1, 0},
                                       {0, 0, 1},
                                       {0, 0, -1},
                                       {1, 1, 1},
                                       {-1, -1, -1}}};
  for (const Rgb& step : kSteps) {
    const Rgb level{std::clamp(centre.level[0] + step[0], 0, 31),
                    std::clamp(centre.level[1] + step[1], 0, 31),
                    std::clamp(centre.level[2] + step[2], 0, 31)};
    const long e = half_error(rgb, used, opaque, flip, half, level, centre.table, index, nullptr);
    if (e < best.error) {
      best = {e, level, centre.table};
    }
  }
  return best;
}

// A differential-mode block: 5-bit colours, the second as a difference of -4..3 levels, each
// texel's index the best for its half.
void pack_halves(const std::uint8_t rgb[16][3], const bool used[16], bool opaque, bool flip,
                 const Half& h1, const Half& h2, std::byte out[8]) {
  std::uint64_t w = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    const unsigned high = 63 - 8 * static_cast<unsigned>(k);
    const auto delta = static_cast<unsigned>(h2.level[k] - h1.level[k]) & 7u;
    w |= std::uint64_t(h1.level[k]) << (high - 4) | std::uint64_t(delta) << (high - 7);
  }
  w |= std::uint64_t(h1.table) << 37 | std::uint64_t(h2.table) << 34;
  w |= std::uint64_t(opaque ? 1 : 0) << 33 | std::uint64_t(flip ? 1 : 0) << 32;
  unsigned index[16];
  unsigned other[16];
  half_error(rgb, used, opaque, flip, 0, h1.level, h1.table, index, nullptr);
  half_error(rgb, used, opaque, flip, 1, h2.level, h2.table, other, nullptr);
  for (unsigned t = 0; t < 16; ++t) {
    const unsigned v = in_half(t, flip, 0) ? index[t] : other[t];
    w |= std::uint64_t(v >> 1) << (16 + index_bit(t)) | std::uint64_t(v & 1) << index_bit(t);
  }
  put_be64(out, w);
}

// Which channels' second colour the differential reading of `w` puts out of range (red: T
// mode; else green: H mode; else blue: planar mode).
std::array<bool, 3> overflows(std::uint64_t w) {
  std::array<bool, 3> out{};
  for (std::size_t k = 0; k < 3; ++k) {
    const unsigned high = 63 - 8 * static_cast<unsigned>(k);
    const int first = static_cast<int>((w >> (high - 4)) & 31);
    const int delta = static_cast<int>(((w >> (high - 7)) & 7) ^ 4) - 4;
    out[k] = first + delta < 0 || first + delta > 31;
  }
  return out;
}

// `w` with its free bits (those that carry nothing in its mode) set in the first way under which
// `reads` holds of it (the differential reading overflows the channels that select its mode);
// 0 where none does.
template <class Reads>
std::uint64_t with_free_bits(std::uint64_t w, std::span<const unsigned> free, Reads reads) {
  for (unsigned pattern = 0; pattern < (1u << free.size()); ++pattern) {
    std::uint64_t candidate = w;
    for (std::size_t b = 0; b < free.size(); ++b) {
      candidate |= std::uint64_t((pattern >> b) & 1) << free[b];
    }
    if (reads(overflows(candidate))) {
      return candidate;
    }
  }
  return 0;
}

// A planar-mode block's corner colours: origin, horizontal and vertical (6, 7, 6 bits).
struct Plane {
  std::array<int, 3> o{};
  std::array<int, 3> h{};
  std::array<int, 3> v{};
};

// The planar block of `p` (always opaque).
std::uint64_t planar_word(const Plane& p) {
  const auto& o = p.o;
  const auto& h = p.h;
  const auto& v = p.v;
  const std::uint64_t w =
      std::uint64_t(o[0]) << 57 | std::uint64_t(o[1] >> 6) << 56 | std::uint64_t(o[1] & 63) << 49 |
      std::uint64_t(o[2] >> 5) << 48 | std::uint64_t((o[2] >> 3) & 3) << 43 |
      std::uint64_t(o[2] & 7) << 39 | std::uint64_t(h[0] >> 1) << 34 | std::uint64_t(1) << 33 |
      std::uint64_t(h[0] & 1) << 32 | std::uint64_t(h[1]) << 25 | std::uint64_t(h[2]) << 19 |
      std::uint64_t(v[0]) << 13 | std::uint64_t(v[1]) << 6 | std::uint64_t(v[2]);
  // Bits 63, 55, 47..45 and 42 carry nothing in planar mode: set so that the block reads as
  // planar (red and green in range, blue out of it; some setting always does).
  constexpr std::array<unsigned, 6> kFree{63, 55, 47, 46, 45, 42};
  return with_free_bits(
      w, kFree, [](const std::array<bool, 3>& out) { return !out[0] && !out[1] && out[2]; });
}

// The least-squares plane through the 16 texels, its corners quantised.
Plane fit_plane(const std::uint8_t rgb[16][3]) {
  Plane p;
  for (std::size_t k = 0; k < 3; ++k) {
    float mean = 0.0f;
    float gx = 0.0f;
    float gy = 0.0f;
    for (unsigned t = 0; t < 16; ++t) {
      const float c = rgb[t][k];
      mean += c / 16.0f;
      const unsigned column = t % 4;
      const unsigned row = t / 4;
      gx += (static_cast<float>(column) - 1.5f) * c / 20.0f;  // sum of (x - 1.5)^2 is 20
      gy += (static_cast<float>(row) - 1.5f) * c / 20.0f;
    }
    const float origin = mean - 1.5f * gx - 1.5f * gy;
    const int top = k == 1 ? 127 : 63;  // green 7 bits, red and blue 6
    const auto level = [&](float c) {
      return std::clamp(static_cast<int>(std::lround(c * static_cast<float>(top) / 255.0f)), 0,
                        top);
    };
    p.o[k] = level(origin);
    p.h[k] = level(origin + 4.0f * gx);
    p.v[k] = level(origin + 4.0f * gy);
  }
  return p;
}

// The T and H modes: two base colours of 4 bits and a distance d. T paints c1, c2 + d, c2,
// c2 - d; H paints c1 + d, c1 - d, c2 + d, c2 - d; in a block that is not opaque index 2 is
// transparent in both. They hold two colours of different hue, which the differential
// mode's modifiers (all three channels moved together) cannot: a silhouette's block, where
// the surface's edge turns darker and redder than its inside, is the common case.
enum class TwoColourMode : std::uint8_t { t, h };
struct TwoColours {
  Rgb c1{};  // 4-bit levels
  Rgb c2{};
  unsigned d = 0;  // index into etc::kDistance
};

int colour_value(const Rgb& c) {
  return (c[0] << 8) | (c[1] << 4) | c[2];
}

// `w` with each used texel's pixel index the nearest of the paint colours it may take (never
// the transparent index 2 in a block that is not opaque) and each unused texel index 2.
std::uint64_t with_indices(std::uint64_t w, const std::array<Rgb, 4>& paint,
                           const std::uint8_t rgb[16][3], const bool used[16], bool opaque) {
  for (unsigned t = 0; t < 16; ++t) {
    unsigned pick = kTransparent;
    if (used[t]) {
      long nearest = kNever;
      for (unsigned i = 0; i < 4; ++i) {
        if (!opaque && i == kTransparent) {
          continue;
        }
        long e = 0;
        for (std::size_t k = 0; k < 3; ++k) {
          const long c = clamp255(paint[i][k]) - int{rgb[t][k]};
          e += c * c;
        }
        if (e < nearest) {
          nearest = e;
          pick = i;
        }
      }
    }
    w |= std::uint64_t(pick >> 1) << (16 + index_bit(t)) | std::uint64_t(pick & 1) << index_bit(t);
  }
  return w;
}

// The free bits of a T or H word set so that it reads in its mode (T: red overflows; H: green
// with red in range); 0 where no setting does.
std::uint64_t read_as(std::uint64_t w, TwoColourMode mode) {
  constexpr std::array<unsigned, 4> kFreeT{63, 62, 61, 58};
  constexpr std::array<unsigned, 5> kFreeH{63, 55, 54, 53, 50};
  if (mode == TwoColourMode::t) {
    return with_free_bits(w, kFreeT, [](const std::array<bool, 3>& o) { return o[0]; });
  }
  return with_free_bits(w, kFreeH, [](const std::array<bool, 3>& o) { return !o[0] && o[1]; });
}

// The block of `c` in `mode`, its indices chosen for the texels; 0 where H cannot hold it
// (H keeps d's lowest bit as the order of the two colours: equal colours read as odd).
std::uint64_t two_colour_block(TwoColourMode mode, const TwoColours& c,
                               const std::uint8_t rgb[16][3], const bool used[16], bool opaque) {
  const std::uint64_t opacity = std::uint64_t(opaque ? 1 : 0) << 33;
  std::uint64_t w = 0;
  if (mode == TwoColourMode::t) {
    const Rgb& a = c.c1;
    const Rgb& b = c.c2;
    w = std::uint64_t(a[0] >> 2) << 59 | std::uint64_t(a[0] & 3) << 56 | std::uint64_t(a[1]) << 52 |
        std::uint64_t(a[2]) << 48 | std::uint64_t(b[0]) << 44 | std::uint64_t(b[1]) << 40 |
        std::uint64_t(b[2]) << 36 | std::uint64_t(c.d >> 1) << 34 | opacity |
        std::uint64_t(c.d & 1) << 32;
  } else {
    const bool odd = (c.d & 1) != 0;
    if (colour_value(c.c1) == colour_value(c.c2) && !odd) {
      return 0;
    }
    // The first colour the larger exactly when d is odd (H's paint is symmetric in the two).
    const bool keep = (colour_value(c.c1) >= colour_value(c.c2)) == odd;
    const Rgb& a = keep ? c.c1 : c.c2;
    const Rgb& b = keep ? c.c2 : c.c1;
    w = std::uint64_t(a[0]) << 59 | std::uint64_t(a[1] >> 1) << 56 | std::uint64_t(a[1] & 1) << 52 |
        std::uint64_t(a[2] >> 3) << 51 | std::uint64_t(a[2] & 7) << 47 | std::uint64_t(b[0]) << 43 |
        std::uint64_t(b[1]) << 39 | std::uint64_t(b[2]) << 35 | std::uint64_t(c.d >> 2) << 34 |
        opacity | std::uint64_t((c.d >> 1) & 1) << 32;
  }
  w = read_as(w, mode);
  if (w == 0) {
    return 0;
  }
  const std::array<Rgb, 4> paint = mode == TwoColourMode::t ? etc::t_colours(w) : etc::h_colours(w);
  return with_indices(w, paint, rgb, used, opaque);
}

int level4(float v) {
  return std::clamp(static_cast<int>(std::lround(v / 17.0f)), 0, 15);
}

// Two clusters of the used texels' colours, as their means' 4-bit levels: split about the
// mean along red, green, blue and brightness, each split then refined by two rounds of
// 2-means. Returns how many of `out` it filled.
std::size_t colour_clusters(const std::uint8_t rgb[16][3], const bool used[16],
                            std::array<std::array<Rgb, 2>, 4>& out) {
  using Mean = std::array<float, 3>;
  Mean mean{};
  int n = 0;
  for (unsigned t = 0; t < 16; ++t) {
    if (used[t]) {
      for (std::size_t k = 0; k < 3; ++k) {
        mean[k] += static_cast<float>(rgb[t][k]);
      }
      ++n;
    }
  }
  if (n < 2) {
    return 0;
  }
  for (float& m : mean) {
    m /= static_cast<float>(n);
  }
  const auto along = [&](unsigned t, std::size_t axis) {
    return axis < 3 ? static_cast<float>(rgb[t][axis]) - mean[axis]
                    : static_cast<float>(rgb[t][0] + rgb[t][1] + rgb[t][2]) -
                          (mean[0] + mean[1] + mean[2]);
  };
  std::size_t found = 0;
  for (std::size_t axis = 0; axis < 4; ++axis) {
    std::array<bool, 16> side{};
    for (unsigned t = 0; t < 16; ++t) {
      side[t] = used[t] && along(t, axis) > 0.0f;
    }
    std::array<Mean, 2> centre{};
    bool split = true;
    for (int round = 0; round < 3 && split; ++round) {
      std::array<Mean, 2> sum{};
      std::array<int, 2> count{};
      for (unsigned t = 0; t < 16; ++t) {
        if (used[t]) {
          const std::size_t s = side[t] ? 1 : 0;
          ++count[s];
          for (std::size_t k = 0; k < 3; ++k) {
            sum[s][k] += static_cast<float>(rgb[t][k]);
          }
        }
      }
      split = count[0] > 0 && count[1] > 0;
      for (std::size_t s = 0; s < 2 && split; ++s) {
        for (std::size_t k = 0; k < 3; ++k) {
          centre[s][k] = sum[s][k] / static_cast<float>(count[s]);
        }
      }
      for (unsigned t = 0; t < 16 && split; ++t) {  // each texel to the nearer centre
        float d0 = 0.0f;
        float d1 = 0.0f;
        for (std::size_t k = 0; k < 3; ++k) {
          const auto c = static_cast<float>(rgb[t][k]);
          d0 += (c - centre[0][k]) * (c - centre[0][k]);
          d1 += (c - centre[1][k]) * (c - centre[1][k]);
        }
        side[t] = used[t] && d1 < d0;
      }
    }
    if (split) {
      for (std::size_t s = 0; s < 2; ++s) {
        out[found][s] = {level4(centre[s][0]), level4(centre[s][1]), level4(centre[s][2])};
      }
      ++found;
    }
  }
  return found;
}

// The T and H blocks worth judging: every distance for each pair of clusters (T with either
// cluster as the lone colour), then from the best of each mode the base colours' levels a
// step up or down, one channel at a time, while that decodes closer. `judge` decodes a block
// and returns its error.
void two_colour_candidates(const std::uint8_t rgb[16][3], const bool used[16], bool opaque,
                           const std::function<long(std::uint64_t)>& judge) {
  std::array<std::array<Rgb, 2>, 4> clusters{};
  const std::size_t pairs = colour_clusters(rgb, used, clusters);
  for (const TwoColourMode mode : {TwoColourMode::t, TwoColourMode::h}) {
    TwoColours best;
    long best_error = kNever;
    const auto attempt = [&](const TwoColours& c) {
      const std::uint64_t w = two_colour_block(mode, c, rgb, used, opaque);
      const long e = w == 0 ? kNever : judge(w);
      if (e < best_error) {
        best_error = e;
        best = c;
      }
      return e;
    };
    for (std::size_t p = 0; p < pairs; ++p) {
      for (unsigned d = 0; d < 8; ++d) {
        attempt({clusters[p][0], clusters[p][1], d});
        if (mode == TwoColourMode::t) {
          attempt({clusters[p][1], clusters[p][0], d});
        }
      }
    }
    if (best_error == kNever) {
      continue;
    }
    for (int pass = 0; pass < 2; ++pass) {
      for (int param = 0; param < 8; ++param) {
        for (const int step : {1, -1}) {
          TwoColours trial = best;
          if (param < 6) {
            int& level = (param < 3 ? trial.c1 : trial.c2)[static_cast<std::size_t>(param % 3)];
            level = std::clamp(level + step, 0, 15);
          } else {
            trial.d = static_cast<unsigned>(std::clamp(static_cast<int>(trial.d) + step, 0, 7));
          }
          const long before = best_error;
          if (attempt(trial) < before) {
            break;
          }
        }
      }
    }
  }
}

// Planar: the least-squares plane, then each corner's channels a level up or down while that
// decodes closer (rounding each on its own is not the best rounding of the nine).
template <class Consider>
void fit_planar(const std::uint8_t rgb[16][3], std::byte candidate[8], Consider& consider) {
  Plane plane = fit_plane(rgb);
  put_be64(candidate, planar_word(plane));
  long planar = consider();
  for (int pass = 0; pass < 2; ++pass) {
    for (int param = 0; param < 9; ++param) {
      auto& corner = param / 3 == 0 ? plane.o : param / 3 == 1 ? plane.h : plane.v;
      const auto k = static_cast<std::size_t>(param % 3);
      const int top = k == 1 ? 127 : 63;
      for (const int step : {1, -1}) {
        Plane trial = plane;
        auto& level = (param / 3 == 0 ? trial.o : param / 3 == 1 ? trial.h : trial.v)[k];
        level = std::clamp(corner[k] + step, 0, top);
        put_be64(candidate, planar_word(trial));
        const long e = consider();
        if (e < planar) {
          planar = e;
          plane = trial;
        }
      }
    }
  }
}

}  // namespace

void encode_etc2_block(const std::uint8_t rgb[16][3], const bool used[16], std::byte out[8]) {
  // A block with every texel used is opaque (differential or planar mode); one with some
  // unused keeps them transparent (its differential mode's index 2), which is the coverage.
  bool opaque = true;
  for (unsigned t = 0; t < 16; ++t) {
    opaque = opaque && used[t];
  }
  long best = kNever;
  std::byte candidate[8];
  const auto consider = [&] {
    const long e = decoded_error(candidate, rgb, used);
    if (e < best) {
      best = e;
      std::memcpy(out, candidate, 8);
    }
    return e;
  };
  for (const bool flip : {false, true}) {
    // The second half's base within -4..3 levels of the first's (where the two fits are
    // farther apart, the second is refitted with its base held in reach).
    Half h1 = fit_half(rgb, used, opaque, flip, 0);
    Half h2 = fit_half(rgb, used, opaque, flip, 1);
    // A half with no used texel takes the other's base: the second's must lie within reach of
    // the first's, and an empty first half's would otherwise pull it towards black.
    if (h1.empty) {
      h1.level = h2.level;
    } else if (h2.empty) {
      h2.level = h1.level;
    }
    bool reach = true;
    for (std::size_t k = 0; k < 3; ++k) {
      reach = reach && h2.level[k] - h1.level[k] >= -4 && h2.level[k] - h1.level[k] <= 3;
    }
    if (!reach) {
      Rgb level = h2.level;
      for (std::size_t k = 0; k < 3; ++k) {
        level[k] = std::clamp(level[k], h1.level[k] - 4, h1.level[k] + 3);
      }
      unsigned index[16];
      h2.error = kNever;
      for (unsigned table = 0; table < 8; ++table) {
        const long e = half_error(rgb, used, opaque, flip, 1, level, table, index, nullptr);
        if (e < h2.error) {
          h2 = {e, level, table};
        }
      }
    }
    pack_halves(rgb, used, opaque, flip, h1, h2, candidate);
    consider();
  }
  if (opaque) {  // planar blocks are opaque
    fit_planar(rgb, candidate, consider);
  }
  // T and H are searched only where the other modes left a block more than 3 levels (RMS) per
  // channel away: they double the encoding's time, and gain nothing measurable on blocks
  // already that close (banana: 0.04 dB over the map, half the time).
  if (best > kTwoColourWorth) {
    two_colour_candidates(rgb, used, opaque, [&](std::uint64_t w) {
      put_be64(candidate, w);
      return consider();
    });
  }
}

void encode_eac_r11_block(const std::uint16_t values[16], const bool used[16], std::byte out[8]) {
  unsigned lo = 2047;
  unsigned hi = 0;
  bool any = false;
  for (unsigned t = 0; t < 16; ++t) {
    if (used[t]) {
      lo = std::min<unsigned>(lo, values[t]);
      hi = std::max<unsigned>(hi, values[t]);
      any = true;
    }
  }
  // The squared error of the used texels at a base, multiplier and table, each texel's
  // nearest index into `pick`; it stops once past the best so far.
  long best = kNever;
  const auto cost = [&](unsigned base, unsigned mult, unsigned table, unsigned pick[16]) {
    const std::array<std::uint16_t, 8> palette = etc::eac_values(base, mult, table);
    long e = 0;
    for (unsigned t = 0; t < 16 && e < best; ++t) {
      pick[t] = 0;
      if (!used[t]) {
        continue;
      }
      long nearest = kNever;
      for (unsigned i = 0; i < 8; ++i) {
        const long d = long(palette[i]) - long(values[t]);
        if (d * d < nearest) {
          nearest = d * d;
          pick[t] = i;
        }
      }
      e += nearest;
    }
    return e;
  };
  unsigned index[16];
  std::array<unsigned, 3> chosen{0, 0, 0};  // base, multiplier, table
  for (unsigned table = 0; any && table < 16; ++table) {
    int low = 0;
    int high = 0;
    for (const int m : etc::kEac[table]) {
      low = std::min(low, m);
      high = std::max(high, m);
    }
    // The multipliers whose steps span the block's range, and 0 (steps of 1) for flat ones;
    // for each, the bases about the one that centres the table on the range.
    const float wanted = static_cast<float>(hi - lo) / (8.0f * static_cast<float>(high - low));
    const int m0 = static_cast<int>(wanted);
    for (const int mult : {0, m0, m0 + 1}) {
      if (mult < 0 || mult > 15 || (mult == 0 && m0 > 1)) {
        continue;
      }
      const float step = mult == 0 ? 1.0f : 8.0f * static_cast<float>(mult);
      const float centre =
          0.5f * static_cast<float>(lo + hi) - 4.0f - 0.5f * static_cast<float>(low + high) * step;
      const int b0 = static_cast<int>(std::lround(centre / 8.0f));
      for (int b = std::max(b0 - 1, 0); b <= std::min(b0 + 1, 255); ++b) {
        const long e = cost(static_cast<unsigned>(b), static_cast<unsigned>(mult), table, index);
        if (e < best) {
          best = e;
          chosen = {static_cast<unsigned>(b), static_cast<unsigned>(mult), table};
        }
      }
    }
  }
  best = kNever;
  cost(chosen[0], chosen[1], chosen[2], index);
  std::uint64_t w = std::uint64_t(chosen[0]) << 56 | std::uint64_t(chosen[1]) << 52 |
                    std::uint64_t(chosen[2]) << 48;
  for (unsigned t = 0; t < 16; ++t) {
    w |= std::uint64_t(index[t]) << (45 - 3 * index_bit(t));
  }
  put_be64(out, w);
}

void encode_camera_etc(std::uint32_t r, const std::byte* rgb, const std::byte* depth,
                       std::byte* colour_out, std::byte* depth_out) {
  const std::uint32_t blocks = r / 4;
  for (std::uint32_t by = 0; by < blocks; ++by) {
    for (std::uint32_t bx = 0; bx < blocks; ++bx) {
      std::uint8_t colour[16][3];
      bool used[16];
      std::uint16_t codes[16];
      for (unsigned t = 0; t < 16; ++t) {
        const std::size_t at = (std::size_t{by} * 4 + t / 4) * r + std::size_t{bx} * 4 + t % 4;
        std::memcpy(colour[t], rgb + at * 3, 3);
        std::uint16_t code = 0;
        std::memcpy(&code, depth + at * 2, 2);
        used[t] = code != kDepthEmpty;
        codes[t] = used[t] ? static_cast<std::uint16_t>(narrow_depth(code, kDepth11MaxCode, 0)) : 0;
      }
      const std::size_t b = std::size_t{by} * blocks + bx;
      encode_etc2_block(colour, used, colour_out + b * 8);
      encode_eac_r11_block(codes, used, depth_out + b * 8);
    }
  }
}

}  // namespace lfr::lf
