// GVCP discovery: the command's bytes, and the acknowledge parser against an answer laid out
// by hand from the GigE Vision bootstrap registers; every malformed answer refused.
#include "lfr/hal/gige/gvcp_discovery.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

namespace {

using lfr::hal::Error;
using lfr::hal::parse_gvcp_discovery_ack;

constexpr std::uint16_t kId = 0x1234;

void put(std::vector<std::uint8_t>& b, std::size_t at, const char* text) {
  std::memcpy(b.data() + at, text, std::strlen(text));
}

// An answer as a device sends it: header, then registers 0x0000-0x00f7.
std::vector<std::uint8_t> ack() {
  std::vector<std::uint8_t> b(lfr::hal::kGvcpDiscoveryAckBytes, 0);
  b[2] = 0x00;
  b[3] = 0x03;  // DISCOVERY_ACK
  b[4] = 0x00;
  b[5] = 0xf8;
  b[6] = 0x12;
  b[7] = 0x34;
  std::uint8_t* p = b.data() + 8;
  p[1] = 2;  // spec 2.1
  p[3] = 1;
  const std::uint8_t mac[6] = {0x00, 0x11, 0x1c, 0xab, 0xcd, 0xef};
  std::memcpy(p + 0x0a, mac, 6);
  const std::uint8_t ip[4] = {192, 168, 7, 42};
  std::memcpy(p + 0x24, ip, 4);
  const std::uint8_t mask[4] = {255, 255, 255, 0};
  std::memcpy(p + 0x34, mask, 4);
  put(b, 8 + 0x48, "Allied Vision");
  put(b, 8 + 0x68, "Mako G-319C");
  put(b, 8 + 0x88, "00.01.53");
  put(b, 8 + 0xd8, "DEV_000F31");
  put(b, 8 + 0xe8, "front-left");
  return b;
}

TEST(GvcpDiscovery, TheCommandAsksForAnAcknowledgeThatMayComeByBroadcast) {
  const auto cmd = lfr::hal::gvcp_discovery_cmd(0xbeef);
  const std::uint8_t expected[8] = {0x42, 0x11, 0x00, 0x02, 0x00, 0x00, 0xbe, 0xef};
  EXPECT_EQ(std::memcmp(cmd.data(), expected, 8), 0);
}

TEST(GvcpDiscovery, ParsesEveryFieldOfAnAnswer) {
  const auto b = ack();
  const auto d = parse_gvcp_discovery_ack(b, kId).value();
  EXPECT_EQ(d.spec_major, 2u);
  EXPECT_EQ(d.spec_minor, 1u);
  EXPECT_EQ(d.mac, (std::array<std::uint8_t, 6>{0x00, 0x11, 0x1c, 0xab, 0xcd, 0xef}));
  EXPECT_EQ(d.current_ip, 0xc0a8072au);
  EXPECT_EQ(d.subnet_mask, 0xffffff00u);
  EXPECT_EQ(d.manufacturer.view(), "Allied Vision");
  EXPECT_EQ(d.model.view(), "Mako G-319C");
  EXPECT_EQ(d.version.view(), "00.01.53");
  EXPECT_EQ(d.serial.view(), "DEV_000F31");
  EXPECT_EQ(d.user_name.view(), "front-left");
  EXPECT_TRUE(lfr::hal::gvcp_device_is(d, "DEV_000F31"));
  EXPECT_TRUE(lfr::hal::gvcp_device_is(d, "front-left"));
  EXPECT_FALSE(lfr::hal::gvcp_device_is(d, "DEV_000F3"));
  EXPECT_FALSE(lfr::hal::gvcp_device_is(d, ""));
}

TEST(GvcpDiscovery, FullLengthAndUnprintableStringsStayBoundedAndReadable) {
  auto b = ack();
  std::memset(b.data() + 8 + 0xd8, 'S', 16);  // no NUL: the field's whole length
  b[8 + 0xe8] = 0x07;                         // a control character
  b[8 + 0xe9] = 0xff;
  b[8 + 0xea] = 'x';
  b[8 + 0xeb] = 0;
  const auto d = parse_gvcp_discovery_ack(b, kId).value();
  EXPECT_EQ(d.serial.view(), std::string(16, 'S'));
  EXPECT_EQ(d.user_name.view(), "??x");
}

TEST(GvcpDiscovery, RefusesEveryTruncationAndAnyOtherAnswer) {
  const auto good = ack();
  for (std::size_t n = 0; n < good.size(); ++n) {
    EXPECT_EQ(parse_gvcp_discovery_ack({good.data(), n}, kId).error(), Error::protocol_error) << n;
  }
  EXPECT_EQ(parse_gvcp_discovery_ack(good, kId + 1).error(), Error::protocol_error);  // not ours
  auto failed = good;
  failed[1] = 0x01;  // a status other than success
  EXPECT_EQ(parse_gvcp_discovery_ack(failed, kId).error(), Error::protocol_error);
  auto other = good;
  other[3] = 0x81;  // READREG_ACK
  EXPECT_EQ(parse_gvcp_discovery_ack(other, kId).error(), Error::protocol_error);
  auto short_payload = good;
  short_payload[5] = 0xf4;  // says its payload is shorter than the registers
  EXPECT_EQ(parse_gvcp_discovery_ack(short_payload, kId).error(), Error::protocol_error);
  auto padded = good;
  padded.resize(padded.size() + 16, 0);  // trailing padding is fine
  EXPECT_TRUE(parse_gvcp_discovery_ack(padded, kId));
}

}  // namespace
