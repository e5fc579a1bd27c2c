#include "lfr/recog/match/model_file.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "lfr/platform/crc32c.hpp"

namespace {

using lfr::recog::Error;

std::span<const std::byte> as_bytes(const std::string& s) {
  return std::as_bytes(std::span(s.data(), s.size()));
}

lfr::recog::PaperForest small_forest() {
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<lfr::recog::PaperTree> trees;
  for (int t = 0; t < 3; ++t) {
    std::vector<glm::vec3> f;
    std::vector<std::uint16_t> c;
    for (std::uint16_t k = 0; k < 9; ++k) {
      for (int i = 0; i < 3; ++i) {
        f.push_back({u(rng), u(rng), u(rng)});
        c.push_back(std::uint16_t(k + 1));
      }
    }
    trees.push_back(lfr::recog::PaperTree::train(f, c).value());
  }
  return lfr::recog::PaperForest::create(std::move(trees)).value();
}

std::vector<lfr::recog::TrainingView> small_views() {
  std::mt19937 rng(8);
  std::uniform_int_distribution<int> byte(0, 255);
  std::vector<lfr::recog::TrainingView> views;
  for (std::uint16_t v = 0; v < 6; ++v) {
    std::vector<std::uint8_t> img(24 * 24 * 3);
    for (auto& b : img) {
      b = std::uint8_t(byte(rng) / (1 + v));
    }
    views.push_back({lfr::recog::ColourHistogram::compute(img.data(), 24, 24, 72).value(),
                     std::uint16_t(v / 2), std::uint16_t(90 * (v % 2))});
  }
  return views;
}

lfr::recog::DescriptorDatabase small_database() {
  std::mt19937 rng(6);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_real_distribution<float> u(0.0f, 100.0f);
  std::vector<lfr::recog::TrainingFeature> features;
  std::vector<lfr::recog::ViewExtent> extents;
  for (std::uint16_t c = 1; c <= 3; ++c) {
    for (std::uint16_t v = 0; v < 2; ++v) {
      extents.push_back({c, v, 128.0f, 96.0f + float(v)});
      for (int k = 0; k < 5; ++k) {
        lfr::recog::TrainingFeature f;
        f.class_id = c;
        f.view_id = v;
        f.yaw = std::uint16_t(180 * v);
        f.keypoint = {u(rng), u(rng), 1.0f + u(rng) / 10.0f, u(rng) / 20.0f, 0.03f, -1, 2};
        for (auto& b : f.descriptor) {
          b = std::uint8_t(byte(rng));
        }
        f.point = {u(rng), -u(rng), 0.5f};
        f.has_point = k % 2 == 0;
        features.push_back(f);
      }
    }
  }
  return lfr::recog::DescriptorDatabase::build(features, extents).value();
}

// Replaces the payload's and the header's checksums, so that a test reaches the checks
// behind them.
void rechecksum(std::string& bytes) {
  const std::uint32_t payload = lfr::crc32c(as_bytes(bytes).subspan(64));
  std::memcpy(bytes.data() + 24, &payload, 4);
  const std::uint32_t header = lfr::crc32c(as_bytes(bytes).first(60));
  std::memcpy(bytes.data() + 60, &header, 4);
}

TEST(ModelFile, DatabaseRoundTripKeepsEveryEntry) {
  const auto db = small_database();
  const std::string bytes = lfr::recog::serialise_database(db);
  EXPECT_EQ(bytes.size(), 64u + 6 * 12 + 30 * 172);
  EXPECT_EQ(lfr::recog::model_kind(as_bytes(bytes)).value(),
            lfr::recog::ModelKind::descriptor_database);
  const auto loaded = lfr::recog::parse_database(as_bytes(bytes)).value();
  ASSERT_EQ(loaded.size(), db.size());
  ASSERT_EQ(loaded.views(), db.views());
  for (std::size_t e = 0; e < db.size(); ++e) {
    EXPECT_EQ(loaded.class_of(e), db.class_of(e));
    EXPECT_EQ(loaded.view_id_of(e), db.view_id_of(e));
    EXPECT_EQ(loaded.yaw_of(e), db.yaw_of(e));
    EXPECT_EQ(loaded.x(e), db.x(e));
    EXPECT_EQ(loaded.sigma(e), db.sigma(e));
    EXPECT_EQ(loaded.keypoint(e).octave, -1);
    EXPECT_EQ(loaded.has_point(e), db.has_point(e));
    EXPECT_EQ(loaded.point3d(e), db.point3d(e));
    EXPECT_EQ(std::memcmp(loaded.descriptor(e), db.descriptor(e), 128), 0);
  }
  for (std::uint32_t v = 0; v < db.views(); ++v) {
    EXPECT_EQ(loaded.view_extent(v).height, db.view_extent(v).height);
  }
  // Saving what was loaded gives the same bytes.
  EXPECT_EQ(lfr::recog::serialise_database(loaded), bytes);
  // The other loaders see another kind.
  EXPECT_EQ(lfr::recog::parse_forest(as_bytes(bytes)).error(), Error::model_mismatch);
  EXPECT_EQ(
      lfr::recog::parse_database(as_bytes(lfr::recog::serialise_views(small_views()))).error(),
      Error::model_mismatch);
}

TEST(ModelFile, DatabaseValuesAreCheckedBehindTheChecksum) {
  const std::string good = lfr::recog::serialise_database(small_database());
  const std::size_t first_feature = 64 + 6 * 12;
  const auto corrupt = [&](std::size_t at, const auto& value) {
    std::string bad = good;
    std::memcpy(bad.data() + at, &value, sizeof(value));
    rechecksum(bad);
    return lfr::recog::parse_database(as_bytes(bad));
  };
  EXPECT_TRUE(corrupt(first_feature, std::uint16_t{1}));  // the same class id: still fine
  EXPECT_EQ(corrupt(first_feature + 4, std::uint16_t{360}).error(), Error::bad_model_file);  // yaw
  EXPECT_EQ(corrupt(first_feature + 6, std::uint8_t{2}).error(),
            Error::bad_model_file);  // has point
  EXPECT_EQ(corrupt(first_feature + 7, std::uint8_t{1}).error(), Error::bad_model_file);  // zero
  EXPECT_EQ(corrupt(first_feature + 16, -1.0f).error(), Error::bad_model_file);           // sigma
  EXPECT_EQ(corrupt(first_feature + 20, 9.0f).error(), Error::bad_model_file);  // orientation
  EXPECT_EQ(corrupt(first_feature + 8, std::numeric_limits<float>::quiet_NaN()).error(),
            Error::bad_model_file);                                 // x
  EXPECT_EQ(corrupt(64 + 4, 0.0f).error(), Error::bad_model_file);  // a view's width
  // A second yaw within one view: every value plausible, the database inconsistent.
  EXPECT_EQ(corrupt(first_feature + 4, std::uint16_t{90}).error(), Error::bad_model_file);
}

TEST(ModelFile, ForestRoundTripClassifiesTheSame) {
  const auto forest = small_forest();
  const std::string bytes = lfr::recog::serialise_forest(forest);
  EXPECT_EQ(lfr::recog::model_kind(as_bytes(bytes)).value(), lfr::recog::ModelKind::paper_forest);
  const auto loaded = lfr::recog::parse_forest(as_bytes(bytes)).value();
  ASSERT_EQ(loaded.trees().size(), 3u);
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int i = 0; i < 500; ++i) {
    const glm::vec3 x(u(rng), u(rng), u(rng));
    const auto a = forest.classify(x);
    const auto b = loaded.classify(x);
    EXPECT_EQ(a.class_id, b.class_id);
    EXPECT_EQ(a.tree, b.tree);
    EXPECT_EQ(a.distance, b.distance);
  }
  EXPECT_EQ(lfr::recog::serialise_forest(loaded), bytes) << "stable: saving again is identical";
}

TEST(ModelFile, ViewsRoundTripTrainTheSameModel) {
  const auto views = small_views();
  const std::string bytes = lfr::recog::serialise_views(views);
  const auto loaded = lfr::recog::parse_views(as_bytes(bytes)).value();
  ASSERT_EQ(loaded.size(), views.size());
  auto a = lfr::recog::HistogramPrestage::train(views).value();
  auto b = lfr::recog::HistogramPrestage::train(loaded).value();
  std::array<lfr::recog::Candidate, 3> ta{};
  std::array<lfr::recog::Candidate, 3> tb{};
  for (const auto& v : views) {
    ASSERT_EQ(a.classify(v.histogram, ta), b.classify(v.histogram, tb));
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(ta[i].class_id, tb[i].class_id);
      EXPECT_EQ(ta[i].yaw, tb[i].yaw);
      EXPECT_EQ(ta[i].score, tb[i].score);
    }
  }
  EXPECT_EQ(lfr::recog::parse_forest(as_bytes(bytes)).error(), Error::model_mismatch)
      << "a views file is not a forest";
}

TEST(ModelFile, EveryTruncationAndFlippedBitIsRefused) {
  for (const std::string& bytes :
       {lfr::recog::serialise_forest(small_forest()), lfr::recog::serialise_views(small_views()),
        lfr::recog::serialise_database(small_database())}) {
    for (std::size_t n = 0; n < bytes.size(); ++n) {
      const auto cut = as_bytes(bytes).first(n);
      EXPECT_FALSE(lfr::recog::model_kind(cut)) << n;
      EXPECT_FALSE(lfr::recog::parse_forest(cut)) << n;
      EXPECT_FALSE(lfr::recog::parse_views(cut)) << n;
      EXPECT_FALSE(lfr::recog::parse_database(cut)) << n;
    }
    for (std::size_t bit = 0; bit < bytes.size() * 8; bit += 7) {
      std::string bad = bytes;
      bad[bit / 8] = char(bad[bit / 8] ^ (1 << (bit % 8)));
      EXPECT_FALSE(lfr::recog::parse_forest(as_bytes(bad))) << bit;
      EXPECT_FALSE(lfr::recog::parse_views(as_bytes(bad))) << bit;
      EXPECT_FALSE(lfr::recog::parse_database(as_bytes(bad))) << bit;
    }
  }
}

TEST(ModelFile, AnotherVersionIsAClearMismatch) {
  std::string bytes = lfr::recog::serialise_forest(small_forest());
  const std::uint32_t version = 2;
  std::memcpy(bytes.data() + 8, &version, 4);
  const std::uint32_t crc = lfr::crc32c(as_bytes(bytes).first(60));
  std::memcpy(bytes.data() + 60, &crc, 4);
  EXPECT_EQ(lfr::recog::parse_forest(as_bytes(bytes)).error(), Error::model_mismatch);
  EXPECT_EQ(lfr::recog::parse_forest(as_bytes(std::string(100, 'x'))).error(),
            Error::bad_model_file);
}

TEST(PaperTree, FromNodesRefusesWhatIsNotATree) {
  using Node = lfr::recog::PaperTree::Node;
  const Node leaf_a{{0, 0, 0}, -1, -1, 1};
  const Node leaf_b{{1, 1, 1}, -1, -1, 2};
  EXPECT_TRUE(lfr::recog::PaperTree::from_nodes({{{0.5f, 0.5f, 0.5f}, 1, 2, 0}, leaf_a, leaf_b}));
  // A child that points back at its parent (a cycle), a shared child, a duplicate class, an
  // even node count, and a half leaf.
  EXPECT_FALSE(
      lfr::recog::PaperTree::from_nodes({{{0, 0, 0}, 1, 2, 0}, {{0, 0, 0}, 0, 2, 0}, leaf_b}));
  EXPECT_FALSE(lfr::recog::PaperTree::from_nodes({{{0, 0, 0}, 1, 1, 0}, leaf_a, leaf_b}));
  EXPECT_FALSE(lfr::recog::PaperTree::from_nodes({{{0, 0, 0}, 1, 2, 0}, leaf_a, leaf_a}));
  EXPECT_FALSE(lfr::recog::PaperTree::from_nodes({leaf_a, leaf_b}));
  EXPECT_FALSE(lfr::recog::PaperTree::from_nodes({{{0, 0, 0}, 1, -1, 0}, leaf_a, leaf_b}));
  EXPECT_FALSE(lfr::recog::PaperTree::from_nodes({}));
}

}  // namespace
