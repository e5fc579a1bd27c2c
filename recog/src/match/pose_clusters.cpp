#include "lfr/recog/match/pose_clusters.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>

namespace lfr::recog {

namespace {

constexpr int kAngleBins = 12;  // 30 degrees, Lowe's
constexpr float kFullTurn = 2.0f * std::numbers::pi_v<float>;
constexpr float kAngleBin = kFullTurn / kAngleBins;
constexpr std::size_t kVotesPerMatch = 16;  // two bins in each of four dimensions
// Beyond these a match's implied pose is nonsense (a scale ratio of 2^20, a predicted centre
// tens of thousands of bins away); such a match casts no vote.
constexpr float kMaxLog2Scale = 20.0f;
constexpr float kMaxLocationBin = 30000.0f;

enum MatchState : std::uint8_t { match_free = 0, match_in_fit = 1, match_claimed = 2 };

float wrap_two_pi(float a) noexcept {
  a = std::fmod(a, kFullTurn);
  return a < 0.0f ? a + kFullTurn : a;
}

// (-pi, pi]
float wrap_pi(float a) noexcept {
  a = wrap_two_pi(a);
  return a > std::numbers::pi_v<float> ? a - kFullTurn : a;
}

std::uint64_t hash(std::uint32_t view, std::int16_t x, std::int16_t y, std::int8_t scale,
                   std::uint8_t angle) noexcept {
  std::uint64_t h = view;
  h = h * 0x9E3779B97F4A7C15ull + static_cast<std::uint16_t>(x);
  h = h * 0x9E3779B97F4A7C15ull + static_cast<std::uint16_t>(y);
  h = h * 0x9E3779B97F4A7C15ull + static_cast<std::uint8_t>(scale);
  h = h * 0x9E3779B97F4A7C15ull + angle;
  return h ^ (h >> 31);
}

}  // namespace

struct PoseClusters::Fit {
  Affine a{};
  float log2_scale = 0.0f;  // of sqrt(det): the area's scale, what keypoint scales follow
  float angle = 0.0f;       // of the nearest similarity
  float scale = 1.0f;
};

Similarity nearest_similarity(const Affine& a) noexcept {
  // The least-squares similarity [p -q; q p] to the linear part.
  const float p = 0.5f * (a[0] + a[4]);
  const float q = 0.5f * (a[3] - a[1]);
  return {std::sqrt(p * p + q * q), std::atan2(q, p), a[2], a[5]};
}

PoseClusters::PoseClusters(const PoseClusterOptions& options, const PoseClusterCapacity& capacity)
    : options_(options), capacity_(capacity) {
  const std::size_t n = capacity.max_matches;
  const std::size_t votes = kVotesPerMatch * n;
  // At most half full, so probes stay short and an empty slot always exists.
  table_.resize(std::bit_ceil(2 * votes));
  for (auto& s : table_) {
    s = {{0, 0, 0, 0, 0}, 0, 0};
  }
  used_.resize(votes);
  vote_bin_.resize(votes);
  vote_match_.resize(votes);
  bin_offset_.resize(votes + 1);
  members_.resize(votes);
  candidates_.resize(votes);
  pose_.resize(n);
  match_view_.resize(n);
  state_.resize(n);
  work_.resize(n);
  inliers_.resize(n);
  weight_.resize(n);
}

expected<PoseClusters, Error> PoseClusters::create(const PoseClusterOptions& o,
                                                   const PoseClusterCapacity& c) {
  const bool sizes_ok =
      c.max_matches > 0 && c.max_matches <= (std::size_t{1} << 22) && c.max_clusters > 0;
  const bool options_ok =
      o.min_cluster >= 3 && o.min_inliers >= 3 && o.location_bin_fraction > 0.0f &&
      o.residual_px >= 0.0f && o.residual_fraction >= 0.0f && o.max_angle_error_deg > 0.0f &&
      o.max_scale_error_octaves > 0.0f && o.min_scale > 0.0f && o.max_scale > o.min_scale &&
      o.max_anisotropy >= 1.0f && o.max_iterations > 0 && std::isfinite(o.location_bin_fraction) &&
      std::isfinite(o.residual_px) && std::isfinite(o.residual_fraction) &&
      std::isfinite(o.max_scale);
  if (!sizes_ok || !options_ok) {
    return unexpected(Error::invalid_input);
  }
  return PoseClusters(o, c);
}

std::uint32_t PoseClusters::insert(const BinKey& key) noexcept {
  const std::size_t mask = table_.size() - 1;
  std::size_t i = hash(key.view, key.x, key.y, key.scale, key.angle) & mask;
  while (table_[i].votes != 0 && !(table_[i].key == key)) {
    i = (i + 1) & mask;
  }
  Slot& s = table_[i];
  if (s.votes == 0) {
    s.key = key;
    s.bin = static_cast<std::uint32_t>(bin_count_);
    used_[bin_count_++] = static_cast<std::uint32_t>(i);
  }
  ++s.votes;
  return s.bin;
}

bool PoseClusters::fit(std::span<const std::uint32_t> members, Fit& out) const noexcept {
  if (members.size() < 3) {
    return false;
  }
  // Centred points keep the normal equations well conditioned; the translation follows
  // from the means.
  double mx = 0;
  double my = 0;
  double mu = 0;
  double mv = 0;
  for (const std::uint32_t i : members) {
    mx += pose_[i].tx;
    my += pose_[i].ty;
    mu += pose_[i].qx;
    mv += pose_[i].qy;
  }
  const double inv_n = 1.0 / static_cast<double>(members.size());
  mx *= inv_n;
  my *= inv_n;
  mu *= inv_n;
  mv *= inv_n;
  double sxx = 0;
  double sxy = 0;
  double syy = 0;
  double sxu = 0;
  double syu = 0;
  double sxv = 0;
  double syv = 0;
  for (const std::uint32_t i : members) {
    const double x = pose_[i].tx - mx;
    const double y = pose_[i].ty - my;
    const double u = pose_[i].qx - mu;
    const double v = pose_[i].qy - mv;
    sxx += x * x;
    sxy += x * y;
    syy += y * y;
    sxu += x * u;
    syu += y * u;
    sxv += x * v;
    syv += y * v;
  }
  const double det = sxx * syy - sxy * sxy;
  // Collinear (or coincident) training points leave the fit undetermined.
  if (!(det > 1e-6 * (sxx + syy) * (sxx + syy)) || !(sxx + syy > 1e-6)) {
    return false;
  }
  const double a0 = (syy * sxu - sxy * syu) / det;
  const double a1 = (sxx * syu - sxy * sxu) / det;
  const double a3 = (syy * sxv - sxy * syv) / det;
  const double a4 = (sxx * syv - sxy * sxv) / det;
  const double d = a0 * a4 - a1 * a3;
  if (!(d > 0.0)) {
    return false;  // a mirror image: no view of a rigid object
  }
  const double e = a0 * a0 + a1 * a1 + a3 * a3 + a4 * a4;
  const double s1 = std::sqrt(0.5 * (e + std::sqrt(std::max(0.0, e * e - 4.0 * d * d))));
  const double s2 = d / s1;
  if (s2 < options_.min_scale || s1 > options_.max_scale || s1 > options_.max_anisotropy * s2) {
    return false;
  }
  out.a = {
      static_cast<float>(a0), static_cast<float>(a1), static_cast<float>(mu - a0 * mx - a1 * my),
      static_cast<float>(a3), static_cast<float>(a4), static_cast<float>(mv - a3 * mx - a4 * my)};
  out.scale = static_cast<float>(std::sqrt(d));
  out.log2_scale = std::log2(out.scale);
  out.angle = nearest_similarity(out.a).angle;
  return true;
}

namespace {

float residual(const Affine& a, float x, float y, float u, float v) noexcept {
  return std::hypot(a[0] * x + a[1] * y + a[2] - u, a[3] * x + a[4] * y + a[5] - v);
}

}  // namespace

bool PoseClusters::agrees(std::uint32_t match, const Fit& f, float threshold) const noexcept {
  const Pose& p = pose_[match];
  constexpr float kDeg = std::numbers::pi_v<float> / 180.0f;
  return residual(f.a, p.tx, p.ty, p.qx, p.qy) <= threshold &&
         std::fabs(wrap_pi(p.angle - f.angle)) <= options_.max_angle_error_deg * kDeg &&
         std::fabs(p.log2_scale - f.log2_scale) <= options_.max_scale_error_octaves;
}

std::size_t PoseClusters::refine(std::size_t count, Fit& f, float view_size) noexcept {
  for (int iteration = 0; iteration < options_.max_iterations; ++iteration) {
    if (count < options_.min_inliers || !fit({work_.data(), count}, f)) {
      return 0;
    }
    const float threshold =
        std::max(options_.residual_px, options_.residual_fraction * view_size * f.scale);
    float worst = 0.0f;
    for (std::size_t k = 0; k < count; ++k) {
      const Pose& p = pose_[work_[k]];
      worst = std::max(worst, residual(f.a, p.tx, p.ty, p.qx, p.qy));
    }
    // Dropping only the worse half of the excess at a time keeps one gross outlier, which
    // drags the whole first fit, from taking good matches with it.
    const float cut = std::max(threshold, 0.5f * worst);
    std::size_t kept = 0;
    for (std::size_t k = 0; k < count; ++k) {
      const std::uint32_t i = work_[k];
      if (agrees(i, f, cut)) {
        work_[kept++] = i;
      } else {
        state_[i] = match_free;
      }
    }
    if (kept == count && worst <= threshold) {
      return count;
    }
    count = kept;
  }
  return 0;
}

// Every match votes for the two closest bins in each of the four pose dimensions.
std::size_t PoseClusters::cast_votes(std::span<const Keypoint> query,
                                     std::span<const Match> matches,
                                     const DescriptorDatabase& database) noexcept {
  const std::size_t n = matches.size();
  bin_count_ = 0;
  std::size_t votes = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Match& m = matches[i];
    const Keypoint& q = query[m.query];
    const std::uint32_t view = database.view_of(m.entry);
    const float ex = database.x(m.entry);
    const float ey = database.y(m.entry);
    state_[i] = match_free;
    match_view_[i] = view;
    const float ratio =
        m.second > 0 ? std::sqrt(static_cast<float>(m.best) / static_cast<float>(m.second)) : 1.0f;
    weight_[i] = 1.0f - std::min(ratio, 1.0f);
    const float scale = q.sigma / database.sigma(m.entry);
    const float log2_scale = std::log2(scale);
    const float angle = wrap_two_pi(q.orientation - database.orientation(m.entry));
    pose_[i] = {log2_scale, angle, ex, ey, q.x, q.y};
    if (!(std::fabs(log2_scale) <= kMaxLog2Scale) || !std::isfinite(q.x) || !std::isfinite(q.y) ||
        !std::isfinite(angle)) {
      match_view_[i] = ~0u;  // no view: not even the top-down step takes it
      continue;
    }
    // Where the training view's centre lands under the match's similarity.
    const auto centre = database.view_centre(view);
    const float cx = centre[0] - ex;
    const float cy = centre[1] - ey;
    const float c = scale * std::cos(angle);
    const float s = scale * std::sin(angle);
    const float px = q.x + c * cx - s * cy;
    const float py = q.y + s * cx + c * cy;
    // Continuous bin coordinates; the two closest bins are floor(t - 0.5) and the next.
    const int s0 = static_cast<int>(std::floor(log2_scale - 0.5f));
    const int a0 = static_cast<int>(std::floor(angle / kAngleBin - 0.5f));
    for (int sb = s0; sb <= s0 + 1; ++sb) {
      const float width = options_.location_bin_fraction * database.view_size(view) *
                          std::exp2(static_cast<float>(sb) + 0.5f);
      const float bx = px / width - 0.5f;
      const float by = py / width - 0.5f;
      if (!(std::fabs(bx) < kMaxLocationBin) || !(std::fabs(by) < kMaxLocationBin)) {
        continue;
      }
      const int x0 = static_cast<int>(std::floor(bx));
      const int y0 = static_cast<int>(std::floor(by));
      for (int ab = a0; ab <= a0 + 1; ++ab) {
        const auto angle_bin = static_cast<std::uint8_t>((ab + kAngleBins) % kAngleBins);
        for (int xb = x0; xb <= x0 + 1; ++xb) {
          for (int yb = y0; yb <= y0 + 1; ++yb) {
            const BinKey key{view, static_cast<std::int16_t>(xb), static_cast<std::int16_t>(yb),
                             static_cast<std::int8_t>(sb), angle_bin};
            vote_bin_[votes] = insert(key);
            vote_match_[votes] = static_cast<std::uint32_t>(i);
            ++votes;
          }
        }
      }
    }
  }
  return votes;
}

// Each bin's members made contiguous; the bins with enough votes, most votes first.
std::size_t PoseClusters::order_bins(std::size_t votes) noexcept {
  // A counting sort of the votes by bin.
  bin_offset_[0] = 0;
  std::size_t candidate_count = 0;
  for (std::size_t b = 0; b < bin_count_; ++b) {
    const std::uint32_t v = table_[used_[b]].votes;
    bin_offset_[b + 1] = bin_offset_[b] + v;
    if (v >= options_.min_cluster) {
      candidates_[candidate_count++] = static_cast<std::uint32_t>(b);
    }
  }
  for (std::size_t k = 0; k < votes; ++k) {
    members_[bin_offset_[vote_bin_[k]]++] = vote_match_[k];
  }
  for (std::size_t b = bin_count_; b > 0; --b) {  // the increments moved each start to the end
    bin_offset_[b] = bin_offset_[b - 1];
  }
  bin_offset_[0] = 0;
  std::sort(candidates_.begin(), candidates_.begin() + static_cast<std::ptrdiff_t>(candidate_count),
            [&](std::uint32_t a, std::uint32_t b) {
              return bin_votes(a) > bin_votes(b) || (bin_votes(a) == bin_votes(b) && a < b);
            });
  return std::min(candidate_count, capacity_.max_clusters);
}

// The candidate bins verified, largest first: an affine fit refined over the bin's matches
// (and, top down, the view's other free matches); each match joins one hypothesis at most.
std::size_t PoseClusters::verify_bins(std::size_t candidate_count, std::size_t n,
                                      const DescriptorDatabase& database,
                                      std::span<PoseHypothesis> out) noexcept {
  inlier_count_ = 0;
  std::size_t written = 0;
  for (std::size_t k = 0; k < candidate_count && written < out.size(); ++k) {
    const std::uint32_t b = candidates_[k];
    const std::uint32_t view = table_[used_[b]].key.view;
    std::size_t count = 0;
    for (std::uint32_t j = bin_offset_[b]; j < bin_offset_[b + 1]; ++j) {
      const std::uint32_t i = members_[j];
      if (state_[i] == match_free) {
        state_[i] = match_in_fit;
        work_[count++] = i;
      }
    }
    const float view_size = database.view_size(view);
    Fit f;
    count = refine(count, f, view_size);
    if (count > 0 && options_.top_down) {
      const float threshold =
          std::max(options_.residual_px, options_.residual_fraction * view_size * f.scale);
      const std::size_t before = count;
      for (std::size_t i = 0; i < n; ++i) {
        if (state_[i] == match_free && match_view_[i] == view &&
            agrees(static_cast<std::uint32_t>(i), f, threshold)) {
          state_[i] = match_in_fit;
          work_[count++] = static_cast<std::uint32_t>(i);
        }
      }
      if (count > before) {
        count = refine(count, f, view_size);
      }
    }
    if (count == 0) {
      for (std::size_t i = 0; i < n; ++i) {  // the bin's members and top-down additions
        if (state_[i] == match_in_fit) {
          state_[i] = match_free;
        }
      }
      continue;
    }
    PoseHypothesis h;
    h.class_id = database.view_class(view);
    h.view_id = database.view_id(view);
    h.view = view;
    h.affine = f.a;
    h.inliers = static_cast<std::uint32_t>(count);
    h.votes = bin_votes(b);
    h.first_inlier = static_cast<std::uint32_t>(inlier_count_);
    double squares = 0;
    for (std::size_t j = 0; j < count; ++j) {
      const std::uint32_t i = work_[j];
      const Pose& p = pose_[i];
      const float r = residual(f.a, p.tx, p.ty, p.qx, p.qy);
      squares += double{r} * r;
      h.score += weight_[i];
      state_[i] = match_claimed;
      inliers_[inlier_count_++] = i;
    }
    h.rms_residual = static_cast<float>(std::sqrt(squares / static_cast<double>(count)));
    out[written++] = h;
  }
  return written;
}

expected<std::size_t, Error> PoseClusters::verify(std::span<const Keypoint> query,
                                                  std::span<const Match> matches,
                                                  const DescriptorDatabase& database,
                                                  std::span<PoseHypothesis> out) noexcept {
  const std::size_t n = matches.size();
  if (n > capacity_.max_matches) {
    return unexpected(Error::capacity_exceeded);
  }
  for (const Match& m : matches) {
    if (m.query >= query.size() || m.entry >= database.size()) {
      return unexpected(Error::invalid_input);
    }
  }
  const std::size_t votes = cast_votes(query, matches, database);
  const std::size_t candidate_count = order_bins(votes);
  const std::size_t written = verify_bins(candidate_count, n, database, out);
  std::sort(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(written),
            [](const PoseHypothesis& a, const PoseHypothesis& b) {
              return a.inliers > b.inliers || (a.inliers == b.inliers && a.score > b.score);
            });
  // Empty the table for the next call: only the slots this one used.
  for (std::size_t b = 0; b < bin_count_; ++b) {
    table_[used_[b]].votes = 0;
  }
  return written;
}

}  // namespace lfr::recog
