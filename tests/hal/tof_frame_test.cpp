// The ToF wire format: round trip, and every kind of malformed frame refused with its reason.
#include "lfr/hal/tof/tof_frame.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "lfr/platform/crc32c.hpp"

namespace {

using lfr::hal::TofFrameError;
using lfr::hal::TofFrameHeader;

struct Frame {
  TofFrameHeader header;
  std::vector<std::uint16_t> samples;
  std::vector<std::uint8_t> bytes;
};

Frame make_frame(std::uint16_t w = 5, std::uint16_t h = 3) {
  Frame f;
  f.header.sequence = 77;
  f.header.device_time_ns = 0x0102030405060708ULL;
  f.header.trigger_id = 9;
  f.header.modulation_hz = 30'000'000;
  f.header.exposure_us = 850;
  f.header.temperature_centi_c = -1234;
  f.header.width = w;
  f.header.height = h;
  for (std::size_t i = 0; i < lfr::hal::kTofPhases * w * h; ++i) {
    f.samples.push_back(static_cast<std::uint16_t>((i * 37) % 4096));
  }
  f.bytes.resize(lfr::hal::tof_frame_bytes(w, h));
  EXPECT_EQ(lfr::hal::write_tof_frame(f.header, f.samples, f.bytes).value(), f.bytes.size());
  return f;
}

void put32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) {
    p[i] = static_cast<std::uint8_t>(v >> (8 * i));
  }
}

// Re-seals the header (or payload) after a deliberate change, so the check behind the
// checksum is the one that fails.
void reseal_header(std::vector<std::uint8_t>& b) {
  put32(b.data() + 60, lfr::crc32c(std::as_bytes(std::span(b.data(), 60))));
}
void reseal_payload(std::vector<std::uint8_t>& b) {
  const std::size_t n = b.size() - lfr::hal::kTofHeaderBytes - 4;
  put32(b.data() + b.size() - 4,
        lfr::crc32c(std::as_bytes(std::span(b.data() + lfr::hal::kTofHeaderBytes, n))));
}

TofFrameError error_of(const std::vector<std::uint8_t>& b) {
  const auto r = lfr::hal::parse_tof_frame(b);
  EXPECT_FALSE(r);
  return r ? TofFrameError::truncated : r.error();
}

TEST(TofFrame, RoundTripKeepsEveryFieldAndSample) {
  const Frame f = make_frame();
  const auto v = lfr::hal::parse_tof_frame(f.bytes).value();
  EXPECT_EQ(v.header.sequence, 77u);
  EXPECT_EQ(v.header.device_time_ns, 0x0102030405060708ULL);
  EXPECT_EQ(v.header.trigger_id, 9u);
  EXPECT_EQ(v.header.modulation_hz, 30'000'000u);
  EXPECT_EQ(v.header.exposure_us, 850u);
  EXPECT_EQ(v.header.temperature_centi_c, -1234);
  EXPECT_EQ(v.header.width, 5);
  EXPECT_EQ(v.header.height, 3);
  for (std::size_t p = 0; p < 4; ++p) {
    for (std::size_t i = 0; i < 15; ++i) {
      ASSERT_EQ(v.sample(p, i), f.samples[p * 15 + i]);
    }
  }
}

TEST(TofFrame, MagicAndLayoutAreAsDocumented) {
  const Frame f = make_frame();
  EXPECT_EQ(f.bytes[0], 'L');
  EXPECT_EQ(f.bytes[3], 'F');
  EXPECT_EQ(f.bytes[34], 5);  // width, little-endian
  EXPECT_EQ(f.bytes[38], 4);  // phases
  EXPECT_EQ(f.bytes[39], 12);
  EXPECT_EQ(f.bytes.size(), 64u + 4 * 15 * 2 + 4);
  // The first sample of phase 0 follows the header.
  EXPECT_EQ(f.bytes[64] | (f.bytes[65] << 8), f.samples[0]);
}

TEST(TofFrame, TrailingBytesOfATransferAreIgnored) {
  Frame f = make_frame();
  f.bytes.resize(f.bytes.size() + 100, 0xAB);
  EXPECT_TRUE(lfr::hal::parse_tof_frame(f.bytes));
}

TEST(TofFrame, TruncatedFramesAreRefused) {
  const Frame f = make_frame();
  for (const std::size_t keep : {std::size_t{0}, std::size_t{10}, std::size_t{63}, std::size_t{64},
                                 f.bytes.size() - 5, f.bytes.size() - 1}) {
    const std::vector<std::uint8_t> cut(f.bytes.begin(),
                                        f.bytes.begin() + static_cast<std::ptrdiff_t>(keep));
    EXPECT_EQ(error_of(cut), TofFrameError::truncated) << keep;
  }
}

TEST(TofFrame, WrongMagicOrVersionIsRefused) {
  Frame f = make_frame();
  f.bytes[1] = 'X';
  EXPECT_EQ(error_of(f.bytes), TofFrameError::bad_magic);
  f = make_frame();
  f.bytes[4] = 2;
  EXPECT_EQ(error_of(f.bytes), TofFrameError::bad_version);
}

TEST(TofFrame, ChecksumsCatchFlippedBits) {
  Frame f = make_frame();
  f.bytes[9] ^= 0x10;  // the sequence number
  EXPECT_EQ(error_of(f.bytes), TofFrameError::header_checksum);
  f = make_frame();
  f.bytes[70] ^= 0x01;  // a sample
  EXPECT_EQ(error_of(f.bytes), TofFrameError::payload_checksum);
}

TEST(TofFrame, FieldsOutOfRangeAreRefusedEvenWithAGoodChecksum) {
  const auto refused = [](auto change) {
    Frame f = make_frame();
    change(f.bytes);
    reseal_header(f.bytes);
    return error_of(f.bytes);
  };
  EXPECT_EQ(refused([](auto& b) { b[34] = 0, b[35] = 0; }), TofFrameError::bad_header);  // width 0
  EXPECT_EQ(refused([](auto& b) { b[38] = 3; }), TofFrameError::bad_header);             // phases
  EXPECT_EQ(refused([](auto& b) { b[39] = 16; }), TofFrameError::bad_header);            // bits
  EXPECT_EQ(refused([](auto& b) { b[40] ^= 2; }), TofFrameError::bad_header);  // payload size
  EXPECT_EQ(refused([](auto& b) { b[50] = 1; }), TofFrameError::bad_header);   // reserved
  EXPECT_EQ(refused([](auto& b) { put32(b.data() + 24, 10); }), TofFrameError::bad_header);
  // A size the bytes do not hold: the payload is then truncated.
  EXPECT_EQ(refused([](auto& b) {
              b[36] = 200;
              put32(b.data() + 40, 4 * 5 * 200 * 2);
            }),
            TofFrameError::truncated);
}

TEST(TofFrame, SamplesAbove12BitsAreRefused) {
  Frame f = make_frame();
  f.bytes[64 + 7] = 0x10;  // the fourth sample's high byte: bit 12
  reseal_payload(f.bytes);
  EXPECT_EQ(error_of(f.bytes), TofFrameError::sample_range);
}

TEST(TofFrame, WriterRefusesWhatTheParserWould) {
  Frame f = make_frame();
  std::vector<std::uint8_t> small(f.bytes.size() - 1);
  EXPECT_FALSE(lfr::hal::write_tof_frame(f.header, f.samples, small));
  f.samples[3] = 4096;
  EXPECT_FALSE(lfr::hal::write_tof_frame(f.header, f.samples, f.bytes));
  f.samples.pop_back();
  EXPECT_FALSE(lfr::hal::write_tof_frame(f.header, f.samples, f.bytes));
  TofFrameHeader h = make_frame().header;
  h.width = 0;
  EXPECT_FALSE(lfr::hal::write_tof_frame(h, {}, f.bytes));
}

}  // namespace
