#include "lfr/recog/match/model_file.hpp"

#include <bit>
#include <cmath>
#include <cstring>

#include "lfr/platform/crc32c.hpp"

namespace lfr::recog {
namespace {

static_assert(std::endian::native == std::endian::little,
              "model files are little-endian; a big-endian port needs byte swaps here");

constexpr char kMagic[8] = {'L', 'F', 'R', 'M', 'O', 'D', 'E', 'L'};
constexpr std::size_t kHeaderBytes = 64;
constexpr std::size_t kNodeBytes = 24;
constexpr std::size_t kViewBytes = 8;
constexpr std::size_t kExtentBytes = 12;
constexpr std::size_t kFeatureBytes = 172;
// Far beyond any real model, small enough that counts times sizes cannot overflow.
constexpr std::uint32_t kMaxRecords = 1U << 24;

struct Header {
  char magic[8];
  std::uint32_t version;
  std::uint32_t kind;
  std::uint64_t payload_bytes;
  std::uint32_t payload_crc;
  std::uint32_t records;
  std::uint32_t nodes;  // forest: all trees' nodes; views: 0
  std::uint8_t zero[24];
  std::uint32_t header_crc;
};
static_assert(sizeof(Header) == kHeaderBytes);

template <class T>
void put(std::string& out, const T& v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

// Reads fixed-size values from a span, refusing to run past its end.
class Reader {
 public:
  explicit Reader(std::span<const std::byte> s) noexcept : s_(s) {}
  template <class T>
  bool get(T& v) noexcept {
    if (s_.size() - at_ < sizeof(T)) {
      return false;
    }
    std::memcpy(&v, s_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return true;
  }
  [[nodiscard]] bool done() const noexcept { return at_ == s_.size(); }

 private:
  std::span<const std::byte> s_;
  std::size_t at_ = 0;
};

std::string with_header(ModelKind kind, std::uint32_t records, std::uint32_t nodes,
                        const std::string& payload) {
  Header h{};
  std::memcpy(h.magic, kMagic, sizeof(kMagic));
  h.version = kModelFileVersion;
  h.kind = static_cast<std::uint32_t>(kind);
  h.payload_bytes = payload.size();
  h.payload_crc = crc32c(std::as_bytes(std::span(payload.data(), payload.size())));
  h.records = records;
  h.nodes = nodes;
  h.header_crc = crc32c(std::as_bytes(std::span(&h, 1)).first(kHeaderBytes - 4));
  std::string out(reinterpret_cast<const char*>(&h), kHeaderBytes);
  return out + payload;
}

// The header, checked; `payload` receives the bytes it covers.
expected<Header, Error> read_header(std::span<const std::byte> bytes,
                                    std::span<const std::byte>& payload) noexcept {
  if (bytes.size() < kHeaderBytes) {
    return unexpected(Error::bad_model_file);
  }
  Header h{};
  std::memcpy(&h, bytes.data(), kHeaderBytes);
  if (std::memcmp(h.magic, kMagic, sizeof(kMagic)) != 0 ||
      !crc32c_matches(h.header_crc, bytes.first(kHeaderBytes - 4))) {
    return unexpected(Error::bad_model_file);
  }
  if (h.version != kModelFileVersion) {
    return unexpected(Error::model_mismatch);
  }
  for (const std::uint8_t z : h.zero) {
    if (z != 0) {
      return unexpected(Error::bad_model_file);
    }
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
  std::uint32_t nodes = 0;
  for (const PaperTree& t : forest.trees()) {
    put(payload, static_cast<std::uint32_t>(t.nodes().size()));
    for (const auto& n : t.nodes()) {
      put(payload, n.centre.x);
      put(payload, n.centre.y);
      put(payload, n.centre.z);
      put(payload, n.left);
      put(payload, n.right);
      put(payload, n.class_id);
      put(payload, std::uint16_t{0});
      ++nodes;
    }
  }
  return with_header(ModelKind::paper_forest, static_cast<std::uint32_t>(forest.trees().size()),
                     nodes, payload);
}

std::string serialise_views(std::span<const TrainingView> views) {
  std::string payload;
  for (const auto& v : views) {
    put(payload, v.class_id);
    put(payload, v.yaw);
    put(payload, v.histogram.used_count);
    put(payload, std::uint16_t{0});
    for (std::uint16_t i = 0; i < v.histogram.used_count; ++i) {
      put(payload, v.histogram.used[i]);
      put(payload, std::uint16_t{0});
      put(payload, v.histogram.root[v.histogram.used[i]]);
    }
  }
  return with_header(ModelKind::histogram_views, static_cast<std::uint32_t>(views.size()), 0,
                     payload);
}

std::string serialise_database(const DescriptorDatabase& database) {
  std::string payload;
  for (std::uint32_t v = 0; v < database.views(); ++v) {
    const ViewExtent e = database.view_extent(v);
    put(payload, e.class_id);
    put(payload, e.view_id);
    put(payload, e.width);
    put(payload, e.height);
  }
  for (std::size_t i = 0; i < database.size(); ++i) {
    const Keypoint k = database.keypoint(i);
    const glm::vec3 p = database.point3d(i);
    put(payload, database.class_of(i));
    put(payload, database.view_id_of(i));
    put(payload, database.yaw_of(i));
    put(payload, static_cast<std::uint8_t>(database.has_point(i) ? 1 : 0));
    put(payload, std::uint8_t{0});
    for (const float f : {k.x, k.y, k.sigma, k.orientation, k.response}) {
      put(payload, f);
    }
    put(payload, k.octave);
    put(payload, k.level);
    put(payload, p.x);
    put(payload, p.y);
    put(payload, p.z);
    payload.append(reinterpret_cast<const char*>(database.descriptor(i)), 128);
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
  Reader r(payload);
  std::vector<PaperTree> trees;
  std::uint32_t total = 0;
  for (std::uint32_t t = 0; t < h->records; ++t) {
    std::uint32_t count = 0;
    if (!r.get(count) || count == 0 || count > h->nodes - total) {
      return unexpected(Error::bad_model_file);
    }
    total += count;
    std::vector<PaperTree::Node> nodes(count);
    for (auto& n : nodes) {
      std::uint16_t zero = 1;
      if (!r.get(n.centre.x) || !r.get(n.centre.y) || !r.get(n.centre.z) || !r.get(n.left) ||
          !r.get(n.right) || !r.get(n.class_id) || !r.get(zero) || zero != 0 || !finite(n.centre)) {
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
  Reader r(payload);
  std::vector<TrainingView> views(h->records);
  for (auto& v : views) {
    std::uint16_t used = 0;
    std::uint16_t zero = 1;
    if (!r.get(v.class_id) || !r.get(v.yaw) || !r.get(used) || !r.get(zero) || zero != 0 ||
        v.yaw >= 360 || v.class_id == 0xFFFF || used > ColourHistogram::kBins) {
      return unexpected(Error::bad_model_file);
    }
    int previous = -1;
    for (std::uint16_t i = 0; i < used; ++i) {
      std::uint16_t bin = 0;
      std::uint16_t pad = 1;
      float root = 0.0f;
      if (!r.get(bin) || !r.get(pad) || !r.get(root) || pad != 0 || int{bin} <= previous ||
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
  Reader r(payload);
  std::vector<ViewExtent> extents(h->nodes);
  for (ViewExtent& e : extents) {
    if (!r.get(e.class_id) || !r.get(e.view_id) || !r.get(e.width) || !r.get(e.height) ||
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
    if (!r.get(f.class_id) || !r.get(f.view_id) || !r.get(f.yaw) || !r.get(has_point) ||
        !r.get(zero) || !r.get(k.x) || !r.get(k.y) || !r.get(k.sigma) || !r.get(k.orientation) ||
        !r.get(k.response) || !r.get(k.octave) || !r.get(k.level) || !r.get(f.point.x) ||
        !r.get(f.point.y) || !r.get(f.point.z) || !r.get(f.descriptor) || zero != 0 ||
        has_point > 1 || f.yaw >= 360 || !plausible(k.x, kMaxPixels) ||
        !plausible(k.y, kMaxPixels) || !plausible(k.sigma, kMaxPixels) || k.sigma <= 0.0f ||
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
