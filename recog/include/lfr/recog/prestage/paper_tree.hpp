#pragma once
// The paper's decision tree (section 3.1). Feature: the mean RGB of the low-passed image.
// Training: the feature points of each class form a cluster whose centre of gravity is the
// class centre; the class set is split recursively in two halves, and every inner node
// keeps the centres of gravity of its two halves (the means of their class centres), so
// that a node "decides between two centres of gravity". Classification descends from the
// root to the nearer centre at each node: O(log N) for N classes.
//
// Readings where the paper is vague (also in the README):
//   - how a node halves its class set: along the principal axis of its class centres (the
//     direction of their largest spread), the lower half of the projections to one side;
//     halves differ by at most one class (TreeSplit::principal_axis, top-down; two_means then
//     moves classes between the halves until each is nearer its own half's centre); or bottom-up,
//     as "recursively computing new centres of gravity using the previously gained points"
//     also reads: the class centres paired with their nearest, the pairs' centres of gravity
//     paired again, and so on to the root (TreeSplit::agglomerative; similar classes then
//     part only near the leaves, where the descent's last decisions are);
//   - "the trees need not necessarily be built up completely, whole class sets can be held by
//     leaf nodes": the tree is built completely, and classify() takes how many classes a
//     leaf may hold; the descent stops at the first node with at most that many classes
//     below it, and the leaf's class is the one of those whose centre is nearest (1: every
//     leaf one class; the class count: the exhaustive nearest centre);
//   - the distance the forest's quorum compares is the Euclidean distance from the feature
//     to the leaf's class centre, in RGB units of 0..1.
// Training allocates (offline); classify() does not.

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "lfr/platform/expected.hpp"
#include "lfr/platform/named_enum.hpp"
#include "lfr/recog/error.hpp"

namespace lfr::recog {

#define LFR_RECOG_TREE_SPLITS(X)                                                         \
  X(principal_axis, "top-down: each class set halved along its centres' principal axis") \
  X(two_means, "top-down: halved as balanced 2-means (from the principal axis' halves)") \
  X(agglomerative, "bottom-up: nearest class centres paired, level by level, to the root")
LFR_DECLARE_NAMED_ENUM(TreeSplit, std::uint8_t, LFR_RECOG_TREE_SPLITS);

struct TreeResult {
  std::uint16_t class_id = 0;
  float distance = 0.0f;  // from the feature to the leaf's class centre
};

class PaperTree {
 public:
  struct Node {
    glm::vec3 centre{0.0f};  // centre of gravity of the classes below
    std::int32_t left = -1;  // children (inner node) or -1 (leaf)
    std::int32_t right = -1;
    std::uint16_t class_id = 0;  // leaf only
  };

  // One feature and its class per training image; class ids are any values below 65535.
  static expected<PaperTree, Error> train(std::span<const glm::vec3> features,
                                          std::span<const std::uint16_t> classes,
                                          TreeSplit split = TreeSplit::principal_axis);

  // A tree from stored nodes (model files), checked: node 0 is the root, every other node
  // has exactly one parent with a smaller index (so the descent always ends), a node is a
  // leaf exactly when it has no children, and no class appears in two leaves.
  static expected<PaperTree, Error> from_nodes(std::vector<Node> nodes);

  // O(log N + leaf_classes); leaf_classes 0 reads as 1.
  [[nodiscard]] TreeResult classify(const glm::vec3& feature,
                                    std::size_t leaf_classes = 1) const noexcept;
  // The nearest class centre over all leaves, O(N): what the descent approximates (a
  // reference for tests and the evaluation, not for the real-time path).
  [[nodiscard]] TreeResult nearest_centre(const glm::vec3& feature) const noexcept;

  [[nodiscard]] std::span<const Node> nodes() const noexcept { return nodes_; }
  [[nodiscard]] std::size_t classes() const noexcept { return (nodes_.size() + 1) / 2; }
  // Depth of the deepest leaf (root = 0).
  [[nodiscard]] int depth() const noexcept { return depth_; }

 private:
  std::int32_t build(std::span<std::uint32_t> members, const std::vector<glm::vec3>& centres,
                     const std::vector<std::uint16_t>& ids, int depth, TreeSplit split);
  void build_bottom_up(const std::vector<glm::vec3>& centres,
                       const std::vector<std::uint16_t>& ids);

  // Where every node's classes are: leaves_ lists the leaf nodes depth first, so a node's
  // leaves are the run below_[n] of it (derived from nodes_ at construction).
  struct Run {
    std::uint32_t first = 0;
    std::uint32_t count = 0;
  };
  void index_leaves();

  std::vector<Node> nodes_;  // nodes_[0] is the root
  std::vector<std::uint32_t> leaves_;
  std::vector<Run> below_;
  int depth_ = 0;
};

}  // namespace lfr::recog
