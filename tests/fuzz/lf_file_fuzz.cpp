// libFuzzer target: the .lf loader must reject any malformed input with an error value and
// never crash, read out of bounds or hang. Built by the `fuzz` preset (clang), where
// checksums are not enforced so that mutations reach the checks behind them.
#include <cstddef>
#include <cstdint>
#include <span>

#include "lfr/lf/storage/light_field_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto bytes = std::as_bytes(std::span(data, size));
  const auto file = lfr::lf::LightFieldFile::parse(bytes);
  if (file) {
    // Everything a valid file hands out must lie inside the input.
    const auto* begin = bytes.data();
    const auto* end = bytes.data() + bytes.size();
    const auto inside = [&](std::span<const std::byte> s) {
      return s.data() >= begin && s.data() + s.size() <= end;
    };
    if (!inside(file->colour()) || !inside(file->depth()) ||
        !inside(file->colour_map(file->info().cameras - 1)) ||
        !inside(file->depth_map(file->info().cameras - 1))) {
      __builtin_trap();
    }
  }
  return 0;
}
