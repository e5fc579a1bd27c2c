#include "lfr/recog/match/vote_fallback.hpp"

#include <algorithm>
#include <array>

namespace lfr::recog {

std::size_t choose_by_votes(std::span<const Candidate> ranked, std::span<const Match> matches,
                            const DescriptorDatabase& database, std::size_t margin) noexcept {
  const std::size_t n = std::min(ranked.size(), kMaxFallbackCandidates);
  std::array<std::size_t, kMaxFallbackCandidates> votes{};
  for (const Match& m : matches) {
    const std::uint16_t c = database.class_of(m.entry);
    for (std::size_t r = 0; r < n; ++r) {
      if (ranked[r].class_id == c) {
        ++votes[r];
        break;
      }
    }
  }
  const auto begin = votes.begin();
  const auto most = std::max_element(begin, begin + static_cast<std::ptrdiff_t>(n));
  return *most >= votes[0] + margin ? static_cast<std::size_t>(most - begin) : 0;
}

}  // namespace lfr::recog
