#include "lfr/recog/prestage/paper_forest.hpp"

namespace lfr::recog {

expected<PaperForest, Error> PaperForest::create(std::vector<PaperTree> trees) {
  if (trees.empty()) {
    return unexpected(Error::invalid_input);
  }
  PaperForest f;
  f.trees_ = std::move(trees);
  return f;
}

namespace {

template <class F>
ForestResult quorum(std::span<const PaperTree> trees, F&& per_tree) noexcept {
  ForestResult best;
  for (std::uint32_t t = 0; t < trees.size(); ++t) {
    const TreeResult r = per_tree(trees[t]);
    if (t == 0 || r.distance < best.distance) {
      best = {r.class_id, t, r.distance};
    }
  }
  return best;
}

}  // namespace

ForestResult PaperForest::classify(const glm::vec3& feature,
                                   std::size_t leaf_classes) const noexcept {
  return quorum(trees_, [&](const PaperTree& t) { return t.classify(feature, leaf_classes); });
}

ForestResult PaperForest::nearest_centre(const glm::vec3& feature) const noexcept {
  return quorum(trees_, [&](const PaperTree& t) { return t.nearest_centre(feature); });
}

}  // namespace lfr::recog
