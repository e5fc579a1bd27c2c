#include "lfr/recog/match/descriptor_database.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>

namespace lfr::recog {

namespace {

// GCC vector extensions: the same source is SSE2 on x86-64 and NEON on aarch64.
typedef std::uint8_t u8x16 __attribute__((vector_size(16)));
typedef std::int16_t i16x8 __attribute__((vector_size(16)));
typedef std::int32_t i32x4 __attribute__((vector_size(16)));
typedef std::uint32_t u32x4 __attribute__((vector_size(16)));

constexpr std::size_t kBytes = std::tuple_size_v<Descriptor>;
constexpr std::size_t kChunks = kBytes / 16;
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

u8x16 load16(const std::uint8_t* p) noexcept {
  u8x16 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// Zero-extends the low and high eight bytes to int16 lanes (punpck{l,h}bw / zip{1,2}).
void widen(u8x16 v, i16x8& lo, i16x8& hi) noexcept {
  const u8x16 z{};
  if constexpr (std::endian::native == std::endian::little) {
    lo = std::bit_cast<i16x8>(
        __builtin_shufflevector(v, z, 0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23));
    hi = std::bit_cast<i16x8>(__builtin_shufflevector(v, z, 8, 24, 9, 25, 10, 26, 11, 27, 12, 28,
                                                      13, 29, 14, 30, 15, 31));
  } else {
    lo = std::bit_cast<i16x8>(
        __builtin_shufflevector(z, v, 0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23));
    hi = std::bit_cast<i16x8>(__builtin_shufflevector(z, v, 8, 24, 9, 25, 10, 26, 11, 27, 12, 28,
                                                      13, 29, 14, 30, 15, 31));
  }
}

// a[0] b[0] + a[1] b[1], a[2] b[2] + a[3] b[3], ... for lanes whose products are
// non-negative and at most 255^2 (widened bytes, or a difference times itself).
i32x4 dot_pairs(i16x8 a, i16x8 b) noexcept {
#if defined(__SSE2__)
  // pmaddwd does it in one instruction; GCC does not find it from generic vector code.
  return __builtin_ia32_pmaddwd128(a, b);
#else
  // Such a product fits an unsigned 16-bit lane (with wrapping, signs cancel in d * d); a
  // pair's sum needs 32 bits, so each 32-bit lane adds its two halves.
  typedef std::uint16_t u16x8 __attribute__((vector_size(16)));
  const auto q = std::bit_cast<u32x4>(std::bit_cast<u16x8>(a) * std::bit_cast<u16x8>(b));
  return std::bit_cast<i32x4>((q & 0xffffu) + (q >> 16));
#endif
}

// The four vectors' lane sums, as one vector.
i32x4 sum4(i32x4 a0, i32x4 a1, i32x4 a2, i32x4 a3) noexcept {
  const i32x4 t0 =
      __builtin_shufflevector(a0, a1, 0, 4, 1, 5) + __builtin_shufflevector(a0, a1, 2, 6, 3, 7);
  const i32x4 t1 =
      __builtin_shufflevector(a2, a3, 0, 4, 1, 5) + __builtin_shufflevector(a2, a3, 2, 6, 3, 7);
  return __builtin_shufflevector(t0, t1, 0, 1, 4, 5) + __builtin_shufflevector(t0, t1, 2, 3, 6, 7);
}

// A query descriptor zero-extended to int16 once, so that each database row is widened once
// for all the queries of a block.
struct WideQuery {
  i16x8 v[2 * kChunks];
};

// Queries searched together (one lane each): each row is loaded and widened once per block,
// not once per query, and the block's accumulators still fit SSE2's 16 vector registers.
constexpr std::size_t kBlock = 4;

void widen_query(const Descriptor& d, WideQuery& w) noexcept {
  for (std::size_t c = 0; c < kChunks; ++c) {
    widen(load16(d.data() + 16 * c), w.v[2 * c], w.v[2 * c + 1]);
  }
}

// The block's dot products with one row. |q - r|^2 = |q|^2 + |r|^2 - 2 q.r, exactly, in
// integers: one multiply-add per eight bytes instead of a subtraction and a multiply-add.
i32x4 dots(const WideQuery* q, const std::uint8_t* row) noexcept {
  static_assert(kBlock == 4);
  // Named accumulators, each added to at once: with an array and unrolling pragmas GCC 12
  // computed every product first and spilled them to the stack (three times slower).
  i32x4 a0{};
  i32x4 a1{};
  i32x4 a2{};
  i32x4 a3{};
  for (std::size_t c = 0; c < kChunks; ++c) {
    i16x8 lo;
    i16x8 hi;
    widen(load16(row + 16 * c), lo, hi);
    a0 += dot_pairs(lo, q[0].v[2 * c]);
    a0 += dot_pairs(hi, q[0].v[2 * c + 1]);
    a1 += dot_pairs(lo, q[1].v[2 * c]);
    a1 += dot_pairs(hi, q[1].v[2 * c + 1]);
    a2 += dot_pairs(lo, q[2].v[2 * c]);
    a2 += dot_pairs(hi, q[2].v[2 * c + 1]);
    a3 += dot_pairs(lo, q[3].v[2 * c]);
    a3 += dot_pairs(hi, q[3].v[2 * c + 1]);
  }
  return sum4(a0, a1, a2, a3);
}

struct NearestTwo {
  std::uint32_t best = kNone;
  std::uint32_t second = kNone;  // the second nearest of all
  std::uint32_t other = kNone;   // the nearest of a class other than the best's
  std::uint32_t entry = 0;
  std::uint32_t best_class = kNone;
};

// A tie with the best becomes the second (ratio 1: rejected), and the first entry found,
// the lowest index, stays the best. When the best changes class, the old best is the
// nearest of every other class (it was the nearest of all), so `other` stays exact.
void keep(NearestTwo& n, std::uint32_t d, std::uint32_t entry, std::uint32_t klass) noexcept {
  if (d < n.best) {
    if (klass != n.best_class) {
      n.other = n.best;
    }
    n.second = n.best;
    n.best = d;
    n.entry = entry;
    n.best_class = klass;
    return;
  }
  n.second = std::min(n.second, d);
  if (klass != n.best_class) {
    n.other = std::min(n.other, d);
  }
}

std::uint32_t norm(const std::uint8_t* d) noexcept {
  std::uint32_t s = 0;
  for (std::size_t i = 0; i < kBytes; ++i) {
    s += std::uint32_t{d[i]} * d[i];
  }
  return s;
}

unsigned circular_distance(unsigned a, unsigned b) noexcept {
  const unsigned d = (a > b ? a - b : b - a) % 360u;
  return std::min(d, 360u - d);
}

}  // namespace

std::uint32_t squared_distance(const std::uint8_t* a, const std::uint8_t* b) noexcept {
  i32x4 acc{};
  for (std::size_t c = 0; c < kChunks; ++c) {
    i16x8 alo;
    i16x8 ahi;
    i16x8 blo;
    i16x8 bhi;
    widen(load16(a + 16 * c), alo, ahi);
    widen(load16(b + 16 * c), blo, bhi);
    const i16x8 dlo = alo - blo;
    const i16x8 dhi = ahi - bhi;
    acc += dot_pairs(dlo, dlo) + dot_pairs(dhi, dhi);
  }
  return static_cast<std::uint32_t>(acc[0] + acc[1] + acc[2] + acc[3]);
}

std::uint32_t squared_distance_scalar(const std::uint8_t* a, const std::uint8_t* b) noexcept {
  std::uint32_t s = 0;
  for (std::size_t i = 0; i < kBytes; ++i) {
    const int d = int{a[i]} - int{b[i]};
    s += static_cast<std::uint32_t>(d * d);
  }
  return s;
}

expected<DescriptorDatabase, Error> DescriptorDatabase::build(
    std::span<const TrainingFeature> features, std::span<const ViewExtent> extents) {
  if (features.empty() || features.size() >= kNone) {
    return unexpected(Error::invalid_input);
  }
  for (const auto& f : features) {
    if (f.yaw >= 360 || !std::isfinite(f.keypoint.x) || !std::isfinite(f.keypoint.y) ||
        !(f.keypoint.sigma > 0.0f) || !std::isfinite(f.keypoint.sigma) ||
        !std::isfinite(f.keypoint.orientation)) {
      return unexpected(Error::invalid_input);
    }
  }
  std::vector<std::uint32_t> order(features.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    const auto& fa = features[a];
    const auto& fb = features[b];
    return fa.class_id < fb.class_id || (fa.class_id == fb.class_id && fa.view_id < fb.view_id);
  });

  DescriptorDatabase db;
  const std::size_t n = features.size();
  db.rows_.resize(n);
  db.norm_.resize(n);
  db.entry_view_.resize(n);
  db.x_.resize(n);
  db.y_.resize(n);
  db.sigma_.resize(n);
  db.orientation_.resize(n);
  db.response_.resize(n);
  db.octave_.resize(n);
  db.level_.resize(n);
  db.point_.resize(n);
  db.has_point_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const TrainingFeature& f = features[order[i]];
    const bool new_view = db.view_class_.empty() || db.view_class_.back() != f.class_id ||
                          db.view_id_.back() != f.view_id;
    if (new_view) {
      if (db.class_ids_.empty() || db.class_ids_.back() != f.class_id) {
        db.class_ids_.push_back(f.class_id);
        db.class_view_begin_.push_back(static_cast<std::uint32_t>(db.view_class_.size()));
      }
      db.view_class_.push_back(f.class_id);
      db.view_id_.push_back(f.view_id);
      db.view_yaw_.push_back(f.yaw);
      db.view_begin_.push_back(static_cast<std::uint32_t>(i));
    } else if (db.view_yaw_.back() != f.yaw) {
      return unexpected(Error::invalid_input);
    }
    db.rows_[i].bytes = f.descriptor;
    db.norm_[i] = static_cast<std::int32_t>(norm(f.descriptor.data()));
    db.entry_view_[i] = static_cast<std::uint32_t>(db.view_class_.size() - 1);
    db.x_[i] = f.keypoint.x;
    db.y_[i] = f.keypoint.y;
    db.sigma_[i] = f.keypoint.sigma;
    db.orientation_[i] = f.keypoint.orientation;
    db.response_[i] = f.keypoint.response;
    db.octave_[i] = f.keypoint.octave;
    db.level_[i] = f.keypoint.level;
    db.point_[i] = f.point;
    db.has_point_[i] = f.has_point ? 1 : 0;
  }
  db.view_begin_.push_back(static_cast<std::uint32_t>(n));
  db.class_view_begin_.push_back(static_cast<std::uint32_t>(db.view_class_.size()));

  const std::size_t views = db.view_class_.size();
  db.view_width_.assign(views, 0.0f);
  db.view_height_.assign(views, 0.0f);
  db.view_centre_x_.assign(views, 0.0f);
  db.view_centre_y_.assign(views, 0.0f);
  db.view_size_.assign(views, 0.0f);
  for (std::uint32_t v = 0; v < views; ++v) {
    float lo_x = std::numeric_limits<float>::max();
    float lo_y = lo_x;
    float hi_x = std::numeric_limits<float>::lowest();
    float hi_y = hi_x;
    for (std::uint32_t i = db.view_begin_[v]; i < db.view_begin_[v + 1]; ++i) {
      lo_x = std::min(lo_x, db.x_[i]);
      hi_x = std::max(hi_x, db.x_[i]);
      lo_y = std::min(lo_y, db.y_[i]);
      hi_y = std::max(hi_y, db.y_[i]);
    }
    db.view_width_[v] = std::max(1.0f, hi_x - lo_x + 1.0f);
    db.view_height_[v] = std::max(1.0f, hi_y - lo_y + 1.0f);
    db.view_centre_x_[v] = 0.5f * (lo_x + hi_x);
    db.view_centre_y_[v] = 0.5f * (lo_y + hi_y);
  }
  for (const ViewExtent& e : extents) {
    if (!(e.width > 0.0f) || !(e.height > 0.0f) || !std::isfinite(e.width) ||
        !std::isfinite(e.height)) {
      return unexpected(Error::invalid_input);
    }
    const std::uint32_t c = db.class_index(e.class_id);
    if (c == kNone) {
      continue;  // a view without keypoints has no entries
    }
    for (std::uint32_t v = db.class_view_begin_[c]; v < db.class_view_begin_[c + 1]; ++v) {
      if (db.view_id_[v] == e.view_id) {
        db.view_width_[v] = e.width;
        db.view_height_[v] = e.height;
        // Pixel centres are at integer coordinates, so the image's centre is at (w-1)/2.
        db.view_centre_x_[v] = 0.5f * (e.width - 1.0f);
        db.view_centre_y_[v] = 0.5f * (e.height - 1.0f);
      }
    }
  }
  for (std::size_t v = 0; v < views; ++v) {
    db.view_size_[v] = std::max(db.view_width_[v], db.view_height_[v]);
  }
  db.selected_.assign(views, 0);
  db.ranges_.resize(views);
  return db;
}

Keypoint DescriptorDatabase::keypoint(std::size_t entry) const noexcept {
  Keypoint k;
  k.x = x_[entry];
  k.y = y_[entry];
  k.sigma = sigma_[entry];
  k.orientation = orientation_[entry];
  k.response = response_[entry];
  k.octave = octave_[entry];
  k.level = level_[entry];
  return k;
}

ViewExtent DescriptorDatabase::view_extent(std::uint32_t view) const noexcept {
  return {view_class_[view], view_id_[view], view_width_[view], view_height_[view]};
}

std::uint32_t DescriptorDatabase::class_index(std::uint16_t class_id) const noexcept {
  const auto it = std::lower_bound(class_ids_.begin(), class_ids_.end(), class_id);
  if (it == class_ids_.end() || *it != class_id) {
    return kNone;
  }
  return static_cast<std::uint32_t>(it - class_ids_.begin());
}

std::array<std::size_t, 2> DescriptorDatabase::class_range(std::uint16_t class_id) const noexcept {
  const std::uint32_t c = class_index(class_id);
  if (c == kNone) {
    return {0, 0};
  }
  return {view_begin_[class_view_begin_[c]], view_begin_[class_view_begin_[c + 1]]};
}

void DescriptorDatabase::select_class(std::uint32_t class_index) noexcept {
  for (std::uint32_t v = class_view_begin_[class_index]; v < class_view_begin_[class_index + 1];
       ++v) {
    selected_[v] = 1;
  }
}

std::size_t DescriptorDatabase::match(std::span<const Descriptor> query,
                                      std::span<const std::uint16_t> classes, float ratio,
                                      std::span<Match> out) noexcept {
  std::fill(selected_.begin(), selected_.end(), static_cast<std::uint8_t>(classes.empty()));
  for (const std::uint16_t id : classes) {
    const std::uint32_t c = class_index(id);
    if (c != kNone) {
      select_class(c);
    }
  }
  return search(query, ratio, out);
}

std::size_t DescriptorDatabase::match_within(std::span<const Descriptor> query,
                                             std::span<const ClassWindow> windows, float ratio,
                                             std::span<Match> out) noexcept {
  std::fill(selected_.begin(), selected_.end(), static_cast<std::uint8_t>(windows.empty()));
  for (const ClassWindow& w : windows) {
    const std::uint32_t c = class_index(w.class_id);
    if (c == kNone) {
      continue;
    }
    for (std::uint32_t v = class_view_begin_[c]; v < class_view_begin_[c + 1]; ++v) {
      if (w.window_deg >= 180 || circular_distance(view_yaw_[v], w.yaw) <= w.window_deg) {
        selected_[v] = 1;
      }
    }
  }
  return search(query, ratio, out);
}

std::size_t DescriptorDatabase::search(std::span<const Descriptor> query, float ratio,
                                       std::span<Match> out) noexcept {
  // Selected views become runs of entries; neighbours merge, so "all" is a single run.
  range_count_ = 0;
  for (std::size_t v = 0; v < selected_.size(); ++v) {
    if (selected_[v] == 0) {
      continue;
    }
    if (range_count_ > 0 && ranges_[range_count_ - 1].end == view_begin_[v]) {
      ranges_[range_count_ - 1].end = view_begin_[v + 1];
    } else {
      ranges_[range_count_++] = {view_begin_[v], view_begin_[v + 1]};
    }
  }
  const std::span<const Range> ranges(ranges_.data(), range_count_);
  // Lowe's second neighbour comes from another class when there is one to search (with
  // several views of one object, the nearest and second nearest are often the same feature
  // seen twice); with a single class, it is the second nearest of all.
  std::uint32_t first_class = kNone;
  bool several_classes = false;
  for (std::size_t v = 0; v < selected_.size() && !several_classes; ++v) {
    if (selected_[v] != 0 && view_begin_[v] < view_begin_[v + 1]) {
      const std::uint32_t c = view_class_[v];
      several_classes = first_class != kNone && c != first_class;
      first_class = c;
    }
  }
  const auto second_of = [several_classes](const NearestTwo& n) {
    return several_classes ? n.other : n.second;
  };
  // Squared distances are integers below 2^24, exact in float.
  const float ratio2 = ratio * ratio;
  std::size_t written = 0;
  WideQuery wide[kBlock];
  for (std::size_t first = 0; first < query.size() && written < out.size(); first += kBlock) {
    const std::size_t count = std::min(kBlock, query.size() - first);
    NearestTwo near[kBlock];
    if (kernel_ == DistanceKernel::simd) {
      // A short last block repeats its last query; the extra results are ignored.
      i32x4 query_norm{};
      for (std::size_t k = 0; k < kBlock; ++k) {
        const Descriptor& q = query[first + std::min(k, count - 1)];
        widen_query(q, wide[k]);
        query_norm[k] = static_cast<std::int32_t>(norm(q.data()));
      }
      // Each lane's second so far: most rows are farther than it for every query of the
      // block, and one vector comparison skips them.
      i32x4 second = i32x4{} + std::numeric_limits<std::int32_t>::max();
      for (const Range r : ranges) {
        for (std::uint32_t e = r.begin; e < r.end; ++e) {
          const i32x4 dist = query_norm + norm_[e] - 2 * dots(wide, rows_[e].bytes.data());
          const auto closer = std::bit_cast<std::array<std::uint64_t, 2>>(dist < second);
          if ((closer[0] | closer[1]) == 0) {
            continue;
          }
          const std::uint32_t klass = view_class_[entry_view_[e]];
          for (std::size_t k = 0; k < kBlock; ++k) {
            keep(near[k], static_cast<std::uint32_t>(dist[k]), e, klass);
            second[k] = static_cast<std::int32_t>(std::min<std::uint32_t>(
                second_of(near[k]), std::numeric_limits<std::int32_t>::max()));
          }
        }
      }
    } else {
      for (const Range r : ranges) {
        for (std::uint32_t e = r.begin; e < r.end; ++e) {
          const std::uint32_t klass = view_class_[entry_view_[e]];
          for (std::size_t k = 0; k < count; ++k) {
            keep(near[k], squared_distance_scalar(query[first + k].data(), rows_[e].bytes.data()),
                 e, klass);
          }
        }
      }
    }
    for (std::size_t k = 0; k < count && written < out.size(); ++k) {
      const NearestTwo& m = near[k];
      const std::uint32_t d2 = second_of(m);
      if (d2 != kNone && static_cast<float>(m.best) < ratio2 * static_cast<float>(d2)) {
        out[written++] = {static_cast<std::uint32_t>(first + k), m.entry, m.best, d2};
      }
    }
  }
  return written;
}

}  // namespace lfr::recog
