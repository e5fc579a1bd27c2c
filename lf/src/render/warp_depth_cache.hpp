#pragma once
// The depth maps the CPU warp reads, at the level of detail each view wants, made as views
// need them into a number of slots fixed by the camera count. Internal to lf (CpuWarp holds
// one).
//
// Holding every camera's levels would cost as much memory as the maps do again (a third of
// them decoded to uint16 codes, and the finest decoded too where the light field keeps its
// block-coded maps), for a view that warps a few dozen cameras, each over a part of its map.
// A slot holds one camera's level over a rectangle of it: the finest read in place or decoded
// there, level 1 coarsened from it (WarpLevels::coarsen, coarsen_block), level 2 and coarser
// from the depth pyramid's finest cells (each a 4x4 block's nearest code), then coarsened. Analysis
// by synthesis renders candidates around one pose, which use the same cameras over much the same
// rectangles, so slots are kept (a request inside a slot's rectangle is that slot; one reaching
// beyond it makes the union, with a margin) and those least recently used are made again first.
// Everything is sized at construction: making a slot allocates nothing.

#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "lfr/lf/render/prepared_light_field.hpp"
#include "lfr/lf/render/warp_levels.hpp"

namespace lfr::lf::detail {

class WarpDepthCache {
 public:
  // Slots: a view of an object warps the cameras around the directions it sees it from, a
  // share of them that does not depend on their number (26 of 642 on average for the duck at
  // 128x128, at most 29; 72 of 2562, at most 80), and candidates around one pose warp the same
  // ones: kSlotsPer642Cameras slots for every 642 cameras keep them all from view to view (with
  // fewer, least-recently-used eviction makes every view's maps again), kMinSlots at least. Where
  // the finest maps are not in place, kFinestSlots of them are large enough to hold one (a view
  // warps the finest level only when it is near or large).
  static constexpr std::size_t kMinSlots = 48;
  static constexpr std::size_t kSlotsPer642Cameras = 48;
  static constexpr std::size_t kFinestSlots = 4;
  // Texels added on every side of a rectangle that grew (or an eighth of the level's side,
  // whichever is more).
  static constexpr std::uint32_t kGrowthMargin = 4;
  [[nodiscard]] static std::size_t slots_for(std::uint32_t cameras) noexcept {
    return std::max(kMinSlots, (std::size_t{cameras} * kSlotsPer642Cameras + 641) / 642);
  }

  struct Key {
    std::uint16_t cam;
    std::uint16_t level;
    WarpLevels::Rect rect;  // texels of the level wanted
  };
  // A camera's depth codes at one level and the object's span in each of its rows, valid
  // over the key's rectangle (the spans: within its columns, for its rows).
  struct Map {
    const std::uint16_t* depth;
    const WarpLevels::Span* rows;
  };

  // `lanes`: the threads that may fill() at once (scratch per lane).
  WarpDepthCache(const PreparedLightField& lf, std::size_t lanes);

  // A round of requests: begin(), then request() each map (no camera and level twice), then
  // fill(0 .. fills() - 1), then map(k) for the k-th request.
  void begin() noexcept;
  // A slot for `key`: the one holding it (made again over the union of both rectangles where
  // `key`'s reaches beyond it), or the one least recently used that this round has not asked
  // for. False where there is none left: the round is full (ask again in the next).
  bool request(const Key& key) noexcept;
  [[nodiscard]] std::size_t fills() const noexcept { return fills_; }
  // Makes the i-th map that this round left to make. Different i may be made at once, each on
  // its own lane.
  void fill(std::size_t i, std::size_t lane) noexcept;
  [[nodiscard]] Map map(std::size_t k) const noexcept;

  // Bytes held.
  [[nodiscard]] std::size_t bytes() const noexcept;
  // Requests a round may make.
  [[nodiscard]] std::size_t slots() const noexcept { return slots_.size(); }

 private:
  struct Slot {
    Key key{0, 0, {0, 0, 0, 0}};
    bool held = false;
    bool finest = false;     // large enough for a finest map
    std::uint64_t used = 0;  // the round that last asked for it
    std::uint16_t* store = nullptr;
    const std::uint16_t* depth = nullptr;
  };
  struct Scratch {
    std::array<std::vector<std::uint16_t>, 2> coarse;  // levels between, in turn
  };

  const PreparedLightField* lf_;
  std::uint32_t resolution_ = 0;
  std::uint32_t tolerance_codes_ = 0;
  bool in_place_ = false;  // the finest maps are read where the preparation holds them
  std::uint64_t round_ = 0;
  std::vector<Slot> slots_;
  std::vector<std::uint16_t> depth_;      // the slots' maps
  std::vector<WarpLevels::Span> rows_;    // slots() * resolution_
  std::vector<std::uint16_t> requested_;  // per request of this round: its slot
  std::size_t requests_ = 0;
  std::vector<std::uint16_t> to_fill_;
  std::size_t fills_ = 0;
  std::vector<Scratch> scratch_;  // per lane
};

}  // namespace lfr::lf::detail
