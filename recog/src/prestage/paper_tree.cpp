#include "lfr/recog/prestage/paper_tree.hpp"

#include <algorithm>
#include <map>
#include <tuple>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

namespace lfr::recog {
namespace {

glm::vec3 mean_of(std::span<const std::uint32_t> members, const std::vector<glm::vec3>& centres) {
  glm::vec3 sum(0.0f);
  for (const std::uint32_t m : members) {
    sum += centres[m];
  }
  return sum / static_cast<float>(members.size());
}

// The direction of largest spread of the centres (power iteration on their covariance).
glm::vec3 principal_axis(std::span<const std::uint32_t> members,
                         const std::vector<glm::vec3>& centres, const glm::vec3& mean) {
  glm::mat3 cov(0.0f);
  for (const std::uint32_t m : members) {
    const glm::vec3 d = centres[m] - mean;
    cov += glm::mat3(d * d.x, d * d.y, d * d.z);
  }
  glm::vec3 axis(1.0f, 0.8f, 0.6f);  // any start that is not orthogonal to the answer
  for (int i = 0; i < 32; ++i) {
    const glm::vec3 next = cov * axis;
    const float n = glm::length(next);
    if (!(n > 1e-20f)) {
      break;  // all centres equal: any axis splits them
    }
    axis = next / n;
  }
  return axis;
}

}  // namespace

LFR_DEFINE_NAMED_ENUM(TreeSplit, LFR_RECOG_TREE_SPLITS)

expected<PaperTree, Error> PaperTree::train(std::span<const glm::vec3> features,
                                            std::span<const std::uint16_t> classes,
                                            TreeSplit split) {
  if (features.empty() || features.size() != classes.size()) {
    return unexpected(Error::invalid_input);
  }
  // Class centres (centres of gravity of each class's feature points), in class-id order.
  std::map<std::uint16_t, std::pair<glm::vec3, std::size_t>> sums;
  for (std::size_t i = 0; i < features.size(); ++i) {
    if (classes[i] == 0xFFFF) {
      return unexpected(Error::invalid_input);
    }
    auto& [sum, count] = sums[classes[i]];
    sum += features[i];
    ++count;
  }
  std::vector<glm::vec3> centres;
  std::vector<std::uint16_t> ids;
  for (const auto& [id, sc] : sums) {
    centres.push_back(sc.first / static_cast<float>(sc.second));
    ids.push_back(id);
  }
  std::vector<std::uint32_t> members(centres.size());
  for (std::uint32_t i = 0; i < members.size(); ++i) {
    members[i] = i;
  }
  PaperTree t;
  t.nodes_.reserve(2 * centres.size() - 1);
  if (split == TreeSplit::agglomerative) {
    t.build_bottom_up(centres, ids);
  } else {
    t.build(members, centres, ids, 0, split);
  }
  t.index_leaves();
  return t;
}

void PaperTree::build_bottom_up(const std::vector<glm::vec3>& centres,
                                const std::vector<std::uint16_t>& ids) {
  struct Cluster {
    glm::vec3 sum;  // of the class centres below
    std::uint32_t count;
    std::int32_t left;
    std::int32_t right;
    std::uint16_t class_id;
  };
  std::vector<Cluster> all;
  std::vector<std::uint32_t> level;
  for (std::uint32_t i = 0; i < centres.size(); ++i) {
    all.push_back({centres[i], 1, -1, -1, ids[i]});
    level.push_back(i);
  }
  const auto centre = [&](std::uint32_t c) {
    return all[c].sum / static_cast<float>(all[c].count);
  };
  while (level.size() > 1) {
    // Closest pairs first (ties by position: deterministic); an odd one out goes up alone.
    std::vector<std::tuple<float, std::uint32_t, std::uint32_t>> pairs;
    for (std::uint32_t a = 0; a < level.size(); ++a) {
      for (std::uint32_t b = a + 1; b < level.size(); ++b) {
        pairs.emplace_back(glm::distance(centre(level[a]), centre(level[b])), a, b);
      }
    }
    std::sort(pairs.begin(), pairs.end());
    std::vector<bool> used(level.size(), false);
    std::vector<std::uint32_t> next;
    for (const auto& [d, a, b] : pairs) {
      if (used[a] || used[b]) {
        continue;
      }
      used[a] = used[b] = true;
      const Cluster& l = all[level[a]];
      const Cluster& r = all[level[b]];
      all.push_back({l.sum + r.sum, l.count + r.count, static_cast<std::int32_t>(level[a]),
                     static_cast<std::int32_t>(level[b]), 0});
      next.push_back(static_cast<std::uint32_t>(all.size() - 1));
    }
    for (std::uint32_t i = 0; i < level.size(); ++i) {
      if (!used[i]) {
        next.push_back(level[i]);
      }
    }
    level = std::move(next);
  }
  // Breadth first from the root: every child after its parent, as from_nodes() requires.
  std::vector<std::uint32_t> order{level[0]};
  std::vector<std::int32_t> index_of(all.size(), -1);
  std::vector<int> depth_of(all.size(), 0);
  index_of[level[0]] = 0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const Cluster& c = all[order[i]];
    for (const std::int32_t child : {c.left, c.right}) {
      if (child >= 0) {
        index_of[static_cast<std::size_t>(child)] = static_cast<std::int32_t>(order.size());
        depth_of[static_cast<std::size_t>(child)] = depth_of[order[i]] + 1;
        order.push_back(static_cast<std::uint32_t>(child));
      }
    }
  }
  for (const std::uint32_t c : order) {
    const Cluster& k = all[c];
    const bool leaf = k.left < 0;
    nodes_.push_back({centre(c), leaf ? -1 : index_of[static_cast<std::size_t>(k.left)],
                      leaf ? -1 : index_of[static_cast<std::size_t>(k.right)],
                      leaf ? k.class_id : std::uint16_t{0}});
    depth_ = std::max(depth_, depth_of[c]);
  }
}

// NOLINTNEXTLINE(misc-no-recursion): offline training; depth is log2 of the class count.
std::int32_t PaperTree::build(std::span<std::uint32_t> members,
                              const std::vector<glm::vec3>& centres,
                              const std::vector<std::uint16_t>& ids, int depth, TreeSplit split) {
  const auto index = static_cast<std::int32_t>(nodes_.size());
  const glm::vec3 mean = mean_of(members, centres);
  nodes_.push_back({mean, -1, -1, 0});
  depth_ = std::max(depth_, depth);
  if (members.size() == 1) {
    nodes_[static_cast<std::size_t>(index)].class_id = ids[members[0]];
    return index;
  }
  const glm::vec3 axis = principal_axis(members, centres, mean);
  // Ties broken by class id, so training is deterministic.
  std::sort(members.begin(), members.end(), [&](std::uint32_t a, std::uint32_t b) {
    const float pa = glm::dot(centres[a], axis);
    const float pb = glm::dot(centres[b], axis);
    return pa < pb || (pa == pb && a < b);
  });
  const std::size_t half = members.size() / 2;
  // Balanced 2-means: the halves re-sorted by how much nearer each class is to the one
  // half's centre than to the other's, until no class changes half.
  std::vector<bool> in_left(split == TreeSplit::two_means ? centres.size() : 0, false);
  for (int round = 0; split == TreeSplit::two_means && round < 16; ++round) {
    for (std::size_t i = 0; i < members.size(); ++i) {
      in_left[members[i]] = i < half;
    }
    const glm::vec3 cl = mean_of(members.first(half), centres);
    const glm::vec3 cr = mean_of(members.subspan(half), centres);
    const auto lean = [&](std::uint32_t m) {
      const glm::vec3 dl = centres[m] - cl;
      const glm::vec3 dr = centres[m] - cr;
      return glm::dot(dl, dl) - glm::dot(dr, dr);
    };
    std::sort(members.begin(), members.end(), [&](std::uint32_t a, std::uint32_t b) {
      const float la = lean(a);
      const float lb = lean(b);
      return la < lb || (la == lb && a < b);
    });
    // Each half in class order, so that its centre's sum is the same whatever the sort did.
    std::sort(members.begin(), members.begin() + static_cast<std::ptrdiff_t>(half));
    std::sort(members.begin() + static_cast<std::ptrdiff_t>(half), members.end());
    const auto first = members.first(half);
    if (std::all_of(first.begin(), first.end(), [&](std::uint32_t m) { return in_left[m]; })) {
      break;
    }
  }
  const std::int32_t left = build(members.first(half), centres, ids, depth + 1, split);
  const std::int32_t right = build(members.subspan(half), centres, ids, depth + 1, split);
  nodes_[static_cast<std::size_t>(index)].left = left;
  nodes_[static_cast<std::size_t>(index)].right = right;
  return index;
}

void PaperTree::index_leaves() {
  leaves_.clear();
  below_.assign(nodes_.size(), {});
  // Depth first with an explicit stack (a stored tree may be as deep as it is wide); a
  // node's run closes once all of its children's have.
  std::vector<std::pair<std::uint32_t, bool>> stack{{0, false}};
  while (!stack.empty()) {
    const auto [n, closing] = stack.back();
    stack.pop_back();
    const Node& node = nodes_[n];
    if (closing) {
      below_[n].count = static_cast<std::uint32_t>(leaves_.size()) - below_[n].first;
      continue;
    }
    below_[n].first = static_cast<std::uint32_t>(leaves_.size());
    if (node.left < 0) {
      leaves_.push_back(n);
      below_[n].count = 1;
      continue;
    }
    stack.emplace_back(n, true);
    stack.emplace_back(static_cast<std::uint32_t>(node.right), false);
    stack.emplace_back(static_cast<std::uint32_t>(node.left), false);
  }
}

TreeResult PaperTree::classify(const glm::vec3& feature, std::size_t leaf_classes) const noexcept {
  std::size_t n = 0;
  while (nodes_[n].left >= 0 && below_[n].count > leaf_classes) {
    const Node& l = nodes_[static_cast<std::size_t>(nodes_[n].left)];
    const Node& r = nodes_[static_cast<std::size_t>(nodes_[n].right)];
    const glm::vec3 dl = feature - l.centre;
    const glm::vec3 dr = feature - r.centre;
    n = static_cast<std::size_t>(glm::dot(dl, dl) <= glm::dot(dr, dr) ? nodes_[n].left
                                                                      : nodes_[n].right);
  }
  // The leaf's class set: its nearest class centre (the first one's whatever the distance,
  // so that a feature of NaNs still gets a class).
  const Run run = below_[n];
  const Node& first = nodes_[leaves_[run.first]];
  TreeResult best{first.class_id, glm::length(feature - first.centre)};
  for (std::uint32_t i = run.first + 1; i < run.first + run.count; ++i) {
    const Node& leaf = nodes_[leaves_[i]];
    const float d = glm::length(feature - leaf.centre);
    if (d < best.distance) {
      best = {leaf.class_id, d};
    }
  }
  return best;
}

}  // namespace lfr::recog

namespace lfr::recog {

expected<PaperTree, Error> PaperTree::from_nodes(std::vector<Node> nodes) {
  const std::size_t n = nodes.size();
  if (n == 0 || n % 2 == 0 || n > (1U << 20)) {
    return unexpected(Error::bad_model_file);
  }
  std::vector<std::uint8_t> parents(n, 0);
  std::vector<int> depth(n, 0);
  std::vector<bool> seen_class(0x10000, false);
  PaperTree t;
  for (std::size_t i = 0; i < n; ++i) {
    const Node& node = nodes[i];
    const bool leaf = node.left < 0 && node.right < 0;
    if (leaf) {
      if (node.left != -1 || node.right != -1 || node.class_id == 0xFFFF ||
          seen_class[node.class_id]) {
        return unexpected(Error::bad_model_file);
      }
      seen_class[node.class_id] = true;
      continue;
    }
    for (const std::int32_t child : {node.left, node.right}) {
      if (child <= static_cast<std::int32_t>(i) || static_cast<std::size_t>(child) >= n ||
          parents[static_cast<std::size_t>(child)]++ != 0) {
        return unexpected(Error::bad_model_file);
      }
      depth[static_cast<std::size_t>(child)] = depth[i] + 1;
      t.depth_ = std::max(t.depth_, depth[i] + 1);
    }
  }
  for (std::size_t i = 1; i < n; ++i) {
    if (parents[i] != 1) {
      return unexpected(Error::bad_model_file);
    }
  }
  t.nodes_ = std::move(nodes);
  t.index_leaves();
  return t;
}

TreeResult PaperTree::nearest_centre(const glm::vec3& feature) const noexcept {
  return classify(feature, leaves_.size());
}

}  // namespace lfr::recog
