#include "lfr/recog/prestage/histogram_prestage.hpp"

#include <algorithm>
#include <cmath>

namespace lfr::recog {

namespace {

// The colour distribution halfway between two views: the mean of their normalised counts.
ColourHistogram mixture(const ColourHistogram& a, const ColourHistogram& b) noexcept {
  ColourHistogram m;
  m.pixels = (a.pixels + b.pixels) / 2;
  for (int i = 0; i < ColourHistogram::kBins; ++i) {
    const auto u = static_cast<std::size_t>(i);
    const float p = 0.5f * (a.root[u] * a.root[u] + b.root[u] * b.root[u]);
    if (p > 0.0f) {
      m.root[u] = std::sqrt(p);
      m.used[m.used_count++] = static_cast<std::uint16_t>(i);
    }
  }
  return m;
}

// Views between each class's neighbouring training yaws (at most kMaxGap apart): a view
// between two training views sees a mixture of what they see, so the mixture stands in for
// it. This is what makes sparse training (every 90 degrees) still rank the right class high.
constexpr int kMaxGap = 90;

// Bins holding less than 0.16 % of the image's pixels (root below 0.04) are left out of the
// match: soft binning spreads every colour over several bins, and these tails triple the
// work for a difference in score that changes no ranking that matters (measured on COIL-100:
// the same top-5 recall, top-1 within 0.05 %).
constexpr float kNegligible = 0.04f;

std::vector<TrainingView> with_midway_views(std::span<const TrainingView> views) {
  std::vector<TrainingView> all(views.begin(), views.end());
  std::vector<std::size_t> order(views.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    order[i] = i;
  }
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return views[a].class_id < views[b].class_id ||
           (views[a].class_id == views[b].class_id && views[a].yaw < views[b].yaw);
  });
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j < order.size() && views[order[j]].class_id == views[order[i]].class_id) {
      ++j;
    }
    const std::size_t n = j - i;
    for (std::size_t k = 0; n > 1 && k < n; ++k) {
      const TrainingView& a = views[order[i + k]];
      const TrainingView& b = views[order[i + (k + 1) % n]];
      const int gap = (int(b.yaw) - int(a.yaw) + 360) % 360;
      if (gap == 0 || gap > kMaxGap || (n == 2 && k == 1 && gap == 180)) {
        continue;
      }
      all.push_back({mixture(a.histogram, b.histogram), a.class_id,
                     static_cast<std::uint16_t>((a.yaw + gap / 2) % 360)});
    }
    i = j;
  }
  return all;
}

}  // namespace

expected<HistogramPrestage, Error> HistogramPrestage::train(std::span<const TrainingView> given) {
  if (given.empty() || given.size() > 1'000'000) {
    return unexpected(Error::invalid_input);
  }
  const std::vector<TrainingView> views = with_midway_views(given);
  HistogramPrestage p;
  for (const auto& v : views) {
    p.class_ids_.push_back(v.class_id);
  }
  std::sort(p.class_ids_.begin(), p.class_ids_.end());
  p.class_ids_.erase(std::unique(p.class_ids_.begin(), p.class_ids_.end()), p.class_ids_.end());
  const std::size_t n = views.size();
  p.bins_.assign(std::size_t{ColourHistogram::kBins} * n, 0.0f);
  for (std::size_t v = 0; v < n; ++v) {
    const auto& h = views[v].histogram;
    for (std::uint16_t i = 0; i < h.used_count; ++i) {
      p.bins_[std::size_t{h.used[i]} * n + v] = h.root[h.used[i]];
    }
    const auto it = std::lower_bound(p.class_ids_.begin(), p.class_ids_.end(), views[v].class_id);
    p.view_class_.push_back(static_cast<std::uint16_t>(it - p.class_ids_.begin()));
    p.view_yaw_.push_back(views[v].yaw);
  }
  p.view_score_.resize(n);
  p.class_score_.resize(p.class_ids_.size());
  p.class_view_.resize(p.class_ids_.size());
  return p;
}

std::size_t HistogramPrestage::classify(const ColourHistogram& image,
                                        std::span<Candidate> out) noexcept {
  const std::size_t n = view_class_.size();
  std::fill(view_score_.begin(), view_score_.end(), 0.0f);
  float* score = view_score_.data();
  for (std::uint16_t i = 0; i < image.used_count; ++i) {
    const std::uint16_t bin = image.used[i];
    const float q = image.root[bin];
    if (q < kNegligible) {
      continue;
    }
    const float* row = bins_.data() + std::size_t{bin} * n;
    for (std::size_t v = 0; v < n; ++v) {
      score[v] += q * row[v];
    }
  }
  std::fill(class_score_.begin(), class_score_.end(), -1.0f);
  for (std::size_t v = 0; v < n; ++v) {
    const std::uint16_t c = view_class_[v];
    if (score[v] > class_score_[c]) {
      class_score_[c] = score[v];
      class_view_[c] = static_cast<std::uint32_t>(v);
    }
  }
  // Top k by insertion into `out` (k is small: the main stage wants a short list).
  const std::size_t k = std::min(out.size(), class_ids_.size());
  std::size_t filled = 0;
  for (std::size_t c = 0; c < class_ids_.size(); ++c) {
    const float s = class_score_[c];
    if (filled == k && !(s > out[k - 1].score)) {
      continue;
    }
    std::size_t at = filled < k ? filled++ : k - 1;
    while (at > 0 && out[at - 1].score < s) {
      out[at] = out[at - 1];
      --at;
    }
    out[at] = {class_ids_[c], view_yaw_[class_view_[c]], s};
  }
  return k;
}

}  // namespace lfr::recog
