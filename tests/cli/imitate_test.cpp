// SPDX-License-Identifier: MIT
// `magex demonstrate` and `magex imitate` end to end: the held-out split, resume that gives the
// files of an uninterrupted run, and a model the magdqn planner reads.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "magex/core/files.hpp"
#include "test_support.hpp"

namespace magex {
namespace {

using ::testing::HasSubstr;

const std::string kSplits = std::string(MAGEX_SOURCE_DIR) + "/configs/splits.json";
const std::string kDemo =
    "demonstrate --map-size 60x50 --map-seed 3 --agents 1-3 --seed 4 -q --splits " + kSplits;

TEST(Demonstrate, RefusesMapsOfTheTestSplit) {
  MAGEX_REQUIRE_SHARED_MAPS(maps);
  const auto dir = testing::make_temp_dir("demonstrate-split");
  const testing::CliStreams r = testing::run_cli_streams(
      "demonstrate --map " + (maps / "lab_a.png").string() + " --crop --downsample 6 --splits " +
      kSplits + " --out " + (dir / "out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("demonstrate may use only train or validation maps"));
  EXPECT_THAT(r.err, HasSubstr("lab_a.png (test)"));
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "demos.bin"));
}

TEST(Demonstrate, AResumedRunWritesTheFileOfAnUninterruptedOneAndImitateTrainsOnIt) {
  const auto dir = testing::make_temp_dir("demonstrate");
  const std::string whole = (dir / "whole").string();
  const std::string parts = (dir / "parts").string();
  ASSERT_EQ(testing::run_cli(kDemo + " --episodes 4 --out " + whole).code, 0);
  ASSERT_EQ(testing::run_cli(kDemo + " --episodes 2 --out " + parts).code, 0);
  const testing::CliOutcome again = testing::run_cli(kDemo + " --episodes 4 --out " + parts);
  EXPECT_EQ(again.code, 3);  // the folder holds files: refused without --resume
  ASSERT_EQ(testing::run_cli(kDemo + " --episodes 4 --resume --out " + parts).code, 0);
  EXPECT_EQ(read_file(dir / "whole" / "demos.bin"), read_file(dir / "parts" / "demos.bin"));

  // imitate: two epochs at once, or one and a resume, give the same model; eval reads it.
  const std::string imitate =
      "imitate --demos " + whole + " --widths 4 --chebyshev-order 2 --learned-prior --batch 16 -q";
  ASSERT_EQ(testing::run_cli(imitate + " --epochs 2 --out " + (dir / "a").string()).code, 0);
  ASSERT_EQ(testing::run_cli(imitate + " --epochs 1 --out " + (dir / "b").string()).code, 0);
  ASSERT_EQ(testing::run_cli(imitate + " --epochs 2 --resume --out " + (dir / "b").string()).code,
            0);
  EXPECT_EQ(read_file(dir / "a" / "model.json"), read_file(dir / "b" / "model.json"));
  EXPECT_EQ(read_file(dir / "a" / "imitate.csv"), read_file(dir / "b" / "imitate.csv"));
  EXPECT_THAT(read_file(dir / "a" / "model.json"), HasSubstr("\"learned_prior\":true"));
  const testing::CliOutcome eval = testing::run_cli(
      "eval --map-size 60x50 --map-seed 5 --planners hungarian,magdqn --agents 2 --trials 1 "
      "--threads 1 -q --model " +
      (dir / "a" / "model.json").string() + " --out " + (dir / "eval").string());
  EXPECT_EQ(eval.code, 0) << eval.output;

  const testing::CliStreams missing = testing::run_cli_streams(
      "imitate --demos " + (dir / "nothing").string() + " --out " + (dir / "c").string());
  EXPECT_EQ(missing.code, 3);
  EXPECT_THAT(missing.err, HasSubstr("no such file"));
}

}  // namespace
}  // namespace magex
