#pragma once
// The paper's decision forest (section 3.1): several PaperTrees, each trained on the
// images of its own set of training angles, so each tree stands for a pose range. Every
// tree classifies; the quorum picks the tree with the best result, defined here as the
// smallest distance from the feature to its leaf's class centre (the tree whose training
// views look most like the image), and that tree gives the class and the coarse pose (its
// angle set).

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "lfr/platform/expected.hpp"
#include "lfr/recog/error.hpp"
#include "lfr/recog/prestage/paper_tree.hpp"

namespace lfr::recog {

struct ForestResult {
  std::uint16_t class_id = 0;
  std::uint32_t tree = 0;  // the tree that won the quorum: its pose range
  float distance = 0.0f;
};

class PaperForest {
 public:
  static expected<PaperForest, Error> create(std::vector<PaperTree> trees);

  // leaf_classes: as PaperTree::classify's, for every tree.
  [[nodiscard]] ForestResult classify(const glm::vec3& feature,
                                      std::size_t leaf_classes = 1) const noexcept;
  // The same quorum over every tree's exhaustive nearest_centre() (reference).
  [[nodiscard]] ForestResult nearest_centre(const glm::vec3& feature) const noexcept;
  [[nodiscard]] std::span<const PaperTree> trees() const noexcept { return trees_; }

 private:
  std::vector<PaperTree> trees_;
};

}  // namespace lfr::recog
