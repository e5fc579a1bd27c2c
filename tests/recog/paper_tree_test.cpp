#include "lfr/recog/prestage/paper_tree.hpp"

#include <gtest/gtest.h>

#include <random>
#include <set>
#include <span>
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

// The leaf nodes below node n of a tree, depth first (a reference walk for the checks).
void leaves_below(std::span<const PaperTree::Node> nodes, std::size_t n,
                  std::vector<std::size_t>& out) {
  if (nodes[n].left < 0) {
    out.push_back(n);
    return;
  }
  leaves_below(nodes, std::size_t(nodes[n].left), out);
  leaves_below(nodes, std::size_t(nodes[n].right), out);
}

std::vector<std::size_t> leaves_below(std::span<const PaperTree::Node> nodes, std::size_t n) {
  std::vector<std::size_t> out;
  leaves_below(nodes, n, out);
  return out;
}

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

namespace {

// The other readings of "halving the class set": each builds a valid, complete tree (the
// stored-node checks accept it), classifies its training points, and is deterministic.
TEST(PaperTree, EverySplitBuildsACompleteValidTree) {
  const Corners data;
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<glm::vec3> spread;
  std::vector<std::uint16_t> spread_classes;
  for (std::uint16_t c = 0; c < 23; ++c) {  // an odd count, scattered centres
    const glm::vec3 centre(unit(rng), unit(rng), unit(rng));
    for (int i = 0; i < 3; ++i) {
      spread.push_back(centre + 0.001f * glm::vec3(float(i), -float(i), 0.0f));
      spread_classes.push_back(c);
    }
  }
  for (const auto split : lfr::all_values<lfr::recog::TreeSplit>()) {
    SCOPED_TRACE(std::string(lfr::recog::name(split)));
    const auto tree = PaperTree::train(data.features, data.classes, split).value();
    EXPECT_EQ(tree.classes(), 8u);
    EXPECT_EQ(tree.depth(), 3);  // eight classes pair up (or halve) three times
    for (std::size_t i = 0; i < data.features.size(); ++i) {
      EXPECT_EQ(tree.classify(data.features[i]).class_id, data.classes[i]);
    }
    const auto odd = PaperTree::train(spread, spread_classes, split).value();
    EXPECT_EQ(odd.classes(), 23u);
    EXPECT_TRUE(PaperTree::from_nodes({odd.nodes().begin(), odd.nodes().end()}));
    const auto again = PaperTree::train(spread, spread_classes, split).value();
    ASSERT_EQ(again.nodes().size(), odd.nodes().size());
    for (std::size_t n = 0; n < odd.nodes().size(); ++n) {
      EXPECT_EQ(again.nodes()[n].left, odd.nodes()[n].left);
      EXPECT_EQ(again.nodes()[n].class_id, odd.nodes()[n].class_id);
    }
    // Every inner node's centre is the centre of gravity of the class centres below it.
    for (const auto& n : odd.nodes()) {
      if (n.left >= 0) {
        const auto& l = odd.nodes()[std::size_t(n.left)];
        const auto& r = odd.nodes()[std::size_t(n.right)];
        const float nl = float(leaves_below(odd.nodes(), std::size_t(n.left)).size());
        const float nr = float(leaves_below(odd.nodes(), std::size_t(n.right)).size());
        const glm::vec3 expect = (nl * l.centre + nr * r.centre) / (nl + nr);
        EXPECT_LT(glm::distance(n.centre, expect), 1e-5f);
      }
    }
  }
}

// Balanced 2-means' fixed point: at every inner node, no class of one half leans further
// towards the other half's centre than any class of the other half does (else swapping the
// two would have lowered the split's cost, and the iteration would have done it).
TEST(PaperTree, TwoMeansHalvesAreAFixedPoint) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<glm::vec3> f;
  std::vector<std::uint16_t> c;
  for (std::uint16_t i = 0; i < 32; ++i) {
    f.push_back({unit(rng), 0.3f * unit(rng), unit(rng) * unit(rng)});
    c.push_back(i);
  }
  const auto tree = PaperTree::train(f, c, lfr::recog::TreeSplit::two_means).value();
  const auto& nodes = tree.nodes();
  int checked = 0;
  for (const auto& n : nodes) {
    if (n.left < 0) {
      continue;
    }
    const glm::vec3 cl = nodes[std::size_t(n.left)].centre;
    const glm::vec3 cr = nodes[std::size_t(n.right)].centre;
    const auto lean = [&](const glm::vec3& x) {
      return glm::dot(x - cl, x - cl) - glm::dot(x - cr, x - cr);
    };
    float left_max = -INFINITY;
    float right_min = INFINITY;
    for (const std::size_t l : leaves_below(nodes, std::size_t(n.left))) {
      left_max = std::max(left_max, lean(nodes[l].centre));
    }
    for (const std::size_t r : leaves_below(nodes, std::size_t(n.right))) {
      right_min = std::min(right_min, lean(nodes[r].centre));
    }
    EXPECT_LE(left_max, right_min + 1e-5f);
    ++checked;
  }
  EXPECT_EQ(checked, 31);
}

// A leaf that holds a class set: the descent stops at the first node with at most k classes
// below it and answers the nearest of their centres; checked against the same rule written
// out recursively, on every split (bottom-up trees are stored breadth first, top-down ones
// depth first) and on the tree read back from its nodes.
TEST(PaperTree, LeafClassSetsAnswerTheNearestOfTheirClasses) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<glm::vec3> f;
  std::vector<std::uint16_t> c;
  for (std::uint16_t i = 0; i < 23; ++i) {
    f.push_back({unit(rng), unit(rng), unit(rng)});
    c.push_back(std::uint16_t(7 * i + 3));
  }
  for (const auto split : lfr::all_values<lfr::recog::TreeSplit>()) {
    SCOPED_TRACE(std::string(lfr::recog::name(split)));
    const auto trained = PaperTree::train(f, c, split).value();
    const auto stored = PaperTree::from_nodes({trained.nodes().begin(), trained.nodes().end()});
    ASSERT_TRUE(stored);
    const auto& nodes = trained.nodes();
    int narrowed = 0;
    for (int q = 0; q < 200; ++q) {
      const glm::vec3 x(unit(rng), unit(rng), unit(rng));
      for (const std::size_t k : {1, 2, 3, 5, 8, 23, 100}) {
        std::size_t n = 0;
        std::vector<std::size_t> below;
        for (;;) {
          below = leaves_below(nodes, n);
          if (nodes[n].left < 0 || below.size() <= k) {
            break;
          }
          const auto& l = nodes[std::size_t(nodes[n].left)];
          const auto& r = nodes[std::size_t(nodes[n].right)];
          n = std::size_t(glm::distance(x, l.centre) <= glm::distance(x, r.centre)
                              ? nodes[n].left
                              : nodes[n].right);
        }
        std::size_t best = below[0];
        for (const std::size_t b : below) {
          if (glm::distance(x, nodes[b].centre) < glm::distance(x, nodes[best].centre)) {
            best = b;
          }
        }
        const auto got = trained.classify(x, k);
        EXPECT_EQ(got.class_id, nodes[best].class_id) << "k " << k;
        EXPECT_NEAR(got.distance, glm::distance(x, nodes[best].centre), 1e-6f);
        EXPECT_EQ(stored->classify(x, k).class_id, got.class_id);
        narrowed += (k == 5 && got.class_id != trained.classify(x, 1).class_id) ? 1 : 0;
      }
      EXPECT_EQ(trained.classify(x, 23).class_id, trained.nearest_centre(x).class_id);
      EXPECT_EQ(trained.classify(x, 0).class_id, trained.classify(x, 1).class_id);
    }
    EXPECT_GT(narrowed, 0) << "the leaf sets never changed an answer: the test tests nothing";
  }
}

}  // namespace
