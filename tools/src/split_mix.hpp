#pragma once
// SplitMix64 (Steele, Lea, Flood 2014): a small, fast generator whose streams are the same
// on every platform and standard library, for the evaluation's scenes and samples (which
// must reproduce from their seed anywhere). Offline use only.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>

namespace lfr::tools {

inline constexpr std::uint64_t kSplitMixGolden = 0x9e3779b97f4a7c15ULL;

class SplitMix {
 public:
  explicit SplitMix(std::uint64_t seed) : state_(seed) {}
  std::uint64_t bits() {
    std::uint64_t z = (state_ += kSplitMixGolden);
    z = (z ^ (z >> 30U)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27U)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31U);
  }
  // [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(bits() >> 11U) * 0x1.0p-53; }
  float uniform(float lo, float hi) { return lo + static_cast<float>(uniform()) * (hi - lo); }
  std::size_t index(std::size_t n) {
    return std::min(n - 1, static_cast<std::size_t>(uniform() * static_cast<double>(n)));
  }
  bool coin() { return (bits() >> 63U) != 0; }
  // A position in 0 .. span (a patch's offset in a picture span pixels larger).
  int offset(int span) {
    return static_cast<int>(index(static_cast<std::size_t>(std::max(span, 0)) + 1));
  }
  float gaussian() {
    const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
    const double u2 = uniform();
    return static_cast<float>(std::sqrt(-2.0 * std::log(u1)) *
                              std::cos(2.0 * std::numbers::pi * u2));
  }

 private:
  std::uint64_t state_;
};

}  // namespace lfr::tools
