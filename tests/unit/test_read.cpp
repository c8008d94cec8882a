// read_bounded: every input file fg reads is a regular file, checked on the descriptor, and read
// with a limit checked while reading. No GPU.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "framegraph/core/read.hpp"

namespace fg {
namespace {
namespace read_test {

namespace fs = std::filesystem;

struct TempDir {
  fs::path dir;
  TempDir() {
    dir = fs::temp_directory_path() / ("fg_read_" + std::to_string(::getpid()) + "_" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

std::string first_message(const Diagnostics& d) { return d.items().empty() ? "" : d.items().front().message; }

TEST(ReadBounded, ReadsARegularFileWhole) {
  TempDir t;
  const auto p = (t.dir / "a.yaml").string();
  std::ofstream(p, std::ios::binary) << std::string("abc\0def", 7);
  Diagnostics d;
  const auto got = read_bounded(p, {16, "pipeline file", {}}, d);
  ASSERT_TRUE(got) << d.format();
  EXPECT_EQ(*got, std::string("abc\0def", 7));
  EXPECT_EQ(d.error_count(), 0);
}

TEST(ReadBounded, RefusesAFileOverTheLimitNamingIt) {
  TempDir t;
  const auto p = (t.dir / "big.yaml").string();
  std::ofstream(p, std::ios::binary) << std::string(17, 'x');
  Diagnostics d;
  EXPECT_FALSE(read_bounded(p, {16, "pipeline file", {}}, d));
  ASSERT_EQ(d.error_count(), 1);
  EXPECT_EQ(d.items().front().loc.file.str(), p);
  EXPECT_NE(first_message(d).find("pipeline file is larger than the limit of 16 bytes"), std::string::npos)
      << first_message(d);
}

TEST(ReadBounded, RefusesDirectoriesDevicesAndLinksToThem) {
  TempDir t;
  const auto link = (t.dir / "zero.yaml").string();
  fs::create_symlink("/dev/zero", link);
  Diagnostics d;
  EXPECT_FALSE(read_bounded(link, {1 << 20, "pipeline file", {}}, d));
  EXPECT_NE(first_message(d).find("a character device, not a regular file"), std::string::npos) << first_message(d);
  Diagnostics d2;
  EXPECT_FALSE(read_bounded(t.dir.string(), {1 << 20, "pipeline file", {}}, d2));
  EXPECT_NE(first_message(d2).find("a directory"), std::string::npos) << first_message(d2);
  Diagnostics d3;
  EXPECT_FALSE(read_bounded((t.dir / "none.yaml").string(), {1 << 20, "pipeline file", {}}, d3));
  EXPECT_NE(first_message(d3).find("file not found"), std::string::npos) << first_message(d3);
}

TEST(ReadBounded, RefusesAFifoWithoutWaitingForAWriter) {
  TempDir t;
  const auto p = (t.dir / "pipe.gltf").string();
  ASSERT_EQ(::mkfifo(p.c_str(), 0600), 0);
  Diagnostics d;
  EXPECT_FALSE(read_bounded(p, {1 << 20, "glTF scene", {}}, d));
  EXPECT_NE(first_message(d).find("a FIFO (named pipe), not a regular file"), std::string::npos) << first_message(d);
  EXPECT_EQ(regular_file_problem(p), first_message(d));
  // A blocking open would never return: the test would hang until ctest's timeout.
}

TEST(ReadBounded, RegularFileProblemIsEmptyForARegularFileAndGivesItsSize) {
  TempDir t;
  const auto p = (t.dir / "x.so").string();
  std::ofstream(p, std::ios::binary) << "12345";
  std::uint64_t size = 0;
  EXPECT_EQ(regular_file_problem(p, &size), "");
  EXPECT_EQ(size, 5u);
}

}  // namespace read_test
}  // namespace
}  // namespace fg
