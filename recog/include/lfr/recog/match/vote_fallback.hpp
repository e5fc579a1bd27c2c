#pragma once
// The main stage's answer when no pose cluster verifies: the pre-stage ranked the candidate
// classes by colour, SIFT matching (trimmed to them) gave ratio-test matches but no geometry
// that holds. A candidate with clearly more matches than the pre-stage's first is taken
// instead of it; otherwise the first stands. "Clearly" is a margin of matches, since a few
// stray matches land on any class.

#include <cstddef>
#include <span>

#include "lfr/recog/match/descriptor_database.hpp"
#include "lfr/recog/prestage/histogram_prestage.hpp"

namespace lfr::recog {

// The most candidates a fallback weighs (the pre-stage passes 10 by default).
inline constexpr std::size_t kMaxFallbackCandidates = 256;

// Index into `ranked` (best first) of the answer: the first candidate with the most matches
// if it has at least `margin` more than ranked[0], else 0. Only the first
// kMaxFallbackCandidates are weighed; matches of other classes are ignored. `ranked` must not
// be empty. Allocates nothing.
std::size_t choose_by_votes(std::span<const Candidate> ranked, std::span<const Match> matches,
                            const DescriptorDatabase& database, std::size_t margin) noexcept;

}  // namespace lfr::recog
