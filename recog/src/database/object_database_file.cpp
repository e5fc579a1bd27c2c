#include <algorithm>
#include <array>

#include "lfr/platform/byte_io.hpp"
#include "lfr/platform/mapped_file.hpp"
#include "lfr/recog/database/object_database.hpp"
#include "match/model_records.hpp"

namespace lfr::recog {
namespace {

using detail::kMaxMetres;
using detail::plausible;

constexpr std::size_t kObjectTailZeros = 12;
// The smallest record of each part, for checking counts against the payload's size.
constexpr std::size_t kObjectBytes = kObjectNameCapacity + 4 + 4 + 12 + kObjectTailZeros;
constexpr std::size_t kMinViewBytes = 4 + 12 * 4 + 4 * 4 + 8 + 4;

void write_object(ByteAppender& w, const DatabaseObject& o) {
  std::array<char, kObjectNameCapacity> name{};
  std::copy(o.name.begin(), o.name.end(), name.begin());  // create() checked the length
  w.write_bytes(std::span(name));
  w.write(o.light_field_id);
  w.write(o.radius);
  w.write(o.centre.x);
  w.write(o.centre.y);
  w.write(o.centre.z);
  w.write_zeros(kObjectTailZeros);
}

bool read_object(ByteReader& r, DatabaseObject& o) {
  std::array<char, kObjectNameCapacity> name{};
  std::span<const std::byte> zeros;
  if (!r.read_bytes(std::span(name)) || !r.read(o.light_field_id) || !r.read(o.radius) ||
      !r.read(o.centre.x) || !r.read(o.centre.y) || !r.read(o.centre.z) ||
      !r.take(kObjectTailZeros, zeros)) {
    return false;
  }
  const auto end = std::find(name.begin(), name.end(), '\0');
  if (end == name.end() || !std::all_of(end, name.end(), [](char c) { return c == '\0'; }) ||
      !std::all_of(zeros.begin(), zeros.end(), [](std::byte b) { return b == std::byte{0}; })) {
    return false;
  }
  o.name.assign(name.begin(), end);
  return true;  // the values themselves: ObjectDatabase::create
}

void write_view(ByteAppender& w, const DatabaseView& v) {
  w.write(v.class_id);
  w.write(v.view_id);
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) {
      w.write(v.pose.rotation[col][row]);  // glm is column-major; the file row-major
    }
  }
  w.write(v.pose.translation.x);
  w.write(v.pose.translation.y);
  w.write(v.pose.translation.z);
  for (const float f : {v.k.fx, v.k.fy, v.k.cx, v.k.cy}) {
    w.write(f);
  }
  w.write(v.k.width);
  w.write(v.k.height);
  detail::write_histogram(w, v.histogram);
}

bool read_view(ByteReader& r, DatabaseView& v) noexcept {
  if (!r.read(v.class_id) || !r.read(v.view_id)) {
    return false;
  }
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) {
      if (!r.read(v.pose.rotation[col][row])) {
        return false;
      }
    }
  }
  return r.read(v.pose.translation.x) && r.read(v.pose.translation.y) &&
         r.read(v.pose.translation.z) && r.read(v.k.fx) && r.read(v.k.fy) && r.read(v.k.cx) &&
         r.read(v.k.cy) && r.read(v.k.width) && r.read(v.k.height) &&
         plausible(v.pose.translation.x, kMaxMetres) &&
         plausible(v.pose.translation.y, kMaxMetres) &&
         plausible(v.pose.translation.z, kMaxMetres) && plausible(v.k.fx, detail::kMaxPixels) &&
         plausible(v.k.fy, detail::kMaxPixels) && plausible(v.k.cx, detail::kMaxPixels) &&
         plausible(v.k.cy, detail::kMaxPixels) && detail::read_histogram(r, v.histogram);
}

}  // namespace

std::string serialise_object_database(const ObjectDatabase& database) {
  std::string payload;
  ByteAppender w(payload);
  w.write(static_cast<std::uint32_t>(database.objects().size()));
  w.write(std::uint32_t{0});
  for (const DatabaseObject& o : database.objects()) {
    write_object(w, o);
  }
  for (const DatabaseView& v : database.views()) {
    write_view(w, v);
  }
  const DescriptorDatabase& d = database.descriptors();
  const std::size_t features = database.has_descriptors() ? d.size() : 0;
  for (std::size_t i = 0; i < features; ++i) {
    detail::write_feature(w, d, i);
  }
  return detail::with_model_header(ModelKind::object_database,
                                   static_cast<std::uint32_t>(database.views().size()),
                                   static_cast<std::uint32_t>(features), payload);
}

expected<ObjectDatabase, Error> parse_object_database(std::span<const std::byte> bytes) {
  std::span<const std::byte> payload;
  auto h = detail::read_model_header(bytes, payload);
  if (!h) {
    return unexpected(h.error());
  }
  if (h->kind != static_cast<std::uint32_t>(ModelKind::object_database)) {
    return unexpected(Error::model_mismatch);
  }
  ByteReader r(payload);
  std::uint32_t object_count = 0;
  std::uint32_t zero = 1;
  // Counts against the payload's size before anything is allocated for them.
  if (!r.read(object_count) || !r.read(zero) || zero != 0 || object_count == 0 ||
      object_count > 0xFFFF ||
      payload.size() < 8 + std::size_t{object_count} * kObjectBytes +
                           std::size_t{h->records} * kMinViewBytes +
                           std::size_t{h->nodes} * detail::kFeatureRecordBytes) {
    return unexpected(Error::bad_model_file);
  }
  std::vector<DatabaseObject> objects(object_count);
  std::vector<DatabaseView> views(h->records);
  std::vector<TrainingFeature> features(h->nodes);
  const bool read_all =
      std::all_of(objects.begin(), objects.end(),
                  [&](DatabaseObject& o) { return read_object(r, o); }) &&
      std::all_of(views.begin(), views.end(), [&](DatabaseView& v) { return read_view(r, v); }) &&
      std::all_of(features.begin(), features.end(),
                  [&](TrainingFeature& f) { return detail::read_feature(r, f); });
  if (!read_all || !r.done()) {
    return unexpected(Error::bad_model_file);
  }
  auto database = ObjectDatabase::create(std::move(objects), std::move(views), features);
  if (!database) {
    return unexpected(Error::bad_model_file);
  }
  return database;
}

expected<ObjectDatabase, Error> load_object_database(const std::string& path) {
  auto file = MappedFile::open(path);
  if (!file) {
    return unexpected(Error::invalid_input);
  }
  return parse_object_database(file->bytes());
}

}  // namespace lfr::recog
