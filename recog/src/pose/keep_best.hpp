#pragma once
// A short list of the best items seen so far, kept sorted in place (private to the
// recogniser): the initial poses, the template-ranked views, the aligned fits and the
// pre-stage's classes are each such a list, a few to a few dozen long, filled once per frame.

#include <cstddef>
#include <span>

namespace lfr::recog::detail {

// Offers `item` to the `count` items kept in `best` (ascending by `key`, at most `keep` of
// them, keep <= best.size()) and returns the new count. A full list takes it only when it is
// strictly better than the last, which it drops; equal keys keep the earlier first. A NaN key
// is never better than anything: it joins a list that has room, at its end, and no full one.
template <typename T, std::size_t N, typename Key>
std::size_t keep_best(std::span<T, N> best, std::size_t count, std::size_t keep, const T& item,
                      const Key& key) noexcept {
  if (keep == 0 || (count >= keep && !(key(item) < key(best[keep - 1])))) {
    return count;
  }
  std::size_t at = count < keep ? count++ : keep - 1;
  while (at > 0 && key(best[at - 1]) > key(item)) {
    best[at] = best[at - 1];
    --at;
  }
  best[at] = item;
  return count;
}

}  // namespace lfr::recog::detail
