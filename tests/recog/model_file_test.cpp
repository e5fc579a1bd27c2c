#include "lfr/recog/model_file.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstring>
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
       {lfr::recog::serialise_forest(small_forest()), lfr::recog::serialise_views(small_views())}) {
    for (std::size_t n = 0; n < bytes.size(); ++n) {
      const auto cut = as_bytes(bytes).first(n);
      EXPECT_FALSE(lfr::recog::model_kind(cut)) << n;
      EXPECT_FALSE(lfr::recog::parse_forest(cut)) << n;
      EXPECT_FALSE(lfr::recog::parse_views(cut)) << n;
    }
    for (std::size_t bit = 0; bit < bytes.size() * 8; bit += 7) {
      std::string bad = bytes;
      bad[bit / 8] = char(bad[bit / 8] ^ (1 << (bit % 8)));
      EXPECT_FALSE(lfr::recog::parse_forest(as_bytes(bad))) << bit;
      EXPECT_FALSE(lfr::recog::parse_views(as_bytes(bad))) << bit;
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
