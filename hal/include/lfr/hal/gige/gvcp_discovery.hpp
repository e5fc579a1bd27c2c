#pragma once
// GigE Vision device discovery (GVCP DISCOVERY_CMD / DISCOVERY_ACK, GigE Vision 2.x 16.2):
// the command a host broadcasts (or sends to one address) on the camera network's control
// port, and the parser of the answers, which arrive from the network and are untrusted
// (fuzzed: tests/fuzz/gvcp_discovery_fuzz.cpp). The acknowledge's payload is the device's
// bootstrap registers 0x0000-0x00f7: versions, MAC and IP configuration, and the
// manufacturer, model, version, serial number and user-defined name strings.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "lfr/hal/error.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr::hal {

inline constexpr std::size_t kGvcpDiscoveryCmdBytes = 8;
inline constexpr std::size_t kGvcpDiscoveryAckBytes = 8 + 0xf8;

// A fixed-size string from a register block: at most N bytes, NUL-padded there; here always
// NUL-terminated, with bytes outside printable ASCII replaced by '?'.
template <std::size_t N>
struct GvcpString {
  std::array<char, N + 1> text{};
  [[nodiscard]] std::string_view view() const noexcept { return text.data(); }
};

struct GvcpDeviceInfo {
  std::uint16_t spec_major = 0;
  std::uint16_t spec_minor = 0;
  std::array<std::uint8_t, 6> mac{};
  std::uint32_t current_ip = 0;  // host order: 0x7f000001 is 127.0.0.1
  std::uint32_t subnet_mask = 0;
  GvcpString<32> manufacturer;
  GvcpString<32> model;
  GvcpString<32> version;
  GvcpString<16> serial;
  GvcpString<16> user_name;
};

// The command: flags ask for an acknowledge and allow it to come by broadcast (a device on
// another subnet can still answer).
[[nodiscard]] std::array<std::uint8_t, kGvcpDiscoveryCmdBytes> gvcp_discovery_cmd(
    std::uint16_t request_id) noexcept;

// One datagram's answer: protocol_error unless it is a successful DISCOVERY_ACK for
// `request_id` with the whole payload.
[[nodiscard]] expected<GvcpDeviceInfo, Error> parse_gvcp_discovery_ack(
    std::span<const std::uint8_t> datagram, std::uint16_t request_id) noexcept;

// The device `name` means: its serial number or its user-defined name, exactly.
[[nodiscard]] bool gvcp_device_is(const GvcpDeviceInfo& device, std::string_view name) noexcept;

}  // namespace lfr::hal
