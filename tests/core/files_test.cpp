// SPDX-License-Identifier: MIT
#include "magex/core/files.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "magex/core/cell.hpp"
#include "magex/core/error.hpp"
#include "test_support.hpp"

namespace magex {
namespace {

using ::testing::HasSubstr;

TEST(Files, AtomicWriteReplacesContentsAndLeavesNoTemporary) {
  const auto dir = testing::make_temp_dir("files");
  const auto path = dir / "out.txt";
  write_file_atomic(path, "first");
  write_file_atomic(path, "second");
  EXPECT_EQ(read_file(path), "second");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST(Files, AtomicWriteIntoMissingFolderNamesThePath) {
  try {
    write_file_atomic("/nonexistent-magex-folder/x.txt", "x");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent-magex-folder/x.txt"));
    EXPECT_THAT(e.what(), HasSubstr("cannot create"));
  }
}

TEST(Files, ReadMissingFileSaysSo) {
  try {
    read_file("/nonexistent-magex-file");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent-magex-file: no such file");
  }
}

TEST(Files, ReadRefusesFolderAndOversizedFile) {
  const auto dir = testing::make_temp_dir("files");
  EXPECT_THROW(read_file(dir), InputError);
  write_file_atomic(dir / "big", std::string(100, 'x'));
  try {
    read_file(dir / "big", 10);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("larger than the limit of 10 bytes"));
  }
}

TEST(Files, AppendLineDurableAppends) {
  const auto dir = testing::make_temp_dir("files");
  append_line_durable(dir / "log.csv", "a,b");
  append_line_durable(dir / "log.csv", "c,d");
  EXPECT_EQ(read_file(dir / "log.csv"), "a,b\nc,d\n");
}

TEST(Files, EnsureDirectoryRefusesAFile) {
  const auto dir = testing::make_temp_dir("files");
  ensure_directory(dir / "a" / "b");
  EXPECT_TRUE(std::filesystem::is_directory(dir / "a" / "b"));
  write_file_atomic(dir / "f", "x");
  EXPECT_THROW(ensure_directory(dir / "f"), InputError);
}

TEST(Errors, MessagesFollowTheGrammar) {
  EXPECT_STREQ(InputError("maps/office.pgm", "expected max grey value 255, found 65536", 2).what(),
               "maps/office.pgm:2: expected max grey value 255, found 65536");
  EXPECT_STREQ(InputError("a.csv", "bad", 3, 7).what(), "a.csv:3:7: bad");
  EXPECT_STREQ(ConfigError("sensor_range_cells", "-3", "must be >= 0").what(),
               "option 'sensor_range_cells' = -3: must be >= 0");
}

TEST(Cell, DistancesAreOctileAndEuclidean) {
  EXPECT_DOUBLE_EQ(octile_distance({0, 0}, {3, 1}), 2.0 + std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(octile_distance({0, 0}, {-2, -2}), 2.0 * std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(euclidean_distance({0, 0}, {3, 4}), 5.0);
}

}  // namespace
}  // namespace magex
