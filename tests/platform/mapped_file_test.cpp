#include "lfr/platform/mapped_file.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

std::string temp_path(const char* name) {
  return (std::filesystem::temp_directory_path() /
          (std::string("lfr_mapped_") + std::to_string(::getpid()) + "_" + name))
      .string();
}

TEST(MappedFile, MapsTheWholeFileContents) {
  const std::string path = temp_path("contents");
  {
    std::ofstream f(path, std::ios::binary);
    f << "light field bytes";
  }
  auto file = lfr::MappedFile::open(path).value();
  ASSERT_EQ(file.size(), 17u);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(file.bytes().data()), file.size()),
            "light field bytes");
  lfr::MappedFile moved = std::move(file);
  EXPECT_EQ(moved.size(), 17u);
  EXPECT_EQ(file.size(), 0u);  // NOLINT(bugprone-use-after-move)
  std::filesystem::remove(path);
}

// The process's resident pages (statm's second field).
long resident_pages() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  long size = 0;
  long resident = 0;
  if (f == nullptr) {
    return -1;
  }
  const int read = std::fscanf(f, "%ld %ld", &size, &resident);
  std::fclose(f);
  return read == 2 ? resident : -1;
}

// Released pages leave the process and come back, the same bytes, when read again.
TEST(MappedFile, ReleasedPagesLeaveTheProcessAndReadTheSameAgain) {
  const std::string path = temp_path("release");
  constexpr std::size_t kBytes = std::size_t{4} << 20;
  {
    std::ofstream f(path, std::ios::binary);
    for (std::size_t i = 0; i < kBytes; ++i) {
      f.put(static_cast<char>((i * 7) % 251));
    }
  }
  const auto file = lfr::MappedFile::open(path).value();
  const auto sum = [&] {
    std::size_t s = 0;
    bool same = true;
    for (std::size_t i = 0; i < kBytes; ++i) {
      const auto b = static_cast<std::size_t>(file.bytes()[i]);
      same = same && b == (i * 7) % 251;
      s += b;
    }
    return same ? s : 0;
  };
  const std::size_t first = sum();
  ASSERT_NE(first, 0u);
  const long touched = resident_pages();
  file.release_resident();
  const long released = resident_pages();
  ASSERT_GT(released, 0) << "/proc/self/statm unreadable";
  const long page = ::sysconf(_SC_PAGESIZE);
  EXPECT_GE(touched - released, static_cast<long>(kBytes / 2) / page)
      << "at least half the file's pages left the process";
  EXPECT_EQ(sum(), first);
  lfr::MappedFile::open(path).value().release_resident();  // twice, or never read: harmless
  std::filesystem::remove(path);
}

TEST(MappedFile, EmptyFileGivesAnEmptySpan) {
  const std::string path = temp_path("empty");
  { std::ofstream f(path, std::ios::binary); }
  auto file = lfr::MappedFile::open(path).value();
  EXPECT_TRUE(file.bytes().empty());
  file.release_resident();
  std::filesystem::remove(path);
}

TEST(MappedFile, MissingFilesAndDirectoriesAreIoErrors) {
  EXPECT_EQ(lfr::MappedFile::open("/nonexistent/lfr/file").error(), lfr::Error::io_error);
  EXPECT_EQ(lfr::MappedFile::open(std::filesystem::temp_directory_path().string()).error(),
            lfr::Error::io_error);
}

}  // namespace
