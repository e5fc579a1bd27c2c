#include "lfr/recog/match/model_file.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "lfr/platform/byte_io.hpp"
#include "match/model_records.hpp"

namespace lfr::recog {
namespace {

using detail::kFeatureRecordBytes;
using detail::plausible;
using detail::read_model_header;
using detail::with_model_header;

constexpr std::size_t kNodeBytes = 24;
constexpr std::size_t kViewBytes = 8;
constexpr std::size_t kExtentBytes = 12;

bool finite(const glm::vec3& v) noexcept {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace

std::string serialise_forest(const PaperForest& forest) {
  std::string payload;
  ByteAppender w(payload);
  std::uint32_t nodes = 0;
  for (const PaperTree& t : forest.trees()) {
    w.write(static_cast<std::uint32_t>(t.nodes().size()));
    for (const auto& n : t.nodes()) {
      w.write(n.centre.x);
      w.write(n.centre.y);
      w.write(n.centre.z);
      w.write(n.left);
      w.write(n.right);
      w.write(n.class_id);
      w.write(std::uint16_t{0});
      ++nodes;
    }
  }
  return with_model_header(ModelKind::paper_forest,
                           static_cast<std::uint32_t>(forest.trees().size()), nodes, payload);
}

std::string serialise_views(std::span<const TrainingView> views) {
  std::string payload;
  ByteAppender w(payload);
  for (const auto& v : views) {
    w.write(v.class_id);
    w.write(v.yaw);
    detail::write_histogram(w, v.histogram);
  }
  return with_model_header(ModelKind::histogram_views, static_cast<std::uint32_t>(views.size()), 0,
                           payload);
}

std::string serialise_database(const DescriptorDatabase& database) {
  std::string payload;
  ByteAppender w(payload);
  for (std::uint32_t v = 0; v < database.views(); ++v) {
    const ViewExtent e = database.view_extent(v);
    w.write(e.class_id);
    w.write(e.view_id);
    w.write(e.width);
    w.write(e.height);
  }
  for (std::size_t i = 0; i < database.size(); ++i) {
    detail::write_feature(w, database, i);
  }
  return with_model_header(ModelKind::descriptor_database,
                           static_cast<std::uint32_t>(database.size()),
                           static_cast<std::uint32_t>(database.views()), payload);
}

expected<ModelKind, Error> model_kind(std::span<const std::byte> bytes) noexcept {
  std::span<const std::byte> payload;
  auto h = read_model_header(bytes, payload);
  if (!h) {
    return unexpected(h.error());
  }
  return static_cast<ModelKind>(h->kind);
}

expected<PaperForest, Error> parse_forest(std::span<const std::byte> bytes) {
  std::span<const std::byte> payload;
  auto h = read_model_header(bytes, payload);
  if (!h) {
    return unexpected(h.error());
  }
  if (h->kind != static_cast<std::uint32_t>(ModelKind::paper_forest) ||
      payload.size() != std::size_t{h->records} * 4 + std::size_t{h->nodes} * kNodeBytes) {
    return unexpected(Error::model_mismatch);
  }
  ByteReader r(payload);
  std::vector<PaperTree> trees;
  std::uint32_t total = 0;
  for (std::uint32_t t = 0; t < h->records; ++t) {
    std::uint32_t count = 0;
    if (!r.read(count) || count == 0 || count > h->nodes - total) {
      return unexpected(Error::bad_model_file);
    }
    total += count;
    std::vector<PaperTree::Node> nodes(count);
    for (auto& n : nodes) {
      std::uint16_t zero = 1;
      if (!r.read(n.centre.x) || !r.read(n.centre.y) || !r.read(n.centre.z) || !r.read(n.left) ||
          !r.read(n.right) || !r.read(n.class_id) || !r.read(zero) || zero != 0 ||
          !finite(n.centre)) {
        return unexpected(Error::bad_model_file);
      }
    }
    auto tree = PaperTree::from_nodes(std::move(nodes));
    if (!tree) {
      return unexpected(tree.error());
    }
    trees.push_back(std::move(*tree));
  }
  if (!r.done() || total != h->nodes) {
    return unexpected(Error::bad_model_file);
  }
  return PaperForest::create(std::move(trees));
}

expected<std::vector<TrainingView>, Error> parse_views(std::span<const std::byte> bytes) {
  std::span<const std::byte> payload;
  auto h = read_model_header(bytes, payload);
  if (!h) {
    return unexpected(h.error());
  }
  if (h->kind != static_cast<std::uint32_t>(ModelKind::histogram_views) ||
      payload.size() < std::size_t{h->records} * kViewBytes) {
    return unexpected(Error::model_mismatch);
  }
  ByteReader r(payload);
  std::vector<TrainingView> views(h->records);
  for (auto& v : views) {
    if (!r.read(v.class_id) || !r.read(v.yaw) || v.yaw >= 360 || v.class_id == 0xFFFF ||
        !detail::read_histogram(r, v.histogram)) {
      return unexpected(Error::bad_model_file);
    }
  }
  if (!r.done()) {
    return unexpected(Error::bad_model_file);
  }
  return views;
}

expected<DescriptorDatabase, Error> parse_database(std::span<const std::byte> bytes) {
  std::span<const std::byte> payload;
  auto h = read_model_header(bytes, payload);
  if (!h) {
    return unexpected(h.error());
  }
  if (h->kind != static_cast<std::uint32_t>(ModelKind::descriptor_database) ||
      payload.size() !=
          std::size_t{h->nodes} * kExtentBytes + std::size_t{h->records} * kFeatureRecordBytes) {
    return unexpected(Error::model_mismatch);
  }
  ByteReader r(payload);
  std::vector<ViewExtent> extents(h->nodes);
  for (ViewExtent& e : extents) {
    if (!r.read(e.class_id) || !r.read(e.view_id) || !r.read(e.width) || !r.read(e.height) ||
        !plausible(e.width, detail::kMaxPixels) || !plausible(e.height, detail::kMaxPixels) ||
        e.width <= 0.0f || e.height <= 0.0f) {
      return unexpected(Error::bad_model_file);
    }
  }
  std::vector<TrainingFeature> features(h->records);
  for (TrainingFeature& f : features) {
    if (!detail::read_feature(r, f)) {
      return unexpected(Error::bad_model_file);
    }
  }
  if (!r.done()) {
    return unexpected(Error::bad_model_file);
  }
  // Views, extents and yaws must agree with each other: build() checks that.
  auto database = DescriptorDatabase::build(features, extents);
  if (!database) {
    return unexpected(Error::bad_model_file);
  }
  return database;
}

}  // namespace lfr::recog
