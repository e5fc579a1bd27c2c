#include "render/warp_depth_cache.hpp"

#include <algorithm>

#include "lfr/lf/render/depth_pyramid.hpp"
#include "lfr/lf/storage/codec.hpp"
#include "render/ray_cast_geometry.hpp"

namespace lfr::lf::detail {

WarpDepthCache::WarpDepthCache(const PreparedLightField& lf, std::size_t lanes)
    : lf_(&lf),
      resolution_(lf.info().resolution),
      tolerance_codes_(
          static_cast<std::uint32_t>(lf.geometry().tolerance / lf.geometry().depth_scale)),
      in_place_(lf.depth() != nullptr),
      slots_(slots_for(lf.info().cameras)),
      requested_(slots_.size()),
      to_fill_(slots_.size()),
      scratch_(std::max<std::size_t>(lanes, 1)) {
  const std::size_t n = slots_.size();
  const std::size_t texels = std::size_t{resolution_} * resolution_;
  // A coarser level's map is a quarter of the finest at most; maps read in place need no slot
  // of the finest's size.
  const std::size_t finest = in_place_ ? 0 : kFinestSlots;
  depth_.resize(finest * texels + (n - finest) * (texels / 4));
  std::uint16_t* next = depth_.data();
  for (std::size_t s = 0; s < n; ++s) {
    slots_[s].finest = s < finest;
    slots_[s].store = next;
    next += s < finest ? texels : texels / 4;
  }
  rows_.resize(n * resolution_);
  for (Scratch& s : scratch_) {
    for (auto& c : s.coarse) {
      c.resize(texels / 4);
    }
  }
}

void WarpDepthCache::begin() noexcept {
  ++round_;
  requests_ = 0;
  fills_ = 0;
}

bool WarpDepthCache::request(const Key& key) noexcept {
  const std::size_t n = slots_.size();
  if (requests_ == n) {
    return false;
  }
  for (std::size_t s = 0; s < n; ++s) {
    Slot& slot = slots_[s];
    if (!slot.held || slot.key.cam != key.cam || slot.key.level != key.level) {
      continue;
    }
    slot.used = round_;
    requested_[requests_++] = static_cast<std::uint16_t>(s);
    const WarpLevels::Rect& have = slot.key.rect;
    const WarpLevels::Rect& want = key.rect;
    if (want.x0 < have.x0 || want.y0 < have.y0 || want.x1 > have.x1 || want.y1 > have.y1) {
      const WarpLevels::Rect both{std::min(have.x0, want.x0), std::min(have.y0, want.y0),
                                  std::max(have.x1, want.x1), std::max(have.y1, want.y1)};
      const auto area = [](const WarpLevels::Rect& r) {
        return std::uint64_t{r.x1 - r.x0} * (r.y1 - r.y0);
      };
      if (area(both) > area(have) + area(want)) {
        // Far from what it holds (another view's, not a candidate moved a little from it):
        // made as asked, not over the union of the two, which only this view would use.
        slot.key.rect = want;
      } else {
        // Beyond what it holds: made again over both, and a margin around them (a rectangle
        // that grew is one that views near each other move over: candidates around a pose);
        // one made for the first time is made as asked (random views would pay the margin
        // every time).
        const std::uint32_t res = resolution_ >> key.level;
        const std::uint32_t margin = std::max<std::uint32_t>(kGrowthMargin, res / 8);
        const auto lower = [margin](std::uint32_t a) { return a > margin ? a - margin : 0u; };
        const auto upper = [margin, res](std::uint32_t a) { return std::min(a + margin, res); };
        slot.key.rect = {lower(both.x0), lower(both.y0), upper(both.x1), upper(both.y1)};
      }
      to_fill_[fills_++] = static_cast<std::uint16_t>(s);
    }
    return true;
  }
  // The slot least recently used of those of its size that this round has not asked for.
  const bool finest = key.level == 0 && !in_place_;
  std::size_t best = n;
  for (std::size_t s = 0; s < n; ++s) {
    const Slot& slot = slots_[s];
    if (slot.finest == finest && slot.used != round_ &&
        (best == n || slot.used < slots_[best].used)) {
      best = s;
    }
  }
  if (best == n) {
    return false;
  }
  Slot& slot = slots_[best];
  slot.key = key;
  slot.held = true;
  slot.used = round_;
  requested_[requests_++] = static_cast<std::uint16_t>(best);
  to_fill_[fills_++] = static_cast<std::uint16_t>(best);
  return true;
}

void WarpDepthCache::fill(std::size_t i, std::size_t lane) noexcept {
  const std::size_t s = to_fill_[i];
  Slot& slot = slots_[s];
  Scratch& scratch = scratch_[lane];
  const std::uint32_t cam = slot.key.cam;
  const std::uint32_t level = slot.key.level;
  const std::uint32_t res = resolution_;
  const std::size_t texels = std::size_t{res} * res;
  std::uint16_t* own = slot.store;
  // The rectangle at each level, finest first: level l - 1's is twice level l's (16 levels:
  // maps of up to 2^19 texels a side).
  std::array<WarpLevels::Rect, 16> rects{};
  rects[level] = slot.key.rect;
  for (std::uint32_t l = level; l > 0; --l) {
    const WarpLevels::Rect& r = rects[l];
    rects[l - 1] = {2 * r.x0, 2 * r.y0, 2 * r.x1, 2 * r.y1};
  }
  const DepthPyramid& pyramid = lf_->pyramid();
  const std::uint16_t* fine = nullptr;  // the level before `next`, of resolution r
  std::uint32_t r = res;
  std::uint32_t next = 1;
  if (level >= 2) {
    // Level 2 is the depth pyramid's finest cells, one a 4x4 block: each its nearest code,
    // empty where none of its texels is covered. No texel is read (a block codec's cells come
    // from its blocks' endpoints) and two halvings are saved: for a small view, which warps
    // at a coarse level, that was two thirds of its time. A cell is covered where any of its
    // texels is (the halvings' rule needs two of four, twice): the same PSNR and IoU measured
    // on three models at 32x32 and 64x64 (bench/RESULTS.md).
    static_assert(DepthPyramid::kFirstLevel == 2, "the finest cells are level 2's texels");
    std::uint16_t* out = level == 2 ? own : scratch.coarse[0].data();
    const WarpLevels::Rect& cells = rects[2];
    const std::uint32_t across = res / 4;
    for (std::uint32_t cy = cells.y0; cy < cells.y1; ++cy) {
      for (std::uint32_t cx = cells.x0; cx < cells.x1; ++cx) {
        const DepthPyramid::Range c = pyramid.cell(cam, 0, cx, cy);
        out[std::size_t{cy} * across + cx] =
            c.empty() ? kDepthEmpty : static_cast<std::uint16_t>(c.min);
      }
    }
    fine = out;
    r = across;
    next = 3;
  } else if (lf_->depth() != nullptr) {
    fine = lf_->depth() + cam * texels;  // the finest map, read in place
  } else {
    // The blocks under the rectangle decoded, block by block (those the pyramid says are
    // empty not at all), into the finest level where it is the one wanted, else straight into
    // level 1 (a block is its 2x2 texels there).
    const std::uint32_t step = level == 0 ? 4 : 2;  // a block's texels across, at that level
    const std::uint32_t out_res = level == 0 ? res : res / 2;
    const LightFieldFile& file = lf_->file();
    const auto colour = file.colour_map(cam);
    const auto depth = file.depth_map(cam);
    const Codec codec = lf_->info().codec;
    const WarpLevels::Rect& finest = rects[0];
    const std::uint32_t across = res / 4;
    for (std::uint32_t by = finest.y0 / 4; by < (finest.y1 + 3) / 4; ++by) {
      for (std::uint32_t bx = finest.x0 / 4; bx < (finest.x1 + 3) / 4; ++bx) {
        std::uint16_t d[16];
        if (pyramid.cell(cam, 0, bx, by).empty()) {
          std::fill_n(d, 16, kDepthEmpty);
        } else {
          decode_depth_block(codec, colour, depth, std::size_t{by} * across + bx, d);
        }
        std::uint16_t* o = own + std::size_t{by} * step * out_res + std::size_t{bx} * step;
        if (level == 0) {
          for (std::size_t row = 0; row < 4; ++row) {
            std::copy_n(d + row * 4, 4, o + row * out_res);
          }
          continue;
        }
        std::uint16_t c[4];
        WarpLevels::coarsen_block(d, tolerance_codes_, c);
        o[0] = c[0];
        o[1] = c[1];
        o[out_res] = c[2];
        o[out_res + 1] = c[3];
      }
    }
    fine = own;
    if (level > 0) {
      r = res / 2;
      next = 2;
    }
  }
  for (std::uint32_t l = next; l <= level; ++l) {
    std::uint16_t* out = l == level ? own : scratch.coarse[l & 1u].data();
    WarpLevels::coarsen(std::span(fine, std::size_t{r} * r), r, std::span(out, texels / 4),
                        tolerance_codes_, rects[l]);
    r /= 2;
    fine = out;
  }
  slot.depth = fine;
  WarpLevels::row_spans(std::span(fine, std::size_t{r} * r), r,
                        std::span(rows_).subspan(s * res, r), rects[level]);
}

WarpDepthCache::Map WarpDepthCache::map(std::size_t k) const noexcept {
  const std::size_t s = requested_[k];
  return {slots_[s].depth, rows_.data() + s * resolution_};
}

std::size_t WarpDepthCache::bytes() const noexcept {
  std::size_t b = depth_.size() * sizeof(std::uint16_t) + rows_.size() * sizeof(WarpLevels::Span);
  for (const Scratch& s : scratch_) {
    for (const auto& c : s.coarse) {
      b += c.size() * sizeof(std::uint16_t);
    }
  }
  return b;
}

}  // namespace lfr::lf::detail
