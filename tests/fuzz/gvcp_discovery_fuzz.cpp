// libFuzzer target: the GVCP discovery acknowledge parser reads datagrams off the camera
// network; it must refuse anything malformed and never read out of bounds, and what it
// accepts must carry terminated, printable strings.
#include <cstddef>
#include <cstdint>
#include <span>

#include "lfr/hal/gige/gvcp_discovery.hpp"

namespace {

template <std::size_t N>
void check(const lfr::hal::GvcpString<N>& s) {
  if (s.text[N] != 0 || s.view().size() > N) {
    __builtin_trap();
  }
  for (const char c : s.view()) {
    if (c < 0x20 || c >= 0x7f) {
      __builtin_trap();
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The request id is the datagram's own (bytes 6-7), so that mutations reach the payload.
  const std::uint16_t id =
      size >= 8 ? static_cast<std::uint16_t>((data[6] << 8) | data[7]) : std::uint16_t{0};
  const auto d = lfr::hal::parse_gvcp_discovery_ack(std::span(data, size), id);
  if (d) {
    check(d->manufacturer);
    check(d->model);
    check(d->version);
    check(d->serial);
    check(d->user_name);
    (void)lfr::hal::gvcp_device_is(*d, "LFR-SIM-0");
  }
  return 0;
}
