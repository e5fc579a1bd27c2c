#include "lfr/recog/match/model_file.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "lfr/platform/byte_io.hpp"
#include "lfr/platform/crc32c.hpp"

namespace lfr::recog {
namespace {

constexpr char kMagic[8] = {'L', 'F', 'R', 'M', 'O', 'D', 'E', 'L'};
constexpr std::size_t kHeaderBytes = 64;
constexpr std::size_t kNodeBytes = 24;
constexpr std::size_t kViewBytes = 8;
constexpr std::size_t kExtentBytes = 12;
constexpr std::size_t kFeatureBytes = 172;
// Far beyond any real model, small enough that counts times sizes cannot overflow.
constexpr std::uint32_t kMaxRecords = 1U << 24;

// The 64-byte header, field by field in file order (little-endian).
struct Header {
  std::array<char, 8> magic{};
  std::uint32_t version = 0;
  std::uint32_t kind = 0;
  std::uint64_t payload_bytes = 0;
  std::uint32_t payload_crc = 0;
  std::uint32_t records = 0;
  std::uint32_t nodes = 0;  // forest: all trees' nodes; views: 0
  // kZeroBytes here, zero
  std::uint32_t header_crc = 0;  // CRC32C of the 60 bytes before it
};
constexpr std::size_t kZeroBytes = 24;
constexpr std::size_t kHeaderCrcAt = kHeaderBytes - 4;

std::string with_header(ModelKind kind, std::uint32_t records, std::uint32_t nodes,
                        const std::string& payload) {
  std::string out;
  out.reserve(kHeaderBytes + payload.size());
  ByteAppender w(out);
  w.write_bytes(std::span(kMagic));
  w.write(kModelFileVersion);
  w.write(static_cast<std::uint32_t>(kind));
  w.write(std::uint64_t{payload.size()});
  w.write(crc32c(std::as_bytes(std::span(payload.data(), payload.size()))));
  w.write(records);
  w.write(nodes);
  w.write_zeros(kZeroBytes);
  w.write(crc32c(w.bytes()));
  out += payload;
  return out;
}

// The header, checked; `payload` receives the bytes it covers.
expected<Header, Error> read_header(std::span<const std::byte> bytes,
                                    std::span<const std::byte>& payload) noexcept {
  ByteReader r(bytes);
  Header h;
  std::span<const std::byte> zero;
  if (!r.read_bytes(std::span(h.magic)) || !r.read(h.version) || !r.read(h.kind) ||
      !r.read(h.payload_bytes) || !r.read(h.payload_crc) || !r.read(h.records) ||
      !r.read(h.nodes) || !r.take(kZeroBytes, zero) || !r.read(h.header_crc)) {
    return unexpected(Error::bad_model_file);  // shorter than a header
  }
  if (!std::equal(h.magic.begin(), h.magic.end(), std::begin(kMagic)) ||
      !crc32c_matches(h.header_crc, bytes.first(kHeaderCrcAt))) {
    return unexpected(Error::bad_model_file);
  }
  if (h.version != kModelFileVersion) {
    return unexpected(Error::model_mismatch);
  }
  if (std::any_of(zero.begin(), zero.end(), [](std::byte b) { return b != std::byte{0}; })) {
    return unexpected(Error::bad_model_file);
  }
  if (h.kind < 1 || h.kind > 3 || h.records == 0 || h.records > kMaxRecords ||
      h.nodes > kMaxRecords || h.payload_bytes != bytes.size() - kHeaderBytes ||
      !crc32c_matches(h.payload_crc, bytes.subspan(kHeaderBytes))) {
    return unexpected(Error::bad_model_file);
  }
  payload = bytes.subspan(kHeaderBytes);
  return h;
}

bool finite(const glm::vec3& v) noexcept {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Finite and within `limit` in magnitude: positions, scales and sizes of any real image.
bool plausible(float v, float limit) noexcept {
  return std::isfinite(v) && std::fabs(v) <= limit;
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
  return with_header(ModelKind::paper_forest, static_cast<std::uint32_t>(forest.trees().size()),
                     nodes, payload);
}

std::string serialise_views(std::span<const TrainingView> views) {
  std::string payload;
  ByteAppender w(payload);
  for (const auto& v : views) {
    w.write(v.class_id);
    w.write(v.yaw);
    w.write(v.histogram.used_count);
    w.write(std::uint16_t{0});
    for (std::uint16_t i = 0; i < v.histogram.used_count; ++i) {
      w.write(v.histogram.used[i]);
      w.write(std::uint16_t{0});
      w.write(v.histogram.root[v.histogram.used[i]]);
    }
  }
  return with_header(ModelKind::histogram_views, static_cast<std::uint32_t>(views.size()), 0,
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
    const Keypoint k = database.keypoint(i);
    const glm::vec3 p = database.point3d(i);
    w.write(database.class_of(i));
    w.write(database.view_id_of(i));
    w.write(database.yaw_of(i));
    w.write(static_cast<std::uint8_t>(database.has_point(i) ? 1 : 0));
    w.write(std::uint8_t{0});
    for (const float f : {k.x, k.y, k.sigma, k.orientation, k.response}) {
      w.write(f);
    }
    w.write(k.octave);
    w.write(k.level);
    w.write(p.x);
    w.write(p.y);
    w.write(p.z);
    w.write_bytes(std::span(database.descriptor(i), 128));
  }
  return with_header(ModelKind::descriptor_database, static_cast<std::uint32_t>(database.size()),
                     static_cast<std::uint32_t>(database.views()), payload);
}

expected<ModelKind, Error> model_kind(std::span<const std::byte> bytes) noexcept {
  std::span<const std::byte> payload;
  auto h = read_header(bytes, payload);
  if (!h) {
    return unexpected(h.error());
  }
  return static_cast<ModelKind>(h->kind);
}

expected<PaperForest, Error> parse_forest(std::span<const std::byte> bytes) {
  std::span<const std::byte> payload;
  auto h = read_header(bytes, payload);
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
  auto h = read_header(bytes, payload);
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
    std::uint16_t used = 0;
    std::uint16_t zero = 1;
    if (!r.read(v.class_id) || !r.read(v.yaw) || !r.read(used) || !r.read(zero) || zero != 0 ||
        v.yaw >= 360 || v.class_id == 0xFFFF || used > ColourHistogram::kBins) {
      return unexpected(Error::bad_model_file);
    }
    int previous = -1;
    for (std::uint16_t i = 0; i < used; ++i) {
      std::uint16_t bin = 0;
      std::uint16_t pad = 1;
      float root = 0.0f;
      if (!r.read(bin) || !r.read(pad) || !r.read(root) || pad != 0 || int{bin} <= previous ||
          bin >= ColourHistogram::kBins || !(root > 0.0f && root <= 1.0f)) {
        return unexpected(Error::bad_model_file);
      }
      previous = bin;
      v.histogram.root[bin] = root;
      v.histogram.used[v.histogram.used_count++] = bin;
    }
  }
  if (!r.done()) {
    return unexpected(Error::bad_model_file);
  }
  return views;
}

expected<DescriptorDatabase, Error> parse_database(std::span<const std::byte> bytes) {
  std::span<const std::byte> payload;
  auto h = read_header(bytes, payload);
  if (!h) {
    return unexpected(h.error());
  }
  if (h->kind != static_cast<std::uint32_t>(ModelKind::descriptor_database) ||
      payload.size() !=
          std::size_t{h->nodes} * kExtentBytes + std::size_t{h->records} * kFeatureBytes) {
    return unexpected(Error::model_mismatch);
  }
  constexpr float kMaxPixels = 1e6f;
  constexpr float kMaxPoint = 1e6f;  // metres
  ByteReader r(payload);
  std::vector<ViewExtent> extents(h->nodes);
  for (ViewExtent& e : extents) {
    if (!r.read(e.class_id) || !r.read(e.view_id) || !r.read(e.width) || !r.read(e.height) ||
        !plausible(e.width, kMaxPixels) || !plausible(e.height, kMaxPixels) || e.width <= 0.0f ||
        e.height <= 0.0f) {
      return unexpected(Error::bad_model_file);
    }
  }
  std::vector<TrainingFeature> features(h->records);
  for (TrainingFeature& f : features) {
    std::uint8_t has_point = 2;
    std::uint8_t zero = 1;
    Keypoint& k = f.keypoint;
    if (!r.read(f.class_id) || !r.read(f.view_id) || !r.read(f.yaw) || !r.read(has_point) ||
        !r.read(zero) || !r.read(k.x) || !r.read(k.y) || !r.read(k.sigma) ||
        !r.read(k.orientation) || !r.read(k.response) || !r.read(k.octave) || !r.read(k.level) ||
        !r.read(f.point.x) || !r.read(f.point.y) || !r.read(f.point.z) ||
        !r.read_bytes(std::span(f.descriptor)) || zero != 0 || has_point > 1 || f.yaw >= 360 ||
        !plausible(k.x, kMaxPixels) || !plausible(k.y, kMaxPixels) ||
        !plausible(k.sigma, kMaxPixels) || k.sigma <= 0.0f ||
        !(k.orientation >= 0.0f && k.orientation <= 7.0f) || !plausible(k.response, 1e6f) ||
        !plausible(f.point.x, kMaxPoint) || !plausible(f.point.y, kMaxPoint) ||
        !plausible(f.point.z, kMaxPoint)) {
      return unexpected(Error::bad_model_file);
    }
    f.has_point = has_point == 1;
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
