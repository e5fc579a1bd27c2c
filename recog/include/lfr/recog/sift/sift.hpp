#pragma once
// lfr's own SIFT (Lowe 2004), made for a fixed-memory real-time runtime. A Sift object is
// created for a largest image size and a keypoint capacity and then reused frame after
// frame: every buffer (Gaussian and DoG octaves, the keypoint and descriptor arrays) is sized
// at create(), so extract() allocates nothing.
//
// The method is Lowe's, with OpenCV's readings where the paper leaves a choice open:
// Gaussian scale space (sigma 1.6, 3 levels per octave, input assumed blurred by 0.5),
// DoG extrema over 26 neighbours, up to 5 Newton steps of sub-pixel/sub-scale refinement,
// contrast (|D| >= contrast_threshold / levels) and edge (tr^2/det < (r+1)^2/r) rejection,
// a 36-bin orientation histogram with secondary peaks >= 0.8 of the highest, and a 4x4x8
// descriptor with trilinear interpolation, normalised, clipped at 0.2, renormalised and
// quantised to uint8 (x512, as Lowe's and OpenCV's).
//
// "Trimmed" options cut cost where recognition does not need it: no upsampled first octave,
// a cap on octaves, a keypoint budget (the strongest |DoG| responses are kept), and a region
// of interest mask (a keypoint is kept only where the mask is non-zero).
//
// Coordinates are in input pixels with the centre of pixel (0,0) at (0,0); x right, y down.
// Orientation is in radians in [0, 2pi), measured from +x towards +y (image coordinates,
// clockwise on screen), the direction of the dominant gradient.

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "lfr/platform/expected.hpp"
#include "lfr/platform/worker_pool.hpp"
#include "lfr/recog/error.hpp"

namespace lfr::recog {

// How the upsampled first octave doubles the input. `bilinear` treats every output pixel
// alike (OpenCV's resize); `lowe` keeps the input's pixels on the even ones and averages
// between them (Lowe's and VLFeat's doubling), which reproduces Lowe's own keypoints more
// closely (box.pgm: 84.5 % of his found against 74.8 %) but leaves a grid pattern the finest
// DoG level sees (fewer verified inliers: box_in_scene 74 against 80, roofs 439 against 455).
enum class Doubling : std::uint8_t { bilinear, lowe };

struct SiftOptions {
  int levels_per_octave = 3;         // Lowe's s
  float sigma = 1.6f;                // blur of each octave's first level
  float input_blur = 0.5f;           // the blur the camera is assumed to have applied
  float contrast_threshold = 0.04f;  // on images scaled to 0..1, divided by the levels
  float edge_threshold = 10.0f;      // Lowe's r
  bool upsample = false;             // a first octave at twice the input size
  Doubling doubling = Doubling::bilinear;
  int max_octaves = 0;       // 0: as many as leave >= min_octave_size pixels
  int min_octave_size = 16;  // the smallest side an octave may have
  bool simd = true;          // false: the scalar twin (tests compare both)
  // Threads for the scale space, the extrema scan and the descriptors, the caller's
  // included (1: no threads are started). Threads change the time, never the result.
  int threads = 1;
};

struct Keypoint {
  float x = 0.0f;  // input pixels
  float y = 0.0f;
  float sigma = 0.0f;        // scale: blur of the keypoint's level, in input pixels
  float orientation = 0.0f;  // radians, [0, 2pi)
  float response = 0.0f;     // |DoG| at the refined extremum (0..1 image units)
  std::int16_t octave = 0;   // -1 for the upsampled octave
  std::int16_t level = 0;    // 1 .. levels_per_octave
};

using Descriptor = std::array<std::uint8_t, 128>;

// A single-channel view of caller-owned pixels; `stride` in elements per row.
template <typename T>
struct GreyView {
  const T* data = nullptr;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::size_t stride = 0;
};

struct SiftStats {
  std::size_t keypoints = 0;   // kept (== keypoints().size())
  std::size_t candidates = 0;  // extrema that passed refinement, before the budget
  bool truncated = false;      // the capacity was reached: only the strongest were kept
  int octaves = 0;
};

class Sift {
 public:
  // Images up to max_width x max_height; at most `capacity` keypoints (orientations count
  // one each) per image. Fails for zero sizes, nonsense options or sizes whose buffers
  // would not fit in memory.
  static expected<Sift, Error> create(std::uint32_t max_width, std::uint32_t max_height,
                                      std::size_t capacity, const SiftOptions& options = {});

  // Detects keypoints and computes their descriptors. `mask`, when given, has the image's
  // size (stride in bytes): keypoints are kept only on non-zero mask pixels. Results stay
  // valid until the next call. Allocates nothing.
  expected<SiftStats, Error> extract(GreyView<std::uint8_t> image,
                                     GreyView<std::uint8_t> mask = {}) noexcept;
  expected<SiftStats, Error> extract(GreyView<float> image,  // values 0..1
                                     GreyView<std::uint8_t> mask = {}) noexcept;

  [[nodiscard]] std::span<const Keypoint> keypoints() const noexcept {
    return {keypoints_.data(), count_};
  }
  [[nodiscard]] std::span<const Descriptor> descriptors() const noexcept {
    return {descriptors_.data(), count_};
  }
  [[nodiscard]] const SiftOptions& options() const noexcept { return options_; }
  [[nodiscard]] std::size_t capacity() const noexcept { return keypoints_.size(); }

 private:
  struct Octave {
    std::uint32_t width = 0;
    std::uint32_t height = 0;
    float* gauss = nullptr;  // levels_per_octave + 3 images, width * height each
    float* dog = nullptr;    // levels_per_octave + 2 images
  };
  struct Candidate {  // a keypoint with what its descriptor needs
    Keypoint kp;
    float ox = 0.0f;  // position in its octave's pixels
    float oy = 0.0f;
    float octave_sigma = 0.0f;  // scale in its octave's pixels
    int octave = 0;             // index into octaves_
  };

  // What one thread needs of its own: rows of scratch, and a keypoint heap of the full
  // capacity (merged into lane 0's once every lane is done).
  struct Lane {
    std::vector<float> line;          // a padded blur row, an upsampled row, extrema rows
    std::vector<std::uint8_t> flags;  // one row's extrema
    std::vector<float> gradient;      // one window row's gradient magnitudes and directions
    std::vector<Candidate> heap;      // the strongest candidates this lane found
    std::size_t count = 0;            // in heap
    std::size_t passed = 0;           // candidates found, before the budget
    bool truncated = false;           // the heap was full once
  };

  Sift(std::uint32_t max_width, std::uint32_t max_height, std::size_t capacity,
       const SiftOptions& options);
  template <typename T>
  expected<SiftStats, Error> load_and_run(GreyView<T> image, float scale,
                                          GreyView<std::uint8_t> mask) noexcept;
  expected<SiftStats, Error> run(GreyView<std::uint8_t> mask) noexcept;
  // body(task, lane) for every task in [0, count), on the pool's threads when there are any.
  template <typename Body>
  void parallel(std::size_t count, Body& body) noexcept;
  // Rows [0, rows) of an image `width` wide in bands, body(y0, y1, lane) per band.
  template <typename Body>
  void parallel_rows(std::uint32_t rows, std::uint32_t width, Body&& body) noexcept;
  void upsample() noexcept;
  void build_octaves() noexcept;
  void find_candidates(GreyView<std::uint8_t> mask) noexcept;
  void scan(int octave, int layer, int y0, int y1, GreyView<std::uint8_t> mask,
            Lane& lane) noexcept;
  void add_orientations(const Candidate& cand, int cx, int cy, Lane& lane) noexcept;
  static void push(Lane& lane, const Candidate& c) noexcept;
  void keep_strongest() noexcept;
  void describe() noexcept;
  void describe_one(const Candidate& cand, Descriptor& out, Lane& lane) const noexcept;

  SiftOptions options_;
  std::uint32_t max_width_;
  std::uint32_t max_height_;
  std::uint32_t width_ = 0;  // of the current image
  std::uint32_t height_ = 0;
  int octave_count_ = 0;
  int first_octave_ = 0;  // -1 when upsampling
  std::vector<Octave> octaves_;
  std::vector<float> pixels_;   // every octave's images
  std::vector<float> scratch_;  // the blur's intermediate image
  std::vector<float> kernels_;  // per level, the incremental Gaussian's taps
  std::vector<int> kernel_radius_;
  std::vector<Lane> lanes_;           // lanes_[0] is the caller's; its heap holds the result
  std::unique_ptr<WorkerPool> pool_;  // none for one thread
  bool truncated_ = false;
  std::size_t passed_ = 0;
  std::vector<Keypoint> keypoints_;
  std::vector<Descriptor> descriptors_;
  std::size_t count_ = 0;
};

}  // namespace lfr::recog
