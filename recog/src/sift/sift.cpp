#include "lfr/recog/sift/sift.hpp"

#include <algorithm>
#include <cmath>

#include "sift/float_vector.hpp"
#include "sift/gaussian_filter.hpp"
#include "sift/sift_internal.hpp"

// The scale space (create, octaves, DoG) and the keypoint budget; extrema and refinement
// are in sift_extrema.cpp, orientations and descriptors in sift_descriptor.cpp.

namespace lfr::recog {

using namespace detail;  // NOLINT(google-build-using-namespace): this room's own constants

namespace {

std::uint32_t octave_count(std::uint32_t w, std::uint32_t h, const SiftOptions& o) noexcept {
  std::uint32_t n = 0;
  const auto min_side = static_cast<std::uint32_t>(o.min_octave_size);
  while (std::min(w, h) >= min_side && (o.max_octaves == 0 || n < std::uint32_t(o.max_octaves))) {
    ++n;
    w /= 2;
    h /= 2;
  }
  return n;
}

bool valid(const SiftOptions& o) noexcept {
  return o.levels_per_octave >= 1 && o.levels_per_octave <= kMaxLevels - 3 && o.sigma > 0.3f &&
         o.sigma < 8.0f && o.input_blur >= 0.0f && o.input_blur < o.sigma &&
         o.contrast_threshold >= 0.0f && o.edge_threshold > 1.0f && o.max_octaves >= 0 &&
         o.min_octave_size >= 2 * kBorder + 2 && o.min_octave_size <= 4096 && o.threads >= 1 &&
         o.threads <= int(WorkerPool::kMaxLanes);
}

void subtract(const float* a, const float* b, float* out, std::size_t n, bool simd) noexcept {
  std::size_t i = 0;
  if (simd) {
    for (; i + detail::kLanes <= n; i += detail::kLanes) {
      detail::store4(out + i, detail::load4(a + i) - detail::load4(b + i));
    }
  }
  for (; i < n; ++i) {
    out[i] = a[i] - b[i];
  }
}

}  // namespace

Sift::Sift(std::uint32_t max_width, std::uint32_t max_height, std::size_t capacity,
           const SiftOptions& options)
    : options_(options),
      max_width_(max_width),
      max_height_(max_height),
      keypoints_(capacity),
      descriptors_(capacity) {}

expected<Sift, Error> Sift::create(std::uint32_t max_width, std::uint32_t max_height,
                                   std::size_t capacity, const SiftOptions& options) {
  if (!valid(options) || max_width < 1 || max_height < 1 || max_width > 8192 || max_height > 8192 ||
      capacity < 1 || capacity > (std::size_t{1} << 20)) {
    return unexpected(Error::invalid_input);
  }
  const std::uint32_t scale = options.upsample ? 2 : 1;
  const std::uint32_t base_w = max_width * scale;
  const std::uint32_t base_h = max_height * scale;
  const std::uint32_t n = octave_count(base_w, base_h, options);
  if (n == 0) {
    return unexpected(Error::invalid_input);
  }
  Sift s(max_width, max_height, capacity, options);
  const auto gauss = static_cast<std::size_t>(options.levels_per_octave) + 3;
  const auto dogs = static_cast<std::size_t>(options.levels_per_octave) + 2;
  std::size_t total = 0;
  std::uint32_t w = base_w;
  std::uint32_t h = base_h;
  std::vector<std::size_t> offsets;
  for (std::uint32_t o = 0; o < n; ++o) {
    offsets.push_back(total);
    total += (gauss + dogs) * w * h;
    w /= 2;
    h /= 2;
  }
  s.pixels_.resize(total);
  s.octaves_.resize(n);
  w = base_w;
  h = base_h;
  for (std::uint32_t o = 0; o < n; ++o) {
    s.octaves_[o].gauss = s.pixels_.data() + offsets[o];
    s.octaves_[o].dog = s.octaves_[o].gauss + gauss * w * h;
    w /= 2;
    h /= 2;
  }
  s.scratch_.resize(std::size_t{base_w} * base_h);
  s.lanes_.resize(static_cast<std::size_t>(options.threads));
  for (Lane& lane : s.lanes_) {
    // A padded blur row, or the extrema scan's six column rows.
    lane.line.resize(std::max(std::size_t{base_w} + 2 * std::size_t{detail::kMaxTaps} + 16,
                              6 * (std::size_t{base_w} + 2)));
    lane.flags.resize(base_w);
    lane.gradient.resize(2 * std::size_t{kWindowRow});
    lane.heap.resize(capacity);
  }
  if (options.threads > 1) {
    auto pool = WorkerPool::create(static_cast<std::size_t>(options.threads), "lfr-sift");
    if (!pool) {
      return unexpected(Error::threads_unavailable);
    }
    s.pool_ = std::move(*pool);
  }
  // Level 0's blur takes the (possibly upsampled) input from input_blur to sigma; level i
  // from sigma k^(i-1) to sigma k^i.
  s.kernels_.resize(gauss * detail::kMaxTaps);
  s.kernel_radius_.resize(gauss);
  const double k = std::pow(2.0, 1.0 / options.levels_per_octave);
  const double blur = double(options.input_blur) * double(scale);
  double sigmas[kMaxLevels];
  sigmas[0] = std::sqrt(std::max(double(options.sigma) * options.sigma - blur * blur, 0.01));
  for (std::size_t i = 1; i < gauss; ++i) {
    const double before = options.sigma * std::pow(k, double(i) - 1.0);
    sigmas[i] = std::sqrt(before * k * before * k - before * before);
  }
  for (std::size_t i = 0; i < gauss; ++i) {
    s.kernel_radius_[i] = detail::gaussian_taps(
        static_cast<float>(sigmas[i]),
        std::span<float>(s.kernels_.data() + i * detail::kMaxTaps, detail::kMaxTaps));
  }
  return s;
}

// The input to 0 .. 1 floats, rows packed.
template <typename T>
void copy_input(GreyView<T> image, float scale, float* out) noexcept {
  for (std::uint32_t y = 0; y < image.height; ++y) {
    const T* row = image.data + std::size_t{y} * image.stride;
    float* o = out + std::size_t{y} * image.width;
    for (std::uint32_t x = 0; x < image.width; ++x) {
      o[x] = static_cast<float>(row[x]) * scale;
    }
  }
}

template <typename T>
expected<SiftStats, Error> Sift::load_and_run(GreyView<T> image, float scale,
                                              GreyView<std::uint8_t> mask) noexcept {
  if (image.data == nullptr || image.width < 1 || image.height < 1 || image.width > max_width_ ||
      image.height > max_height_ || image.stride < image.width) {
    return unexpected(Error::invalid_input);
  }
  width_ = image.width;
  height_ = image.height;
  // The input goes to octave 0's first DoG plane (free until the DoGs are built), is
  // upsampled or copied into level 0 and blurred there.
  copy_input(image, scale, octaves_[0].dog);
  return run(mask);
}

expected<SiftStats, Error> Sift::extract(GreyView<std::uint8_t> image,
                                         GreyView<std::uint8_t> mask) noexcept {
  return load_and_run(image, 1.0f / 255.0f, mask);
}

expected<SiftStats, Error> Sift::extract(GreyView<float> image,
                                         GreyView<std::uint8_t> mask) noexcept {
  return load_and_run(image, 1.0f, mask);
}

expected<SiftStats, Error> Sift::run(GreyView<std::uint8_t> mask) noexcept {
  if (mask.data != nullptr &&
      (mask.width != width_ || mask.height != height_ || mask.stride < mask.width)) {
    return unexpected(Error::invalid_input);
  }
  first_octave_ = options_.upsample ? -1 : 0;
  const std::uint32_t scale = options_.upsample ? 2 : 1;
  octave_count_ = static_cast<int>(octave_count(width_ * scale, height_ * scale, options_));
  if (octave_count_ == 0) {
    return unexpected(Error::invalid_input);
  }
  std::uint32_t w = width_ * scale;
  std::uint32_t h = height_ * scale;
  for (int o = 0; o < octave_count_; ++o) {
    octaves_[static_cast<std::size_t>(o)].width = w;
    octaves_[static_cast<std::size_t>(o)].height = h;
    w /= 2;
    h /= 2;
  }
  build_octaves();
  find_candidates(mask);
  keep_strongest();
  describe();
  SiftStats stats;
  stats.keypoints = count_;
  stats.candidates = passed_;
  stats.truncated = truncated_;
  stats.octaves = octave_count_;
  return stats;
}

void Sift::upsample() noexcept {
  const float* in = octaves_[0].dog;
  float* out = octaves_[0].gauss;
  const auto w = static_cast<std::ptrdiff_t>(width_);
  const auto h = static_cast<std::ptrdiff_t>(height_);
  const auto ow = static_cast<std::ptrdiff_t>(octaves_[0].width);
  if (options_.doubling == Doubling::lowe) {
    // Even pixels are the input's, odd ones the mean of their two (or four) neighbours:
    // pixel c lies at input c / 2.
    parallel_rows(height_, width_, [&](std::uint32_t y0, std::uint32_t y1, Lane&) {
      for (std::ptrdiff_t y = y0; y < y1; ++y) {
        const float* r0 = in + y * w;
        const float* r1 = in + std::min<std::ptrdiff_t>(y + 1, h - 1) * w;
        float* o0 = out + 2 * y * ow;
        float* o1 = o0 + ow;
        for (std::ptrdiff_t x = 0; x < w; ++x) {
          const std::ptrdiff_t x1 = std::min<std::ptrdiff_t>(x + 1, w - 1);
          o0[2 * x] = r0[x];
          o0[2 * x + 1] = 0.5f * (r0[x] + r0[x1]);
          o1[2 * x] = 0.5f * (r0[x] + r1[x]);
          o1[2 * x + 1] = 0.25f * (r0[x] + r0[x1] + r1[x] + r1[x1]);
        }
      }
    });
    return;
  }
  // Bilinear with every output pixel alike: pixel c samples the input at c / 2 - 1/4
  // (taps 3/4 and 1/4 in each direction, the edge repeated).
  parallel_rows(height_, width_, [&](std::uint32_t y0, std::uint32_t y1, Lane& lane) {
    float* row = lane.line.data();
    for (std::ptrdiff_t y = y0; y < y1; ++y) {
      const float* mid = in + y * w;
      const float* up = in + std::max<std::ptrdiff_t>(y - 1, 0) * w;
      const float* down = in + std::min<std::ptrdiff_t>(y + 1, h - 1) * w;
      for (int half = 0; half < 2; ++half) {  // output rows 2y (towards up) and 2y + 1
        const float* other = half == 0 ? up : down;
        for (std::ptrdiff_t x = 0; x < w; ++x) {
          row[x] = 0.75f * mid[x] + 0.25f * other[x];
        }
        float* o = out + (2 * y + half) * ow;
        for (std::ptrdiff_t x = 0; x < w; ++x) {
          const float left = row[std::max<std::ptrdiff_t>(x - 1, 0)];
          const float right = row[std::min<std::ptrdiff_t>(x + 1, w - 1)];
          o[2 * x] = 0.75f * row[x] + 0.25f * left;
          o[2 * x + 1] = 0.75f * row[x] + 0.25f * right;
        }
      }
    }
  });
}

void Sift::build_octaves() noexcept {
  const int s = options_.levels_per_octave;
  const bool simd = options_.simd;
  if (options_.upsample) {
    upsample();
  } else {
    std::copy(octaves_[0].dog, octaves_[0].dog + std::size_t{width_} * height_, octaves_[0].gauss);
  }
  float* tmp = scratch_.data();
  for (int o = 0; o < octave_count_; ++o) {
    Octave& oct = octaves_[static_cast<std::size_t>(o)];
    const std::uint32_t w = oct.width;
    const std::size_t plane = std::size_t{w} * oct.height;
    if (o > 0) {
      // Level 0 of an octave is level s of the previous one (blur 2 sigma there, sigma here),
      // every second pixel.
      const Octave& prev = octaves_[static_cast<std::size_t>(o) - 1];
      const float* src = prev.gauss + static_cast<std::size_t>(s) * prev.width * prev.height;
      parallel_rows(oct.height, w, [&](std::uint32_t y0, std::uint32_t y1, Lane&) {
        for (std::uint32_t y = y0; y < y1; ++y) {
          for (std::uint32_t x = 0; x < w; ++x) {
            oct.gauss[std::size_t{y} * w + x] =
                src[2 * std::size_t{y} * prev.width + 2 * std::size_t{x}];
          }
        }
      });
    }
    // Level i from level i - 1 (octave 0's level 0 in place from the input), and DoG i - 1
    // row by row as level i's rows are done. Every row is computed the same way whichever
    // band or thread it falls in.
    for (int i = o == 0 ? 0 : 1; i < s + 3; ++i) {
      const auto level = static_cast<std::size_t>(i);
      const auto taps = std::span<const float>(kernels_.data() + level * detail::kMaxTaps,
                                               static_cast<std::size_t>(kernel_radius_[level]) + 1);
      const float* in = oct.gauss + (i == 0 ? 0 : (level - 1) * plane);
      float* out = oct.gauss + level * plane;
      parallel_rows(oct.height, w, [&](std::uint32_t y0, std::uint32_t y1, Lane& lane) {
        detail::blur_rows(in, tmp, w, y0, y1, taps, lane.line.data(), simd);
      });
      parallel_rows(oct.height, w, [&](std::uint32_t y0, std::uint32_t y1, Lane&) {
        detail::blur_columns(tmp, out, w, oct.height, y0, y1, taps, simd);
        if (i > 0) {
          const std::size_t first = std::size_t{y0} * w;
          subtract(out + first, in + first, oct.dog + (level - 1) * plane + first,
                   std::size_t{y1 - y0} * w, simd);
        }
      });
    }
  }
}

void Sift::push(Lane& lane, const Candidate& c) noexcept {
  // A min-heap on response of at most `capacity` keypoints: once full, a new keypoint
  // replaces the weakest if it is stronger, so the strongest are kept in fixed memory.
  const auto weaker = [](const Candidate& a, const Candidate& b) {
    return a.kp.response > b.kp.response;
  };
  const auto begin = lane.heap.begin();
  if (lane.count < lane.heap.size()) {
    lane.heap[lane.count++] = c;
    std::push_heap(begin, begin + static_cast<std::ptrdiff_t>(lane.count), weaker);
    return;
  }
  lane.truncated = true;
  if (c.kp.response <= lane.heap[0].kp.response) {
    return;
  }
  std::pop_heap(begin, begin + static_cast<std::ptrdiff_t>(lane.count), weaker);
  lane.heap[lane.count - 1] = c;
  std::push_heap(begin, begin + static_cast<std::ptrdiff_t>(lane.count), weaker);
}

void Sift::keep_strongest() noexcept {
  // Every lane kept the strongest of what it found, so the strongest of those are the
  // strongest of all.
  Lane& first = lanes_[0];
  truncated_ = first.truncated;
  passed_ = first.passed;
  for (std::size_t l = 1; l < lanes_.size(); ++l) {
    const Lane& lane = lanes_[l];
    truncated_ = truncated_ || lane.truncated;
    passed_ += lane.passed;
    for (std::size_t i = 0; i < lane.count; ++i) {
      push(first, lane.heap[i]);
    }
  }
  truncated_ = truncated_ || first.truncated;
  // Strongest first; ties broken by position so the order depends neither on the heap nor
  // on the lanes.
  std::sort(first.heap.begin(), first.heap.begin() + static_cast<std::ptrdiff_t>(first.count),
            [](const Candidate& a, const Candidate& b) {
              if (a.kp.response != b.kp.response) {
                return a.kp.response > b.kp.response;
              }
              if (a.kp.y != b.kp.y) {
                return a.kp.y < b.kp.y;
              }
              if (a.kp.x != b.kp.x) {
                return a.kp.x < b.kp.x;
              }
              if (a.kp.orientation != b.kp.orientation) {
                return a.kp.orientation < b.kp.orientation;
              }
              return a.kp.sigma < b.kp.sigma;
            });
  count_ = first.count;
  for (std::size_t i = 0; i < count_; ++i) {
    keypoints_[i] = first.heap[i].kp;
  }
}

}  // namespace lfr::recog
