#pragma once
// The .lf file: one light field, loaded by mmap and used in place.
//
// Layout (little-endian):
//   [0, 256)          header: magic "LFRLF\r\n\x1a", version, header size, camera level and
//                     count, map resolution, codec, parabolic cone, camera-sphere radius,
//                     object name/radius/centre/scale, depth range, section count, the
//                     section table's CRC32C and, last, the header's own CRC32C
//   [256, 256+32n)    section table: per section type, offset, length, CRC32C
//   sections          each at a 64-byte aligned offset; padding bytes are zero; the file
//                     ends exactly where the last section ends
// Every field and every size is checked before use; any mismatch is an error value. Files
// carry no paths. Sections: colour maps and depth maps, one map per camera, camera i at
// offset i * map_bytes.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include <glm/vec3.hpp>

#include "lfr/lf/error.hpp"
#include "lfr/lf/storage/codec.hpp"
#include "lfr/platform/expected.hpp"
#include "lfr/platform/mapped_file.hpp"

namespace lfr::lf {

inline constexpr std::uint32_t kLightFieldVersion = 1;
inline constexpr std::size_t kLightFieldNameCapacity = 64;  // bytes, NUL included

struct LightFieldInfo {
  int level = 0;  // icosphere level; cameras = 10 * 4^level + 2
  std::uint32_t cameras = 0;
  std::uint32_t resolution = 0;  // maps are resolution x resolution texels
  Codec codec = Codec::raw;
  float max_angle = 0.0f;      // parabolic cone half-angle, radians (pi/2: hemisphere)
  float camera_radius = 0.0f;  // metres from the centre to every camera
  float object_radius = 0.0f;  // metres, bounding sphere
  glm::vec3 centre{};          // bounding-sphere centre, model units
  float scale = 1.0f;          // metres per model unit
  float depth_near = 0.0f;     // metres: uint16 depth code 0
  float depth_far = 0.0f;      // metres: uint16 depth code kDepthMaxCode
  std::array<char, kLightFieldNameCapacity> name{};  // NUL-terminated

  [[nodiscard]] std::string_view object_name() const noexcept;
  // Sets the name; false when it is too long or holds control characters.
  bool set_name(std::string_view n) noexcept;
};

// The checks every loader applies to a header, also used by writers before they write.
[[nodiscard]] expected<void, Error> validate(const LightFieldInfo& info) noexcept;

class LightFieldFile {
 public:
  // Maps and validates a file.
  static expected<LightFieldFile, Error> open(const std::string& path);
  // Validates bytes the caller keeps alive (tests, fuzzing, embedded images).
  static expected<LightFieldFile, Error> parse(std::span<const std::byte> bytes);

  [[nodiscard]] const LightFieldInfo& info() const noexcept { return info_; }
  [[nodiscard]] std::span<const std::byte> colour() const noexcept { return colour_; }
  [[nodiscard]] std::span<const std::byte> depth() const noexcept { return depth_; }
  [[nodiscard]] std::span<const std::byte> colour_map(std::uint32_t camera) const;
  [[nodiscard]] std::span<const std::byte> depth_map(std::uint32_t camera) const;
  [[nodiscard]] std::size_t file_bytes() const noexcept { return file_bytes_; }
  // For a renderer that holds its own copy of the maps (decoded, or uploaded to the GPU): the
  // file's pages are given back to the kernel. The spans stay valid (a later read brings the
  // bytes back from the file); nothing for parsed bytes the caller holds.
  void release_resident() const noexcept;
  // What tells this light field from every other: the header's CRC32C, which covers the
  // section table's, which covers every section's, so any change to the file changes it.
  // Databases trained from a light field record it (not its path) and refuse another.
  [[nodiscard]] std::uint32_t identity() const noexcept { return identity_; }

 private:
  LightFieldFile() = default;

  std::optional<MappedFile> mapping_;
  LightFieldInfo info_;
  std::span<const std::byte> colour_;
  std::span<const std::byte> depth_;
  std::size_t file_bytes_ = 0;
  std::uint32_t identity_ = 0;
};

// Writes a light field (offline). `colour` and `depth` hold all cameras' maps, camera-major,
// exactly as LightFieldFile returns them.
expected<void, Error> write_light_field(const std::string& path, const LightFieldInfo& info,
                                        std::span<const std::byte> colour,
                                        std::span<const std::byte> depth);

// The whole file in memory (what write_light_field writes), for tests and tools.
expected<std::string, Error> serialise_light_field(const LightFieldInfo& info,
                                                   std::span<const std::byte> colour,
                                                   std::span<const std::byte> depth);

}  // namespace lfr::lf
