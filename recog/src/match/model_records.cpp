#include "match/model_records.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "lfr/platform/crc32c.hpp"

namespace lfr::recog::detail {
namespace {

constexpr char kMagic[8] = {'L', 'F', 'R', 'M', 'O', 'D', 'E', 'L'};
constexpr std::size_t kZeroBytes = 24;
constexpr std::size_t kHeaderCrcAt = kModelHeaderBytes - 4;
constexpr std::uint32_t kLastKind = static_cast<std::uint32_t>(ModelKind::object_database);

}  // namespace

std::string with_model_header(ModelKind kind, std::uint32_t records, std::uint32_t nodes,
                              const std::string& payload) {
  std::string out;
  out.reserve(kModelHeaderBytes + payload.size());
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

expected<ModelHeader, Error> read_model_header(std::span<const std::byte> bytes,
                                               std::span<const std::byte>& payload) noexcept {
  ByteReader r(bytes);
  std::array<char, 8> magic{};
  ModelHeader h;
  std::span<const std::byte> zero;
  std::uint32_t header_crc = 0;
  if (!r.read_bytes(std::span(magic)) || !r.read(h.version) || !r.read(h.kind) ||
      !r.read(h.payload_bytes) || !r.read(h.payload_crc) || !r.read(h.records) ||
      !r.read(h.nodes) || !r.take(kZeroBytes, zero) || !r.read(header_crc)) {
    return unexpected(Error::bad_model_file);  // shorter than a header
  }
  if (!std::equal(magic.begin(), magic.end(), std::begin(kMagic)) ||
      !crc32c_matches(header_crc, bytes.first(kHeaderCrcAt))) {
    return unexpected(Error::bad_model_file);
  }
  if (h.version != kModelFileVersion) {
    return unexpected(Error::model_mismatch);
  }
  if (std::any_of(zero.begin(), zero.end(), [](std::byte b) { return b != std::byte{0}; })) {
    return unexpected(Error::bad_model_file);
  }
  if (h.kind < 1 || h.kind > kLastKind || h.records == 0 || h.records > kMaxModelRecords ||
      h.nodes > kMaxModelRecords || h.payload_bytes != bytes.size() - kModelHeaderBytes ||
      !crc32c_matches(h.payload_crc, bytes.subspan(kModelHeaderBytes))) {
    return unexpected(Error::bad_model_file);
  }
  payload = bytes.subspan(kModelHeaderBytes);
  return h;
}

bool plausible(float v, float limit) noexcept {
  return std::isfinite(v) && std::fabs(v) <= limit;
}

void write_histogram(ByteAppender& w, const ColourHistogram& h) {
  w.write(h.used_count);
  w.write(std::uint16_t{0});
  for (std::uint16_t i = 0; i < h.used_count; ++i) {
    w.write(h.used[i]);
    w.write(std::uint16_t{0});
    w.write(h.root[h.used[i]]);
  }
}

bool read_histogram(ByteReader& r, ColourHistogram& h) noexcept {
  std::uint16_t used = 0;
  std::uint16_t zero = 1;
  if (!r.read(used) || !r.read(zero) || zero != 0 || used > ColourHistogram::kBins) {
    return false;
  }
  h = ColourHistogram{};
  int previous = -1;
  for (std::uint16_t i = 0; i < used; ++i) {
    std::uint16_t bin = 0;
    std::uint16_t pad = 1;
    float root = 0.0f;
    if (!r.read(bin) || !r.read(pad) || !r.read(root) || pad != 0 || int{bin} <= previous ||
        bin >= ColourHistogram::kBins || !(root > 0.0f && root <= 1.0f)) {
      return false;
    }
    previous = bin;
    h.root[bin] = root;
    h.used[h.used_count++] = bin;
  }
  return true;
}

void write_feature(ByteAppender& w, const DescriptorDatabase& database, std::size_t entry) {
  const Keypoint k = database.keypoint(entry);
  const glm::vec3 p = database.point3d(entry);
  w.write(database.class_of(entry));
  w.write(database.view_id_of(entry));
  w.write(database.yaw_of(entry));
  w.write(static_cast<std::uint8_t>(database.has_point(entry) ? 1 : 0));
  w.write(std::uint8_t{0});
  for (const float f : {k.x, k.y, k.sigma, k.orientation, k.response}) {
    w.write(f);
  }
  w.write(k.octave);
  w.write(k.level);
  w.write(p.x);
  w.write(p.y);
  w.write(p.z);
  w.write_bytes(std::span(database.descriptor(entry), 128));
}

bool read_feature(ByteReader& r, TrainingFeature& f) noexcept {
  std::uint8_t has_point = 2;
  std::uint8_t zero = 1;
  Keypoint& k = f.keypoint;
  if (!r.read(f.class_id) || !r.read(f.view_id) || !r.read(f.yaw) || !r.read(has_point) ||
      !r.read(zero) || !r.read(k.x) || !r.read(k.y) || !r.read(k.sigma) || !r.read(k.orientation) ||
      !r.read(k.response) || !r.read(k.octave) || !r.read(k.level) || !r.read(f.point.x) ||
      !r.read(f.point.y) || !r.read(f.point.z) || !r.read_bytes(std::span(f.descriptor))) {
    return false;
  }
  f.has_point = has_point == 1;
  return zero == 0 && has_point <= 1 && f.yaw < 360 && plausible(k.x, kMaxPixels) &&
         plausible(k.y, kMaxPixels) && plausible(k.sigma, kMaxPixels) && k.sigma > 0.0f &&
         k.orientation >= 0.0f && k.orientation <= 7.0f && plausible(k.response, 1e6f) &&
         plausible(f.point.x, kMaxMetres) && plausible(f.point.y, kMaxMetres) &&
         plausible(f.point.z, kMaxMetres);
}

}  // namespace lfr::recog::detail
