#include "lfr/lf/storage/light_field_file.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numbers>

#include "lfr/lf/geometry/icosphere.hpp"
#include "lfr/platform/byte_io.hpp"
#include "lfr/platform/crc32c.hpp"

namespace lfr::lf {
namespace {

// The header and the section table are read and written field by field (ByteReader,
// ByteWriter), so they are the same on any host. The sections are not: raw depth maps are
// used where they lie in the mapping as arrays of uint16 depth codes (the renderers'
// prepared light field) or copied as they are (decode_maps), which only a little-endian host
// reads right. A big-endian port needs byte swaps there (or a converting copy at load), not
// here; the block codecs' decoders already read their fields byte by byte.
static_assert(std::endian::native == std::endian::little,
              "the .lf sections are little-endian and used in place");

constexpr std::array<char, 8> kMagic = {'L', 'F', 'R', 'L', 'F', '\r', '\n', '\x1a'};
constexpr std::size_t kHeaderBytes = 256;
constexpr std::size_t kSectionAlignment = 64;
constexpr std::uint32_t kMaxSections = 16;
constexpr std::uint32_t kMinResolution = 8;
constexpr std::uint32_t kMaxResolution = 4096;

enum class SectionType : std::uint32_t { colour = 1, depth = 2 };

// The header, field by field in file order.
struct DiskHeader {
  std::array<char, 8> magic{};
  std::uint32_t version = 0;
  std::uint32_t header_size = 0;
  std::uint32_t level = 0;
  std::uint32_t cameras = 0;
  std::uint32_t resolution = 0;
  std::uint32_t codec = 0;
  float max_angle = 0.0f;
  float camera_radius = 0.0f;
  float object_radius = 0.0f;
  std::array<float, 3> centre{};
  float scale = 0.0f;
  float depth_near = 0.0f;
  float depth_far = 0.0f;
  std::uint32_t section_count = 0;
  std::uint32_t table_crc = 0;
  std::array<char, kLightFieldNameCapacity> name{};
  // kReservedBytes here, zero: room for later fields
  std::uint32_t header_crc = 0;  // CRC32C of the 252 bytes before it
};
constexpr std::size_t kReservedBytes = 112;
constexpr std::size_t kHeaderCrcAt = kHeaderBytes - 4;

// One entry of the section table.
struct DiskSection {
  std::uint32_t type = 0;
  std::uint32_t flags = 0;
  std::uint64_t offset = 0;
  std::uint64_t length = 0;
  std::uint32_t crc = 0;
  std::uint32_t reserved = 0;
};
constexpr std::size_t kSectionBytes = 32;

// Everything but header_crc, `reserved` in place; false when `r` holds fewer than the 252
// bytes.
bool read_header_fields(ByteReader& r, DiskHeader& h,
                        std::span<const std::byte>& reserved) noexcept {
  return r.read_bytes(std::span(h.magic)) && r.read(h.version) && r.read(h.header_size) &&
         r.read(h.level) && r.read(h.cameras) && r.read(h.resolution) && r.read(h.codec) &&
         r.read(h.max_angle) && r.read(h.camera_radius) && r.read(h.object_radius) &&
         r.read(h.centre[0]) && r.read(h.centre[1]) && r.read(h.centre[2]) && r.read(h.scale) &&
         r.read(h.depth_near) && r.read(h.depth_far) && r.read(h.section_count) &&
         r.read(h.table_crc) && r.read_bytes(std::span(h.name)) && r.take(kReservedBytes, reserved);
}

// Everything but header_crc, with the reserved bytes zero.
void write_header_fields(ByteWriter& w, const DiskHeader& h) noexcept {
  w.write_bytes(std::span(h.magic));
  w.write(h.version);
  w.write(h.header_size);
  w.write(h.level);
  w.write(h.cameras);
  w.write(h.resolution);
  w.write(h.codec);
  w.write(h.max_angle);
  w.write(h.camera_radius);
  w.write(h.object_radius);
  for (const float c : h.centre) {
    w.write(c);
  }
  w.write(h.scale);
  w.write(h.depth_near);
  w.write(h.depth_far);
  w.write(h.section_count);
  w.write(h.table_crc);
  w.write_bytes(std::span(h.name));
  w.write_zeros(kReservedBytes);
}

bool read_section(ByteReader& r, DiskSection& s) noexcept {
  return r.read(s.type) && r.read(s.flags) && r.read(s.offset) && r.read(s.length) &&
         r.read(s.crc) && r.read(s.reserved);
}

void write_section(ByteWriter& w, const DiskSection& s) noexcept {
  w.write(s.type);
  w.write(s.flags);
  w.write(s.offset);
  w.write(s.length);
  w.write(s.crc);
  w.write(s.reserved);
}

bool all_zero(std::span<const std::byte> bytes) {
  for (std::byte b : bytes) {
    if (b != std::byte{0}) {
      return false;
    }
  }
  return true;
}

bool finite(float f) {
  return std::isfinite(f);
}

std::uint64_t align_up(std::uint64_t x) {
  return (x + (kSectionAlignment - 1)) & ~std::uint64_t{kSectionAlignment - 1};
}

std::uint64_t section_bytes(const LightFieldInfo& info, SectionType type) {
  const std::uint64_t per_map = type == SectionType::colour
                                    ? colour_map_bytes(info.codec, info.resolution)
                                    : depth_map_bytes(info.codec, info.resolution);
  return per_map * info.cameras;
}

}  // namespace

std::string_view LightFieldInfo::object_name() const noexcept {
  return {name.data(), ::strnlen(name.data(), name.size())};
}

bool LightFieldInfo::set_name(std::string_view n) noexcept {
  if (n.size() >= name.size()) {
    return false;
  }
  for (char c : n) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      return false;
    }
  }
  name.fill('\0');
  std::memcpy(name.data(), n.data(), n.size());
  return true;
}

expected<void, Error> validate(const LightFieldInfo& info) noexcept {
  if (info.level < 0 || info.level > kMaxIcosphereLevel ||
      info.cameras != icosphere_vertex_count(info.level)) {
    return unexpected(Error::invalid_header);
  }
  if (info.resolution < kMinResolution || info.resolution > kMaxResolution ||
      info.resolution % 4 != 0) {
    return unexpected(Error::invalid_header);
  }
  if (!from_value<Codec>(static_cast<std::uint32_t>(info.codec))) {
    return unexpected(Error::unsupported_codec);
  }
  const bool numbers_ok = finite(info.max_angle) && finite(info.camera_radius) &&
                          finite(info.object_radius) && finite(info.centre.x) &&
                          finite(info.centre.y) && finite(info.centre.z) && finite(info.scale) &&
                          finite(info.depth_near) && finite(info.depth_far);
  if (!numbers_ok || info.max_angle <= 0.0f ||
      info.max_angle > std::numbers::pi_v<float> / 2.0f + 1e-6f || info.object_radius <= 0.0f ||
      info.camera_radius <= info.object_radius || info.scale <= 0.0f || info.depth_near < 0.0f ||
      info.depth_far <= info.depth_near) {
    return unexpected(Error::invalid_header);
  }
  // The name must be terminated inside its field and printable.
  const std::size_t length = ::strnlen(info.name.data(), info.name.size());
  if (length == info.name.size()) {
    return unexpected(Error::invalid_header);
  }
  for (std::size_t i = 0; i < info.name.size(); ++i) {
    const auto c = static_cast<unsigned char>(info.name[i]);
    if ((i < length && (c < 0x20 || c == 0x7f)) || (i >= length && c != 0)) {
      return unexpected(Error::invalid_header);
    }
  }
  return {};
}

expected<LightFieldFile, Error> LightFieldFile::parse(std::span<const std::byte> bytes) {
  if (bytes.size() >= kMagic.size() &&
      std::memcmp(bytes.data(), kMagic.data(), kMagic.size()) != 0) {
    return unexpected(Error::bad_magic);
  }
  if (bytes.size() < kHeaderBytes) {
    return unexpected(Error::truncated);
  }
  ByteReader header(bytes);
  DiskHeader h;
  std::span<const std::byte> reserved;
  if (!read_header_fields(header, h, reserved) || !header.read(h.header_crc)) {
    return unexpected(Error::truncated);  // cannot happen: the size was checked
  }
  if (h.version != kLightFieldVersion) {
    return unexpected(Error::unsupported_version);
  }
  if (!crc32c_matches(h.header_crc, bytes.first(kHeaderCrcAt))) {
    return unexpected(Error::checksum_mismatch);
  }
  if (h.header_size != kHeaderBytes || !all_zero(reserved)) {
    return unexpected(Error::invalid_header);
  }
  if (!from_value<Codec>(h.codec)) {
    return unexpected(Error::unsupported_codec);
  }
  LightFieldInfo info;
  info.level =
      h.level <= static_cast<std::uint32_t>(kMaxIcosphereLevel) ? static_cast<int>(h.level) : -1;
  info.cameras = h.cameras;
  info.resolution = h.resolution;
  info.codec = static_cast<Codec>(h.codec);
  info.max_angle = h.max_angle;
  info.camera_radius = h.camera_radius;
  info.object_radius = h.object_radius;
  info.centre = {h.centre[0], h.centre[1], h.centre[2]};
  info.scale = h.scale;
  info.depth_near = h.depth_near;
  info.depth_far = h.depth_far;
  info.name = h.name;
  if (auto ok = validate(info); !ok) {
    return unexpected(ok.error());
  }
  if (h.section_count < 2 || h.section_count > kMaxSections) {
    return unexpected(Error::invalid_header);
  }
  const std::size_t table_end = kHeaderBytes + std::size_t{h.section_count} * kSectionBytes;
  if (bytes.size() < table_end) {
    return unexpected(Error::truncated);
  }
  const auto table = bytes.subspan(kHeaderBytes, table_end - kHeaderBytes);
  if (!crc32c_matches(h.table_crc, table)) {
    return unexpected(Error::checksum_mismatch);
  }

  LightFieldFile file;
  file.info_ = info;
  file.identity_ = h.header_crc;
  file.file_bytes_ = bytes.size();
  ByteReader entries(table);
  std::uint64_t previous_end = table_end;
  bool seen_colour = false;
  bool seen_depth = false;
  for (std::uint32_t i = 0; i < h.section_count; ++i) {
    DiskSection s;
    if (!read_section(entries, s)) {
      return unexpected(Error::truncated);  // cannot happen: the table's size was checked
    }
    if (s.flags != 0 || s.reserved != 0 || s.offset % kSectionAlignment != 0 ||
        s.offset < previous_end || s.offset - previous_end >= kSectionAlignment) {
      return unexpected(Error::invalid_header);  // out of order, overlapping or misaligned
    }
    if (s.offset > bytes.size() || s.length > bytes.size() - s.offset) {
      return unexpected(Error::truncated);
    }
    if (!all_zero(bytes.subspan(previous_end, s.offset - previous_end))) {
      return unexpected(Error::invalid_header);  // padding must be zero
    }
    const auto data = bytes.subspan(s.offset, s.length);
    std::span<const std::byte>* target = nullptr;
    bool* seen = nullptr;
    if (s.type == static_cast<std::uint32_t>(SectionType::colour)) {
      target = &file.colour_;
      seen = &seen_colour;
    } else if (s.type == static_cast<std::uint32_t>(SectionType::depth)) {
      target = &file.depth_;
      seen = &seen_depth;
    } else {
      return unexpected(Error::invalid_header);  // no other section types in version 1
    }
    if (*seen || s.length != section_bytes(info, static_cast<SectionType>(s.type))) {
      return unexpected(Error::invalid_header);
    }
    if (!crc32c_matches(s.crc, data)) {
      return unexpected(Error::checksum_mismatch);
    }
    *target = data;
    *seen = true;
    previous_end = s.offset + s.length;
  }
  if (!seen_colour || !seen_depth) {
    return unexpected(Error::invalid_header);
  }
  if (previous_end != bytes.size()) {
    return unexpected(Error::invalid_header);  // trailing bytes
  }
  return file;
}

expected<LightFieldFile, Error> LightFieldFile::open(const std::string& path) {
  auto mapped = MappedFile::open(path);
  if (!mapped) {
    return unexpected(Error::io_error);
  }
  auto file = parse(mapped->bytes());
  if (!file) {
    return unexpected(file.error());
  }
  // The spans point into the mapping, whose address does not change when it is moved.
  file->mapping_.emplace(std::move(*mapped));
  return file;
}

void LightFieldFile::release_resident() const noexcept {
  if (mapping_) {
    mapping_->release_resident();
  }
}

std::span<const std::byte> LightFieldFile::colour_map(std::uint32_t camera) const {
  LFR_ASSERT(camera < info_.cameras, "camera index out of range");
  const auto n = colour_map_bytes(info_.codec, info_.resolution);
  return colour_.subspan(camera * n, n);
}

std::span<const std::byte> LightFieldFile::depth_map(std::uint32_t camera) const {
  LFR_ASSERT(camera < info_.cameras, "camera index out of range");
  const auto n = depth_map_bytes(info_.codec, info_.resolution);
  return depth_.subspan(camera * n, n);
}

expected<std::string, Error> serialise_light_field(const LightFieldInfo& info,
                                                   std::span<const std::byte> colour,
                                                   std::span<const std::byte> depth) {
  if (auto ok = validate(info); !ok) {
    return unexpected(ok.error());
  }
  if (colour.size() != section_bytes(info, SectionType::colour) ||
      depth.size() != section_bytes(info, SectionType::depth)) {
    return unexpected(Error::invalid_argument);
  }
  constexpr std::uint32_t kSections = 2;
  const std::uint64_t table_end = kHeaderBytes + kSections * kSectionBytes;
  std::array<DiskSection, kSections> sections;
  sections[0] = {static_cast<std::uint32_t>(SectionType::colour),
                 0,
                 align_up(table_end),
                 colour.size(),
                 crc32c(colour),
                 0};
  sections[1] = {static_cast<std::uint32_t>(SectionType::depth),
                 0,
                 align_up(sections[0].offset + colour.size()),
                 depth.size(),
                 crc32c(depth),
                 0};

  DiskHeader h;
  h.magic = kMagic;
  h.version = kLightFieldVersion;
  h.header_size = kHeaderBytes;
  h.level = static_cast<std::uint32_t>(info.level);
  h.cameras = info.cameras;
  h.resolution = info.resolution;
  h.codec = static_cast<std::uint32_t>(info.codec);
  h.max_angle = info.max_angle;
  h.camera_radius = info.camera_radius;
  h.object_radius = info.object_radius;
  h.centre = {info.centre.x, info.centre.y, info.centre.z};
  h.scale = info.scale;
  h.depth_near = info.depth_near;
  h.depth_far = info.depth_far;
  h.section_count = kSections;
  h.name = info.name;

  // Zero-filled, so padding between sections is zero without being written.
  std::string out(sections[1].offset + depth.size(), '\0');
  const std::span<std::byte> file = std::as_writable_bytes(std::span(out));
  // The table first: the header holds its checksum.
  ByteWriter table(file.subspan(kHeaderBytes, kSections * kSectionBytes));
  for (const DiskSection& s : sections) {
    write_section(table, s);
  }
  h.table_crc = crc32c(table.written());
  ByteWriter header(file.first(kHeaderBytes));
  write_header_fields(header, h);
  header.write(crc32c(header.written()));
  LFR_ASSERT(table.ok() && table.remaining() == 0 && header.ok() && header.remaining() == 0,
             "light field header or table layout does not add up");
  std::copy(colour.begin(), colour.end(),
            file.begin() + static_cast<std::ptrdiff_t>(sections[0].offset));
  std::copy(depth.begin(), depth.end(),
            file.begin() + static_cast<std::ptrdiff_t>(sections[1].offset));
  return out;
}

expected<void, Error> write_light_field(const std::string& path, const LightFieldInfo& info,
                                        std::span<const std::byte> colour,
                                        std::span<const std::byte> depth) {
  auto bytes = serialise_light_field(info, colour, depth);
  if (!bytes) {
    return unexpected(bytes.error());
  }
  // Write to a temporary name and rename, so a reader never sees half a file.
  const std::string partial = path + ".partial";
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    out.write(bytes->data(), static_cast<std::streamsize>(bytes->size()));
    if (!out) {
      return unexpected(Error::io_error);
    }
  }
  if (std::rename(partial.c_str(), path.c_str()) != 0) {
    std::remove(partial.c_str());
    return unexpected(Error::io_error);
  }
  return {};
}

}  // namespace lfr::lf
