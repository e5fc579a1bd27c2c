#pragma once
// How a light field's parabolic maps are stored. Sizes are fixed by codec and resolution,
// so a file's section lengths can be checked before anything is read.

#include <cstdint>
#include <optional>
#include <string_view>

namespace lfr::lf {

enum class Codec : std::uint32_t {
  raw = 0,  // colour RGB8 (3 bytes/texel), depth uint16 (2 bytes/texel)
};

[[nodiscard]] std::string_view codec_name(Codec c) noexcept;
[[nodiscard]] std::optional<Codec> codec_from_name(std::string_view name) noexcept;
[[nodiscard]] bool is_known_codec(std::uint32_t value) noexcept;

// Bytes of one camera's colour / depth map at `resolution` x `resolution`.
[[nodiscard]] std::uint64_t colour_map_bytes(Codec c, std::uint32_t resolution) noexcept;
[[nodiscard]] std::uint64_t depth_map_bytes(Codec c, std::uint32_t resolution) noexcept;

// Depth is stored as uint16 over [near, far] of the light field; this value means "the ray
// from the camera through this texel misses the object".
inline constexpr std::uint16_t kDepthEmpty = 0xFFFF;
inline constexpr std::uint16_t kDepthMaxCode = 0xFFFE;

}  // namespace lfr::lf
