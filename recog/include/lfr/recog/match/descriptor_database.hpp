#pragma once
// The main stage's training descriptors, laid out for exact nearest-two search. Entries are
// sorted by class, then view, then their order at build(); each class and each training view
// is a contiguous [begin, end) run, so trimming the search to the pre-stage's candidate
// classes (and, where the pre-stage knows it, to a yaw window around its coarse pose) is a
// short list of runs, not a filter inside the loop. Descriptors are contiguous 128-byte rows,
// 32-byte aligned; keypoint data is structure-of-arrays, read only by verification.
//
// The search is exact (every searched entry is compared): at the sizes the trimmed stage
// sees (a few candidate classes, thousands of entries) an approximate index would not pay for
// its misses. The distance kernel exists twice: a SIMD path written with GCC vector
// extensions (SSE2 on x86-64 baseline, NEON on aarch64) and a scalar twin; both give the
// same integers, which the tests check.
//
// Lowe's ratio test takes as second neighbour the nearest entry of a class other than the
// nearest's, among all searched classes (Lowe 2004, section 7.1): with several training
// views of one object, the nearest and second nearest are often the same physical feature
// seen twice, and a plain second would reject exactly the reliable matches. A feature that
// looks alike in two candidate classes is still ambiguous and dropped. When only one class
// is searched, the second is the second nearest of all (the single-image ratio test).
//
// Buffers are sized at build(); match() allocates nothing. One caller at a time (match()
// uses the database's scratch).

#include <array>
#include <cstddef>
#include <cstdint>
#include <glm/vec3.hpp>
#include <span>
#include <vector>

#include "lfr/platform/expected.hpp"
#include "lfr/recog/error.hpp"
#include "lfr/recog/sift/sift.hpp"

namespace lfr::recog {

// One training keypoint with its descriptor. The yaw is the training view's (all entries of
// one class and view must agree on it); it matters only to match_within().
struct TrainingFeature {
  std::uint16_t class_id = 0;
  std::uint16_t view_id = 0;  // e.g. the view's index within its class
  std::uint16_t yaw = 0;      // degrees, [0, 360)
  Keypoint keypoint;
  Descriptor descriptor{};
  glm::vec3 point{0.0f};  // model coordinates, valid when has_point (light-field views: PnP)
  bool has_point = false;
};

// A training view's image size, which sets the location bins and residual thresholds of
// pose verification. A view without one gets the bounding box of its keypoints.
struct ViewExtent {
  std::uint16_t class_id = 0;
  std::uint16_t view_id = 0;
  float width = 0.0f;  // pixels
  float height = 0.0f;
};

// A query descriptor's nearest database entry that passed the ratio test.
struct Match {
  std::uint32_t query = 0;   // index into the query descriptors
  std::uint32_t entry = 0;   // database entry index
  std::uint32_t best = 0;    // squared distance to `entry`
  std::uint32_t second = 0;  // squared distance to the second neighbour (see match())
};

// Searches class_id only among its views whose yaw lies within +-window_deg of yaw
// (circular degrees; window_deg >= 180 takes all of the class's views).
struct ClassWindow {
  std::uint16_t class_id = 0;
  std::uint16_t yaw = 0;
  std::uint16_t window_deg = 360;
};

enum class DistanceKernel : std::uint8_t { simd, scalar };

// Squared Euclidean distance between two 128-byte descriptors (at most 128 * 255^2).
[[nodiscard]] std::uint32_t squared_distance(const std::uint8_t* a, const std::uint8_t* b) noexcept;
[[nodiscard]] std::uint32_t squared_distance_scalar(const std::uint8_t* a,
                                                    const std::uint8_t* b) noexcept;

class DescriptorDatabase {
 public:
  // Fails for no features, more than 2^32 - 1 of them, a yaw >= 360, entries of one view
  // with different yaws, or a non-positive extent.
  static expected<DescriptorDatabase, Error> build(std::span<const TrainingFeature> features,
                                                   std::span<const ViewExtent> extents = {});

  // For each query descriptor, its nearest entry among the given classes (empty: all;
  // unknown ids are ignored, repeated ones count once), kept when best < ratio^2 * second
  // (squared distances; Lowe's d1/d2 < ratio; the second as above). A query with no second
  // (one searched entry) has no match. Matches are written in query order, at most out.size();
  // returns how many.
  std::size_t match(std::span<const Descriptor> query, std::span<const std::uint16_t> classes,
                    float ratio, std::span<Match> out) noexcept;
  // As match(), restricted per class to a yaw window; classes without a window are not
  // searched (an empty list searches everything).
  std::size_t match_within(std::span<const Descriptor> query, std::span<const ClassWindow> windows,
                           float ratio, std::span<Match> out) noexcept;

  // The SIMD path (default) or its scalar twin, for tests and benchmarks.
  void set_kernel(DistanceKernel kernel) noexcept { kernel_ = kernel; }
  [[nodiscard]] DistanceKernel kernel() const noexcept { return kernel_; }

  // Entries.
  [[nodiscard]] std::size_t size() const noexcept { return entry_view_.size(); }
  [[nodiscard]] std::uint16_t class_of(std::size_t entry) const noexcept {
    return view_class_[entry_view_[entry]];
  }
  [[nodiscard]] std::uint16_t view_id_of(std::size_t entry) const noexcept {
    return view_id_[entry_view_[entry]];
  }
  [[nodiscard]] std::uint16_t yaw_of(std::size_t entry) const noexcept {
    return view_yaw_[entry_view_[entry]];
  }
  // Index of the entry's training view, 0 .. views() - 1.
  [[nodiscard]] std::uint32_t view_of(std::size_t entry) const noexcept {
    return entry_view_[entry];
  }
  [[nodiscard]] Keypoint keypoint(std::size_t entry) const noexcept;
  [[nodiscard]] float x(std::size_t entry) const noexcept { return x_[entry]; }
  [[nodiscard]] float y(std::size_t entry) const noexcept { return y_[entry]; }
  [[nodiscard]] float sigma(std::size_t entry) const noexcept { return sigma_[entry]; }
  [[nodiscard]] float orientation(std::size_t entry) const noexcept { return orientation_[entry]; }
  [[nodiscard]] bool has_point(std::size_t entry) const noexcept { return has_point_[entry] != 0; }
  [[nodiscard]] glm::vec3 point3d(std::size_t entry) const noexcept { return point_[entry]; }
  // 128 bytes, 32-byte aligned.
  [[nodiscard]] const std::uint8_t* descriptor(std::size_t entry) const noexcept {
    return rows_[entry].bytes.data();
  }

  // Classes, ascending ids, and their entry runs.
  [[nodiscard]] std::span<const std::uint16_t> classes() const noexcept { return class_ids_; }
  // The class's entries [first, second); empty for an unknown id.
  [[nodiscard]] std::array<std::size_t, 2> class_range(std::uint16_t class_id) const noexcept;

  // Training views, sorted by class then view id.
  [[nodiscard]] std::size_t views() const noexcept { return view_class_.size(); }
  [[nodiscard]] std::uint16_t view_class(std::uint32_t view) const noexcept {
    return view_class_[view];
  }
  [[nodiscard]] std::uint16_t view_id(std::uint32_t view) const noexcept { return view_id_[view]; }
  [[nodiscard]] std::uint16_t view_yaw(std::uint32_t view) const noexcept {
    return view_yaw_[view];
  }
  [[nodiscard]] ViewExtent view_extent(std::uint32_t view) const noexcept;
  // The reference point whose position pose clustering predicts: the view image's centre.
  [[nodiscard]] std::array<float, 2> view_centre(std::uint32_t view) const noexcept {
    return {view_centre_x_[view], view_centre_y_[view]};
  }
  [[nodiscard]] float view_size(std::uint32_t view) const noexcept {  // the larger side
    return view_size_[view];
  }

 private:
  struct alignas(32) Row {
    Descriptor bytes;
  };
  struct Range {
    std::uint32_t begin;
    std::uint32_t end;
  };

  [[nodiscard]] std::uint32_t class_index(std::uint16_t class_id) const noexcept;
  void select_class(std::uint32_t class_index) noexcept;
  std::size_t search(std::span<const Descriptor> query, float ratio, std::span<Match> out) noexcept;

  std::vector<Row> rows_;
  std::vector<std::int32_t>
      norm_;  // |row|^2, for the SIMD path's |q - r|^2 = |q|^2 + |r|^2 - 2 q.r
  // Entries, structure of arrays.
  std::vector<std::uint32_t> entry_view_;
  std::vector<float> x_;
  std::vector<float> y_;
  std::vector<float> sigma_;
  std::vector<float> orientation_;
  std::vector<float> response_;
  std::vector<std::int16_t> octave_;
  std::vector<std::int16_t> level_;
  std::vector<glm::vec3> point_;
  std::vector<std::uint8_t> has_point_;
  // Views.
  std::vector<std::uint16_t> view_class_;
  std::vector<std::uint16_t> view_id_;
  std::vector<std::uint16_t> view_yaw_;
  std::vector<std::uint32_t> view_begin_;  // views() + 1 offsets into the entries
  std::vector<float> view_width_;
  std::vector<float> view_height_;
  std::vector<float> view_centre_x_;
  std::vector<float> view_centre_y_;
  std::vector<float> view_size_;
  // Classes.
  std::vector<std::uint16_t> class_ids_;
  std::vector<std::uint32_t> class_view_begin_;  // classes() + 1 offsets into the views
  // Scratch for match(): which views are searched, and their merged runs.
  std::vector<std::uint8_t> selected_;
  std::vector<Range> ranges_;
  std::size_t range_count_ = 0;
  DistanceKernel kernel_ = DistanceKernel::simd;
};

}  // namespace lfr::recog
