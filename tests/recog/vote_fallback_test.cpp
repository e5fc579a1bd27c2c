#include "lfr/recog/match/vote_fallback.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace {

using lfr::recog::Candidate;
using lfr::recog::DescriptorDatabase;
using lfr::recog::Match;

// Classes 3, 5 and 7 with ten entries each.
DescriptorDatabase three_classes() {
  std::vector<lfr::recog::TrainingFeature> features;
  for (const std::uint16_t c : {3, 5, 7}) {
    for (int k = 0; k < 10; ++k) {
      lfr::recog::TrainingFeature f;
      f.class_id = c;
      f.keypoint.x = float(k);
      f.keypoint.sigma = 2.0f;
      f.descriptor[0] = std::uint8_t(k);
      features.push_back(f);
    }
  }
  return DescriptorDatabase::build(features).value();
}

// `n` matches on entries of class c.
void add_matches(const DescriptorDatabase& db, std::uint16_t c, int n, std::vector<Match>& out) {
  for (std::uint32_t e = 0; e < db.size() && n > 0; ++e) {
    if (db.class_of(e) == c) {
      out.push_back({std::uint32_t(out.size()), e, 0, 1});
      --n;
    }
  }
}

const std::vector<Candidate> kRanked = {{5, 0, 0.9f}, {3, 0, 0.8f}, {7, 0, 0.7f}};

TEST(VoteFallback, ThePrestagesFirstStandsWithoutMatches) {
  const auto db = three_classes();
  EXPECT_EQ(lfr::recog::choose_by_votes(kRanked, {}, db, 3), 0u);
}

TEST(VoteFallback, ThePrestagesFirstStandsWithoutAClearMargin) {
  const auto db = three_classes();
  std::vector<Match> m;
  add_matches(db, 5, 2, m);
  add_matches(db, 3, 4, m);  // 2 more than the first, the margin is 3
  EXPECT_EQ(lfr::recog::choose_by_votes(kRanked, m, db, 3), 0u);
}

TEST(VoteFallback, ACandidateWithClearlyMoreMatchesReplacesTheFirst) {
  const auto db = three_classes();
  std::vector<Match> m;
  add_matches(db, 5, 2, m);
  add_matches(db, 3, 4, m);
  add_matches(db, 7, 5, m);  // the most, 3 more than the first
  EXPECT_EQ(lfr::recog::choose_by_votes(kRanked, m, db, 3), 2u);
  EXPECT_EQ(lfr::recog::choose_by_votes(kRanked, m, db, 4), 0u);
}

TEST(VoteFallback, MatchesOfClassesNotRankedAreIgnored) {
  const auto db = three_classes();
  std::vector<Match> m;
  add_matches(db, 7, 9, m);
  const std::vector<Candidate> ranked = {{5, 0, 0.9f}, {3, 0, 0.8f}};
  EXPECT_EQ(lfr::recog::choose_by_votes(ranked, m, db, 3), 0u);
}

}  // namespace
