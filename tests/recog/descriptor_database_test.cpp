#include "lfr/recog/match/descriptor_database.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <set>
#include <vector>

namespace {

using lfr::recog::ClassWindow;
using lfr::recog::Descriptor;
using lfr::recog::DescriptorDatabase;
using lfr::recog::DistanceKernel;
using lfr::recog::Match;
using lfr::recog::TrainingFeature;
using lfr::recog::ViewExtent;

Descriptor random_descriptor(std::mt19937& rng, int max = 255) {
  std::uniform_int_distribution<int> v(0, max);
  Descriptor d{};
  for (auto& b : d) {
    b = std::uint8_t(v(rng));
  }
  return d;
}

// `classes` classes of `views` views each (yaw 360 / views apart), `per_view` entries each,
// given in a shuffled order so that build() has to sort them.
std::vector<TrainingFeature> random_features(std::mt19937& rng, int classes, int views,
                                             int per_view, int max_value = 255) {
  std::vector<TrainingFeature> f;
  for (int c = 0; c < classes; ++c) {
    for (int v = 0; v < views; ++v) {
      for (int k = 0; k < per_view; ++k) {
        TrainingFeature t;
        t.class_id = std::uint16_t(10 + 3 * c);
        t.view_id = std::uint16_t(v);
        t.yaw = std::uint16_t(v * 360 / views);
        t.keypoint = {float(k), float(v), 1.0f + float(k % 5), 0.5f, 0.01f, 0, 1};
        t.descriptor = random_descriptor(rng, max_value);
        t.point = {float(c), float(v), float(k)};
        t.has_point = (k % 2) == 0;
        f.push_back(t);
      }
    }
  }
  std::shuffle(f.begin(), f.end(), rng);
  return f;
}

std::uint32_t reference_distance(const std::uint8_t* a, const std::uint8_t* b) {
  std::uint32_t s = 0;
  for (int i = 0; i < 128; ++i) {
    const int d = int(a[i]) - int(b[i]);
    s += std::uint32_t(d * d);
  }
  return s;
}

// Brute force over the entries `searched` accepts, with the same rules: the first entry at
// the smallest distance is the nearest; the second neighbour is the nearest entry of another
// class when the searched entries span several classes, else the nearest entry but the best.
std::vector<Match> reference_match(const DescriptorDatabase& db,
                                   const std::vector<Descriptor>& query, float ratio,
                                   const std::function<bool(std::size_t)>& searched) {
  constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  std::set<std::uint16_t> classes;
  for (std::size_t e = 0; e < db.size(); ++e) {
    if (searched(e)) {
      classes.insert(db.class_of(e));
    }
  }
  std::vector<Match> out;
  for (std::size_t q = 0; q < query.size(); ++q) {
    std::uint32_t best = none;
    std::uint32_t entry = 0;
    for (std::size_t e = 0; e < db.size(); ++e) {
      const std::uint32_t d =
          searched(e) ? reference_distance(query[q].data(), db.descriptor(e)) : none;
      if (d < best) {
        best = d;
        entry = std::uint32_t(e);
      }
    }
    std::uint32_t second = none;
    for (std::size_t e = 0; e < db.size() && best != none; ++e) {
      if (!searched(e) || e == entry ||
          (classes.size() > 1 && db.class_of(e) == db.class_of(entry))) {
        continue;
      }
      second = std::min(second, reference_distance(query[q].data(), db.descriptor(e)));
    }
    if (second != none && double(best) < double(ratio) * double(ratio) * double(second)) {
      out.push_back({std::uint32_t(q), entry, best, second});
    }
  }
  return out;
}

void expect_same(const std::vector<Match>& want, std::span<const Match> got) {
  ASSERT_EQ(want.size(), got.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(want[i].query, got[i].query) << i;
    EXPECT_EQ(want[i].entry, got[i].entry) << i;
    EXPECT_EQ(want[i].best, got[i].best) << i;
    EXPECT_EQ(want[i].second, got[i].second) << i;
  }
}

// Queries near some entries (a few units of noise), plus unrelated ones.
std::vector<Descriptor> queries_near(const DescriptorDatabase& db, std::mt19937& rng,
                                     std::size_t count) {
  std::uniform_int_distribution<std::size_t> pick(0, db.size() - 1);
  std::uniform_int_distribution<int> noise(-6, 6);
  std::vector<Descriptor> q;
  for (std::size_t i = 0; i < count; ++i) {
    if (i % 3 == 2) {
      q.push_back(random_descriptor(rng));
      continue;
    }
    const std::uint8_t* d = db.descriptor(pick(rng));
    Descriptor x{};
    for (int k = 0; k < 128; ++k) {
      x[std::size_t(k)] = std::uint8_t(std::clamp(int(d[k]) + noise(rng), 0, 255));
    }
    q.push_back(x);
  }
  return q;
}

TEST(DescriptorDatabase, BuildSortsByClassThenViewAndKeepsEveryField) {
  std::mt19937 rng(1);
  const auto features = random_features(rng, 3, 4, 5);
  auto db = DescriptorDatabase::build(features).value();
  ASSERT_EQ(db.size(), features.size());
  ASSERT_EQ(db.classes().size(), 3u);
  EXPECT_EQ(db.classes()[0], 10);
  EXPECT_EQ(db.classes()[2], 16);
  EXPECT_EQ(db.views(), 12u);
  for (std::size_t e = 1; e < db.size(); ++e) {
    const bool ordered =
        db.class_of(e - 1) < db.class_of(e) ||
        (db.class_of(e - 1) == db.class_of(e) && db.view_id_of(e - 1) <= db.view_id_of(e));
    EXPECT_TRUE(ordered) << e;
  }
  for (std::size_t e = 0; e < db.size(); ++e) {
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(db.descriptor(e)) % 32, 0u);
    // Find the feature it came from by its descriptor (random: unique).
    const auto it = std::find_if(features.begin(), features.end(), [&](const TrainingFeature& f) {
      return std::equal(f.descriptor.begin(), f.descriptor.end(), db.descriptor(e));
    });
    ASSERT_NE(it, features.end());
    EXPECT_EQ(db.class_of(e), it->class_id);
    EXPECT_EQ(db.view_id_of(e), it->view_id);
    EXPECT_EQ(db.yaw_of(e), it->yaw);
    EXPECT_EQ(db.keypoint(e).x, it->keypoint.x);
    EXPECT_EQ(db.keypoint(e).sigma, it->keypoint.sigma);
    EXPECT_EQ(db.keypoint(e).level, it->keypoint.level);
    EXPECT_EQ(db.has_point(e), it->has_point);
    EXPECT_EQ(db.point3d(e).z, it->point.z);
    EXPECT_EQ(db.view_class(db.view_of(e)), it->class_id);
  }
  const auto r = db.class_range(13);
  EXPECT_EQ(r[1] - r[0], 20u);
  for (std::size_t e = r[0]; e < r[1]; ++e) {
    EXPECT_EQ(db.class_of(e), 13);
  }
  EXPECT_EQ(db.class_range(11)[0], db.class_range(11)[1]) << "unknown class: empty";
}

TEST(DescriptorDatabase, ViewExtentsSetSizeAndCentreElseTheKeypointsBoundingBox) {
  std::mt19937 rng(2);
  const auto features = random_features(rng, 2, 2, 5);
  const std::vector<ViewExtent> extents{{10, 1, 128.0f, 64.0f}, {99, 0, 5.0f, 5.0f}};
  auto db = DescriptorDatabase::build(features, extents).value();
  ASSERT_EQ(db.views(), 4u);
  EXPECT_EQ(db.view_size(1), 128.0f);
  EXPECT_EQ(db.view_centre(1)[0], 63.5f);
  EXPECT_EQ(db.view_centre(1)[1], 31.5f);
  // View 0 of class 10: keypoints at x 0..4, y 0.
  EXPECT_EQ(db.view_extent(0).width, 5.0f);
  EXPECT_EQ(db.view_extent(0).height, 1.0f);
  EXPECT_EQ(db.view_centre(0)[0], 2.0f);
  EXPECT_FALSE(DescriptorDatabase::build(features, std::vector<ViewExtent>{{10, 1, 0.0f, 4.0f}}));
}

TEST(DescriptorDatabase, BuildRejectsNonsense) {
  EXPECT_EQ(DescriptorDatabase::build({}).error(), lfr::recog::Error::invalid_input);
  std::mt19937 rng(3);
  auto features = random_features(rng, 1, 1, 3);
  features[1].yaw = 40;  // the same view at another yaw
  EXPECT_FALSE(DescriptorDatabase::build(features));
  features[1].yaw = features[0].yaw;
  features[2].keypoint.sigma = 0.0f;
  EXPECT_FALSE(DescriptorDatabase::build(features));
  features[2].keypoint.sigma = 2.0f;
  features[0].yaw = features[1].yaw = features[2].yaw = 360;
  EXPECT_FALSE(DescriptorDatabase::build(features));
}

TEST(DescriptorDatabase, NearestTwoEqualsBruteForceOnEitherKernel) {
  std::mt19937 rng(4);
  auto db = DescriptorDatabase::build(random_features(rng, 4, 6, 25)).value();
  const auto query = queries_near(db, rng, 203);  // not a multiple of the SIMD block
  std::vector<Match> out(query.size());
  for (const float ratio : {0.8f, 1.0f, 2.0f}) {
    const auto want = reference_match(db, query, ratio, [](std::size_t) { return true; });
    EXPECT_GT(want.size(), 100u);
    for (const auto kernel : {DistanceKernel::simd, DistanceKernel::scalar}) {
      db.set_kernel(kernel);
      const std::size_t n = db.match(query, {}, ratio, out);
      expect_same(want, {out.data(), n});
    }
  }
}

TEST(DescriptorDatabase, TiesGoToTheFirstEntryAndFailTheRatioTest) {
  std::mt19937 rng(5);
  auto features = random_features(rng, 2, 2, 10);
  // Two identical entries in different classes, and a query equal to a unique entry.
  features[3].descriptor = features[7].descriptor;
  auto db = DescriptorDatabase::build(features).value();
  // The first query is one unit from both twins: d1 = d2 = 1.
  Descriptor near_twins = features[3].descriptor;
  near_twins[0] = std::uint8_t(near_twins[0] < 255 ? near_twins[0] + 1 : 254);
  const std::vector<Descriptor> query{near_twins, features[8].descriptor};
  std::vector<Match> out(4);
  for (const auto kernel : {DistanceKernel::simd, DistanceKernel::scalar}) {
    db.set_kernel(kernel);
    ASSERT_EQ(db.match(query, {}, 0.99f, out), 1u) << "the tie has d1 / d2 = 1";
    EXPECT_EQ(out[0].query, 1u);
    EXPECT_EQ(out[0].best, 0u);
    EXPECT_TRUE(std::equal(query[1].begin(), query[1].end(), db.descriptor(out[0].entry)));
    // With a ratio above one, a tie passes and the lower index is the one reported.
    ASSERT_EQ(db.match(query, {}, 1.5f, out), 2u);
    EXPECT_EQ(out[0].best, 1u);
    EXPECT_EQ(out[0].second, 1u);
    EXPECT_LT(out[0].entry, db.size());
    EXPECT_TRUE(std::equal(features[3].descriptor.begin(), features[3].descriptor.end(),
                           db.descriptor(out[0].entry)));
    EXPECT_FALSE(out[0].entry > 0 &&
                 std::equal(features[3].descriptor.begin(), features[3].descriptor.end(),
                            db.descriptor(out[0].entry - 1)));
    const auto want = reference_match(db, query, 1.5f, [](std::size_t) { return true; });
    expect_same(want, {out.data(), 2});
  }
}

TEST(DescriptorDatabase, ClassRestrictionSearchesOnlyThoseClassesOnce) {
  std::mt19937 rng(6);
  auto db = DescriptorDatabase::build(random_features(rng, 5, 3, 20)).value();
  const auto query = queries_near(db, rng, 90);
  std::vector<Match> out(query.size());
  // 16 twice (it counts once), 99 unknown (ignored).
  const std::vector<std::uint16_t> classes{16, 22, 16, 99};
  const auto want = reference_match(
      db, query, 0.9f, [&](std::size_t e) { return db.class_of(e) == 16 || db.class_of(e) == 22; });
  EXPECT_GT(want.size(), 20u);
  for (const auto kernel : {DistanceKernel::simd, DistanceKernel::scalar}) {
    db.set_kernel(kernel);
    const std::size_t n = db.match(query, classes, 0.9f, out);
    expect_same(want, {out.data(), n});
  }
  const std::vector<std::uint16_t> none{99};
  EXPECT_EQ(db.match(query, none, 0.9f, out), 0u);
}

TEST(DescriptorDatabase, YawWindowsSearchOnlyTheViewsNearTheGivenPose) {
  std::mt19937 rng(7);
  // Views every 30 degrees.
  auto db = DescriptorDatabase::build(random_features(rng, 3, 12, 8)).value();
  const auto query = queries_near(db, rng, 120);
  std::vector<Match> out(query.size());
  // Class 10: 350 +- 45 -> yaws 330, 0, 30; class 13: everything; class 16: exactly 90.
  const std::vector<ClassWindow> windows{{10, 350, 45}, {13, 0, 360}, {16, 90, 0}};
  const auto want = reference_match(db, query, 0.9f, [&](std::size_t e) {
    const int yaw = db.yaw_of(e);
    switch (db.class_of(e)) {
      case 10:
        return yaw == 330 || yaw == 0 || yaw == 30;
      case 13:
        return true;
      case 16:
        return yaw == 90;
      default:
        return false;
    }
  });
  EXPECT_GT(want.size(), 20u);
  for (const auto kernel : {DistanceKernel::simd, DistanceKernel::scalar}) {
    db.set_kernel(kernel);
    const std::size_t n = db.match_within(query, windows, 0.9f, out);
    expect_same(want, {out.data(), n});
  }
  // No windows: everything.
  const auto all = reference_match(db, query, 0.9f, [](std::size_t) { return true; });
  expect_same(all, {out.data(), db.match_within(query, {}, 0.9f, out)});
}

TEST(DescriptorDatabase, OutputCapacityIsNeverExceeded) {
  std::mt19937 rng(8);
  auto db = DescriptorDatabase::build(random_features(rng, 2, 2, 30)).value();
  const auto query = queries_near(db, rng, 60);
  const auto want = reference_match(db, query, 0.8f, [](std::size_t) { return true; });
  ASSERT_GT(want.size(), 10u);
  std::vector<Match> out(want.size() + 5, Match{7, 7, 7, 7});
  const std::span<Match> small(out.data(), 10);
  for (const auto kernel : {DistanceKernel::simd, DistanceKernel::scalar}) {
    db.set_kernel(kernel);
    ASSERT_EQ(db.match(query, {}, 0.8f, small), 10u);
    expect_same({want.begin(), want.begin() + 10}, small);
    EXPECT_EQ(out[10].query, 7u) << "nothing written beyond the span";
    EXPECT_EQ(db.match(query, {}, 0.8f, {}), 0u);
  }
}

TEST(DescriptorDatabase, SimdKernelEqualsScalarTwin) {
  std::mt19937 rng(9);
  std::vector<Descriptor> d;
  for (int i = 0; i < 200; ++i) {
    d.push_back(random_descriptor(rng));
  }
  Descriptor zeros{};
  Descriptor full{};
  full.fill(255);
  d.push_back(zeros);
  d.push_back(full);
  for (const auto& a : d) {
    for (const auto& b : {d[0], d[57], zeros, full, a}) {
      const std::uint32_t want = reference_distance(a.data(), b.data());
      EXPECT_EQ(lfr::recog::squared_distance(a.data(), b.data()), want);
      EXPECT_EQ(lfr::recog::squared_distance_scalar(a.data(), b.data()), want);
    }
  }
  EXPECT_EQ(lfr::recog::squared_distance(zeros.data(), full.data()), 128u * 255u * 255u);
  // The blocked search too, at the extremes: entries 0 and 255 against queries 255 and 0.
  std::vector<TrainingFeature> f(3);
  f[0].descriptor = zeros;
  f[1].descriptor = full;
  f[2].descriptor = d[3];
  for (auto& t : f) {
    t.keypoint.sigma = 1.0f;
  }
  auto db = DescriptorDatabase::build(f).value();
  const std::vector<Descriptor> query{full, zeros, d[3], d[4], full};
  std::vector<Match> simd(5);
  std::vector<Match> scalar(5);
  const std::size_t n = db.match(query, {}, 2.0f, simd);
  db.set_kernel(DistanceKernel::scalar);
  ASSERT_EQ(db.match(query, {}, 2.0f, scalar), n);
  ASSERT_EQ(n, 5u);
  expect_same(std::vector<Match>(scalar.begin(), scalar.end()), simd);
  EXPECT_EQ(simd[0].best, 0u);
  EXPECT_EQ(simd[1].best, 0u);
}

TEST(DescriptorDatabase, RatioTestTakesTheSecondFromAnotherClass) {
  std::mt19937 rng(10);
  auto features = random_features(rng, 2, 1, 20, 100);
  // The query lies 10 units (in one byte) from an entry of class 10 and 12 units from one of
  // class 13: d1 / d2 = 10 / 12 = 0.833.
  Descriptor q{};
  q.fill(200);
  const auto a = std::find_if(features.begin(), features.end(),
                              [](const TrainingFeature& t) { return t.class_id == 10; });
  const auto b = std::find_if(features.begin(), features.end(),
                              [](const TrainingFeature& t) { return t.class_id == 13; });
  a->descriptor = q;
  a->descriptor[0] = 190;
  b->descriptor = q;
  b->descriptor[5] = 212;
  auto db = DescriptorDatabase::build(features).value();
  const std::vector<Descriptor> query{q};
  std::vector<Match> out(1);
  for (const auto kernel : {DistanceKernel::simd, DistanceKernel::scalar}) {
    db.set_kernel(kernel);
    EXPECT_EQ(db.match(query, {}, 0.8f, out), 0u) << "0.833 fails 0.8";
    ASSERT_EQ(db.match(query, {}, 0.85f, out), 1u) << "and passes 0.85";
    EXPECT_EQ(out[0].best, 100u);
    EXPECT_EQ(out[0].second, 144u);
    EXPECT_EQ(db.class_of(out[0].entry), 10);
    const std::vector<std::uint16_t> both{10, 13};
    EXPECT_EQ(db.match(query, both, 0.8f, out), 0u) << "ambiguous between the candidates";
    const std::vector<std::uint16_t> only_a{10};
    ASSERT_EQ(db.match(query, only_a, 0.8f, out), 1u) << "distinct within class 10 alone";
    EXPECT_EQ(out[0].best, 100u);
    EXPECT_GT(out[0].second, 10000u);
  }
  // The same feature in two views of class 10 (a plain second would reject it, d1 / d2 ~ 1)
  // and nothing near in class 13: distinctive, kept.
  auto twice = random_features(rng, 2, 2, 20, 100);
  const auto first_view = [&](int view) {
    return std::find_if(twice.begin(), twice.end(), [&](const TrainingFeature& t) {
      return t.class_id == 10 && t.view_id == view;
    });
  };
  first_view(0)->descriptor = q;
  first_view(0)->descriptor[0] = 190;  // 100 from the query
  first_view(1)->descriptor = q;
  first_view(1)->descriptor[1] = 189;  // 121: the same feature, seen again
  auto db2 = DescriptorDatabase::build(twice).value();
  for (const auto kernel : {DistanceKernel::simd, DistanceKernel::scalar}) {
    db2.set_kernel(kernel);
    ASSERT_EQ(db2.match(query, {}, 0.8f, out), 1u);
    EXPECT_EQ(out[0].best, 100u);
    EXPECT_GT(out[0].second, 10000u);  // class 13's nearest, a random descriptor
    const auto want = reference_match(db2, query, 0.8f, [](std::size_t) { return true; });
    expect_same(want, {out.data(), 1});
  }
  // One searched entry: no second, no match.
  std::vector<TrainingFeature> one(1);
  one[0].keypoint.sigma = 1.0f;
  EXPECT_EQ(DescriptorDatabase::build(one).value().match(query, {}, 0.8f, out), 0u);
}

}  // namespace
