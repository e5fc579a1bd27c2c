#include "lfr/lf/codec.hpp"

namespace lfr::lf {

std::string_view codec_name(Codec c) noexcept {
  switch (c) {
    case Codec::raw:
      return "raw";
  }
  return "unknown";
}

std::optional<Codec> codec_from_name(std::string_view name) noexcept {
  if (name == "raw") {
    return Codec::raw;
  }
  return std::nullopt;
}

bool is_known_codec(std::uint32_t value) noexcept {
  return value == static_cast<std::uint32_t>(Codec::raw);
}

std::uint64_t colour_map_bytes(Codec c, std::uint32_t resolution) noexcept {
  const std::uint64_t texels = std::uint64_t{resolution} * resolution;
  switch (c) {
    case Codec::raw:
      return texels * 3;
  }
  return 0;
}

std::uint64_t depth_map_bytes(Codec c, std::uint32_t resolution) noexcept {
  const std::uint64_t texels = std::uint64_t{resolution} * resolution;
  switch (c) {
    case Codec::raw:
      return texels * 2;
  }
  return 0;
}

}  // namespace lfr::lf
