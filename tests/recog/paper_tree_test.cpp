#include "lfr/recog/prestage/paper_tree.hpp"

#include <gtest/gtest.h>

#include <random>
#include <set>
#include <vector>

#include <glm/geometric.hpp>

#include "lfr/recog/prestage/paper_forest.hpp"

namespace {

using lfr::recog::PaperForest;
using lfr::recog::PaperTree;

// Eight classes at the corners of the RGB cube, each a small cluster of four points.
struct Corners {
  std::vector<glm::vec3> features;
  std::vector<std::uint16_t> classes;
  Corners() {
    const glm::vec3 offsets[4] = {
        {0.02f, 0, 0}, {-0.02f, 0, 0}, {0, 0.02f, 0.01f}, {0, -0.02f, -0.01f}};
    for (std::uint16_t c = 0; c < 8; ++c) {
      const glm::vec3 corner(0.1f + 0.8f * float(c & 1), 0.1f + 0.8f * float((c >> 1) & 1),
                             0.1f + 0.8f * float((c >> 2) & 1));
      for (const auto& o : offsets) {
        features.push_back(corner + o);
        classes.push_back(std::uint16_t(100 + c));  // ids need not be dense
      }
    }
  }
};

TEST(PaperTree, HalvesTheClassesAndKeepsCentresOfGravity) {
  const Corners data;
  const auto tree = PaperTree::train(data.features, data.classes).value();
  EXPECT_EQ(tree.classes(), 8u);
  EXPECT_EQ(tree.nodes().size(), 15u);
  EXPECT_EQ(tree.depth(), 3) << "8 classes halve three times";
  // The root's centre is the centre of gravity of the class centres: the cube's centre.
  EXPECT_NEAR(tree.nodes()[0].centre.x, 0.5f, 1e-5f);
  EXPECT_NEAR(tree.nodes()[0].centre.y, 0.5f, 1e-5f);
  EXPECT_NEAR(tree.nodes()[0].centre.z, 0.5f, 1e-5f);
  // Every inner node's centre is the mean of its children's (equal halves).
  std::set<std::uint16_t> leaves;
  for (const auto& n : tree.nodes()) {
    if (n.left < 0) {
      leaves.insert(n.class_id);
      continue;
    }
    const auto& l = tree.nodes()[std::size_t(n.left)];
    const auto& r = tree.nodes()[std::size_t(n.right)];
    EXPECT_NEAR(glm::distance(n.centre, 0.5f * (l.centre + r.centre)), 0.0f, 1e-5f);
  }
  EXPECT_EQ(leaves.size(), 8u);
}

TEST(PaperTree, ClassifiesEveryTrainingPointAndNearbyPoints) {
  const Corners data;
  const auto tree = PaperTree::train(data.features, data.classes).value();
  for (std::size_t i = 0; i < data.features.size(); ++i) {
    const auto r = tree.classify(data.features[i]);
    EXPECT_EQ(r.class_id, data.classes[i]) << i;
    EXPECT_LT(r.distance, 0.03f);
  }
  const auto far = tree.classify({0.85f, 0.12f, 0.88f});  // near corner 1 + 4 = class 105
  EXPECT_EQ(far.class_id, 105);
  EXPECT_NEAR(far.distance,
              glm::distance(glm::vec3(0.85f, 0.12f, 0.88f), glm::vec3(0.9f, 0.1f, 0.9f)), 1e-5f);
}

TEST(PaperTree, OddClassCountsAndOneClass) {
  std::vector<glm::vec3> f = {{0, 0, 0}, {0.5f, 0, 0}, {1, 0, 0}};
  std::vector<std::uint16_t> c = {7, 8, 9};
  const auto tree = PaperTree::train(f, c).value();
  EXPECT_EQ(tree.classes(), 3u);
  EXPECT_EQ(tree.classify({0.45f, 0.1f, 0}).class_id, 8);
  EXPECT_EQ(tree.classify({0.9f, 0, 0}).class_id, 9);
  const auto one =
      PaperTree::train(std::vector<glm::vec3>{{0.2f, 0.3f, 0.4f}}, std::vector<std::uint16_t>{3})
          .value();
  EXPECT_EQ(one.classify({1, 1, 1}).class_id, 3);
  EXPECT_FALSE(PaperTree::train({}, {}));
  EXPECT_FALSE(PaperTree::train(f, std::vector<std::uint16_t>{1, 2}));
}

// Two trees trained on different "poses" of the same two classes: the quorum takes the tree
// whose leaf centre is nearest, and reports it as the pose range.
TEST(PaperForest, QuorumPicksTheTreeWithTheNearestLeaf) {
  // Pose A: class 1 red, class 2 green. Pose B: class 1 dark blue, class 2 bright blue.
  const auto a = PaperTree::train(std::vector<glm::vec3>{{0.9f, 0.1f, 0.1f}, {0.1f, 0.9f, 0.1f}},
                                  std::vector<std::uint16_t>{1, 2})
                     .value();
  const auto b = PaperTree::train(std::vector<glm::vec3>{{0.1f, 0.1f, 0.4f}, {0.1f, 0.1f, 0.9f}},
                                  std::vector<std::uint16_t>{1, 2})
                     .value();
  const auto forest = PaperForest::create({a, b}).value();
  const auto blue = forest.classify({0.12f, 0.1f, 0.85f});
  EXPECT_EQ(blue.class_id, 2);
  EXPECT_EQ(blue.tree, 1u);
  const auto red = forest.classify({0.8f, 0.15f, 0.1f});
  EXPECT_EQ(red.class_id, 1);
  EXPECT_EQ(red.tree, 0u);
  // Tree a alone would call the dark blue "red or green": the forest gets it right.
  const auto dark_blue = forest.classify({0.1f, 0.1f, 0.45f});
  EXPECT_EQ(dark_blue.class_id, 1);
  EXPECT_EQ(dark_blue.tree, 1u);
  EXPECT_FALSE(PaperForest::create({}));
}

TEST(PaperTree, TrainingIsDeterministicAndBalanced) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<glm::vec3> f;
  std::vector<std::uint16_t> c;
  for (std::uint16_t k = 0; k < 100; ++k) {
    for (int i = 0; i < 5; ++i) {
      f.push_back({u(rng), u(rng), u(rng)});
      c.push_back(k);
    }
  }
  const auto t1 = PaperTree::train(f, c).value();
  const auto t2 = PaperTree::train(f, c).value();
  ASSERT_EQ(t1.nodes().size(), 199u);
  EXPECT_LE(t1.depth(), 7) << "balanced: ceil(log2(100))";
  for (int i = 0; i < 200; ++i) {
    const glm::vec3 x(u(rng), u(rng), u(rng));
    EXPECT_EQ(t1.classify(x).class_id, t2.classify(x).class_id);
  }
}

}  // namespace
