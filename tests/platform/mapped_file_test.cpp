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

TEST(MappedFile, EmptyFileGivesAnEmptySpan) {
  const std::string path = temp_path("empty");
  { std::ofstream f(path, std::ios::binary); }
  auto file = lfr::MappedFile::open(path).value();
  EXPECT_TRUE(file.bytes().empty());
  std::filesystem::remove(path);
}

TEST(MappedFile, MissingFilesAndDirectoriesAreIoErrors) {
  EXPECT_EQ(lfr::MappedFile::open("/nonexistent/lfr/file").error(), lfr::Error::io_error);
  EXPECT_EQ(lfr::MappedFile::open(std::filesystem::temp_directory_path().string()).error(),
            lfr::Error::io_error);
}

}  // namespace
