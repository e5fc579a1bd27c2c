#include "lfr/hal/gige/gvcp_discovery.hpp"

#include "lfr/platform/byte_order.hpp"

namespace lfr::hal {
namespace {

constexpr std::uint8_t kKey = 0x42;
constexpr std::uint8_t kFlagAcknowledge = 0x01;
constexpr std::uint8_t kFlagAllowBroadcastAck = 0x10;
constexpr std::uint16_t kDiscoveryCmd = 0x0002;
constexpr std::uint16_t kDiscoveryAck = 0x0003;
constexpr std::size_t kPayloadBytes = 0xf8;

template <std::size_t N>
GvcpString<N> string_at(const std::uint8_t* p) noexcept {
  GvcpString<N> s;
  for (std::size_t i = 0; i < N && p[i] != 0; ++i) {
    s.text[i] = p[i] >= 0x20 && p[i] < 0x7f ? static_cast<char>(p[i]) : '?';
  }
  return s;
}

}  // namespace

std::array<std::uint8_t, kGvcpDiscoveryCmdBytes> gvcp_discovery_cmd(
    std::uint16_t request_id) noexcept {
  // key, flags, command, payload length 0, request id
  std::array<std::uint8_t, kGvcpDiscoveryCmdBytes> cmd = {
      kKey, static_cast<std::uint8_t>(kFlagAcknowledge | kFlagAllowBroadcastAck)};
  put_be16(cmd.data() + 2, kDiscoveryCmd);
  put_be16(cmd.data() + 4, 0);
  put_be16(cmd.data() + 6, request_id);
  return cmd;
}

expected<GvcpDeviceInfo, Error> parse_gvcp_discovery_ack(std::span<const std::uint8_t> datagram,
                                                         std::uint16_t request_id) noexcept {
  // Header: status, answer, payload length, acknowledge id; the payload may be followed by
  // padding, never shorter.
  if (datagram.size() < 8) {
    return unexpected(Error::protocol_error);
  }
  const std::uint8_t* h = datagram.data();
  if (get_be16(h) != 0 || get_be16(h + 2) != kDiscoveryAck || get_be16(h + 4) < kPayloadBytes ||
      get_be16(h + 6) != request_id || datagram.size() < 8 + std::size_t{get_be16(h + 4)}) {
    return unexpected(Error::protocol_error);
  }
  const std::uint8_t* p = h + 8;
  GvcpDeviceInfo d;
  d.spec_major = get_be16(p);
  d.spec_minor = get_be16(p + 2);
  d.mac = {p[0x0a], p[0x0b], p[0x0c], p[0x0d], p[0x0e], p[0x0f]};
  d.current_ip = get_be32(p + 0x24);
  d.subnet_mask = get_be32(p + 0x34);
  d.manufacturer = string_at<32>(p + 0x48);
  d.model = string_at<32>(p + 0x68);
  d.version = string_at<32>(p + 0x88);
  d.serial = string_at<16>(p + 0xd8);
  d.user_name = string_at<16>(p + 0xe8);
  return d;
}

bool gvcp_device_is(const GvcpDeviceInfo& device, std::string_view name) noexcept {
  return !name.empty() && (device.serial.view() == name || device.user_name.view() == name);
}

}  // namespace lfr::hal
