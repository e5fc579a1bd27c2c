#include "lfr/lf/storage/light_field_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include "lfr/lf/geometry/icosphere.hpp"
#include "lfr/platform/crc32c.hpp"

namespace {

using lfr::lf::Error;
using lfr::lf::LightFieldFile;
using lfr::lf::LightFieldInfo;

struct Sample {
  LightFieldInfo info;
  std::vector<std::byte> colour;
  std::vector<std::byte> depth;
};

Sample make_sample(int level = 0, std::uint32_t resolution = 8) {
  Sample s;
  s.info.level = level;
  s.info.cameras = lfr::lf::icosphere_vertex_count(level);
  s.info.resolution = resolution;
  s.info.codec = lfr::lf::Codec::raw;
  s.info.max_angle = 0.7f;
  s.info.camera_radius = 0.5f;
  s.info.object_radius = 0.2f;
  s.info.centre = {0.01f, -0.02f, 0.03f};
  s.info.scale = 0.001f;
  s.info.depth_near = 0.3f;
  s.info.depth_far = 0.7f;
  EXPECT_TRUE(s.info.set_name("duck"));
  std::mt19937 rng(11);
  s.colour.resize(std::size_t{s.info.cameras} * resolution * resolution * 3);
  s.depth.resize(std::size_t{s.info.cameras} * resolution * resolution * 2);
  for (auto& b : s.colour) {
    b = static_cast<std::byte>(rng());
  }
  for (auto& b : s.depth) {
    b = static_cast<std::byte>(rng());
  }
  return s;
}

std::string serialise(const Sample& s) {
  return lfr::lf::serialise_light_field(s.info, s.colour, s.depth).value();
}

std::span<const std::byte> as_bytes(const std::string& s) {
  return std::as_bytes(std::span<const char>(s.data(), s.size()));
}

void put_u32(std::string& file, std::size_t offset, std::uint32_t v) {
  std::memcpy(file.data() + offset, &v, 4);
}

// Re-seals the header after a deliberate edit, so that the check behind the CRC is reached.
void reseal_header(std::string& file) {
  put_u32(file, 252, lfr::crc32c(as_bytes(file).first(252)));
}

TEST(LightFieldFile, RoundTripsInMemory) {
  const Sample s = make_sample(1, 16);
  const std::string bytes = serialise(s);
  const auto file = LightFieldFile::parse(as_bytes(bytes)).value();
  const auto& info = file.info();
  EXPECT_EQ(info.level, 1);
  EXPECT_EQ(info.cameras, 42u);
  EXPECT_EQ(info.resolution, 16u);
  EXPECT_EQ(info.object_name(), "duck");
  EXPECT_EQ(info.centre.y, -0.02f);
  EXPECT_EQ(info.scale, 0.001f);
  ASSERT_EQ(file.colour().size(), s.colour.size());
  EXPECT_EQ(std::memcmp(file.colour().data(), s.colour.data(), s.colour.size()), 0);
  EXPECT_EQ(std::memcmp(file.depth().data(), s.depth.data(), s.depth.size()), 0);
  // Per-camera maps are consecutive.
  EXPECT_EQ(file.colour_map(41).data(), file.colour().data() + 41 * 16 * 16 * 3);
  EXPECT_EQ(file.depth_map(3).size(), 16u * 16u * 2u);
  // Sections are aligned for in-place use.
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(file.depth().data()) % 2, 0u);
}

TEST(LightFieldFile, RoundTripsThroughAMappedFile) {
  const Sample s = make_sample(0, 8);
  const std::string path =
      (std::filesystem::temp_directory_path() / ("lfr_lf_" + std::to_string(::getpid()) + ".lf"))
          .string();
  ASSERT_TRUE(lfr::lf::write_light_field(path, s.info, s.colour, s.depth));
  const auto file = LightFieldFile::open(path).value();
  EXPECT_EQ(file.file_bytes(), std::filesystem::file_size(path));
  EXPECT_EQ(std::memcmp(file.depth().data(), s.depth.data(), s.depth.size()), 0);
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
  std::filesystem::remove(path);
}

TEST(LightFieldFile, MissingFileIsAnIoError) {
  EXPECT_EQ(LightFieldFile::open("/nonexistent/x.lf").error(), Error::io_error);
}

TEST(LightFieldFile, EveryTruncationIsRejected) {
  const std::string bytes = serialise(make_sample());
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    const auto r = LightFieldFile::parse(as_bytes(bytes).first(n));
    ASSERT_FALSE(r.has_value()) << "accepted a file cut at " << n << " of " << bytes.size();
  }
  EXPECT_EQ(LightFieldFile::parse(as_bytes(bytes).first(100)).error(), Error::truncated);
  EXPECT_EQ(LightFieldFile::parse(as_bytes(bytes).first(bytes.size() - 1)).error(),
            Error::truncated);
}

TEST(LightFieldFile, EveryFlippedBitIsRejected) {
  std::string bytes = serialise(make_sample());
  for (std::size_t bit = 0; bit < bytes.size() * 8; ++bit) {
    bytes[bit / 8] = static_cast<char>(bytes[bit / 8] ^ (1 << (bit % 8)));
    const auto r = LightFieldFile::parse(as_bytes(bytes));
    bytes[bit / 8] = static_cast<char>(bytes[bit / 8] ^ (1 << (bit % 8)));
    ASSERT_FALSE(r.has_value()) << "accepted a flipped bit " << bit << " (byte " << bit / 8 << ")";
  }
  EXPECT_TRUE(LightFieldFile::parse(as_bytes(bytes)).has_value());
}

TEST(LightFieldFile, TrailingBytesAreRejected) {
  const std::string bytes = serialise(make_sample()) + std::string(1, '\0');
  EXPECT_EQ(LightFieldFile::parse(as_bytes(bytes)).error(), Error::invalid_header);
}

TEST(LightFieldFile, HeaderProblemsGetTheirOwnErrors) {
  const std::string clean = serialise(make_sample());
  {
    std::string f = clean;
    f[0] = 'X';
    EXPECT_EQ(LightFieldFile::parse(as_bytes(f)).error(), Error::bad_magic);
  }
  {
    std::string f = clean;
    put_u32(f, 8, 2);  // version
    reseal_header(f);
    EXPECT_EQ(LightFieldFile::parse(as_bytes(f)).error(), Error::unsupported_version);
  }
  {
    std::string f = clean;
    put_u32(f, 28, 9);  // codec
    reseal_header(f);
    EXPECT_EQ(LightFieldFile::parse(as_bytes(f)).error(), Error::unsupported_codec);
  }
  {
    std::string f = clean;
    put_u32(f, 20, 13);  // camera count that no icosphere level has
    reseal_header(f);
    EXPECT_EQ(LightFieldFile::parse(as_bytes(f)).error(), Error::invalid_header);
  }
  {
    std::string f = clean;
    put_u32(f, 24, 1u << 30);  // absurd resolution
    reseal_header(f);
    EXPECT_EQ(LightFieldFile::parse(as_bytes(f)).error(), Error::invalid_header);
  }
  {
    std::string f = clean;
    f[100] = 'x';  // inside the header, without resealing
    EXPECT_EQ(LightFieldFile::parse(as_bytes(f)).error(), Error::checksum_mismatch);
  }
  {
    std::string f = clean;
    f[f.size() - 1] = static_cast<char>(f[f.size() - 1] ^ 1);  // depth payload
    EXPECT_EQ(LightFieldFile::parse(as_bytes(f)).error(), Error::checksum_mismatch);
  }
}

TEST(LightFieldFile, ValidateRefusesInconsistentInfo) {
  auto expect_invalid = [](auto edit) {
    Sample s = make_sample();
    edit(s.info);
    EXPECT_FALSE(lfr::lf::validate(s.info).has_value());
    EXPECT_FALSE(lfr::lf::serialise_light_field(s.info, s.colour, s.depth).has_value());
  };
  expect_invalid([](LightFieldInfo& i) { i.object_radius = std::nanf(""); });
  expect_invalid([](LightFieldInfo& i) { i.object_radius = -1.0f; });
  expect_invalid([](LightFieldInfo& i) { i.camera_radius = 0.1f; });  // inside the object
  expect_invalid([](LightFieldInfo& i) { i.depth_far = i.depth_near; });
  expect_invalid([](LightFieldInfo& i) { i.max_angle = 2.0f; });
  expect_invalid([](LightFieldInfo& i) { i.resolution = 10; });  // not a multiple of 4
  expect_invalid([](LightFieldInfo& i) { i.level = 6; });
  expect_invalid([](LightFieldInfo& i) { i.name[5] = 'z'; });  // garbage after the NUL
  expect_invalid([](LightFieldInfo& i) { i.scale = std::numeric_limits<float>::infinity(); });
}

TEST(LightFieldFile, NamesMustFitAndBePrintable) {
  LightFieldInfo info;
  EXPECT_TRUE(info.set_name("ycb_scissors"));
  EXPECT_EQ(info.object_name(), "ycb_scissors");
  EXPECT_FALSE(info.set_name(std::string(64, 'a')));
  EXPECT_FALSE(info.set_name("tab\there"));
  EXPECT_EQ(info.object_name(), "ycb_scissors") << "a refused name changes nothing";
}

TEST(LightFieldFile, WriterRefusesMapsOfTheWrongSize) {
  Sample s = make_sample();
  s.depth.pop_back();
  EXPECT_EQ(lfr::lf::serialise_light_field(s.info, s.colour, s.depth).error(),
            Error::invalid_argument);
}

}  // namespace
