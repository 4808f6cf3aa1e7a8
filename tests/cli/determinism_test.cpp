// SPDX-License-Identifier: MIT
// Determinism: the same command with the same seed writes byte-identical CSV files whatever the
// thread count. Extends eval_test.cpp (1 and 2 threads, two planners) to 3 threads and every
// planner, the learned one included, and train_test.cpp (decentralised train.csv and model.json)
// to the centralised mode with the periodic evaluation and the checkpoint.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "magex/core/files.hpp"
#include "magex/exp/trials_csv.hpp"
#include "test_support.hpp"

namespace magex {
namespace {

namespace fs = std::filesystem;

TEST(Determinism, EvalTrialsAreByteIdenticalFor1To3ThreadsWithEveryPlanner) {
  const fs::path base = testing::make_temp_dir("determinism");
  // A tiny model for the learned planner.
  {
    const auto o = testing::run_cli(
        "train --map-size 50x40 --map-seed 2 --episodes 3 --agents 1-2 --widths 8 --seed 4 -q "
        "--out " + (base / "model").string());
    ASSERT_EQ(o.code, 0) << o.output;
  }
  const std::string sweep =
      "eval --map-size 50x40 --map-seed 6 --agents 1-3 --trials 2 --no-wall-time -q "
      "--planners frontier,frontier-paper,graph-frontier,hungarian,mtsp,nearest,magdqn --model " +
      (base / "model" / "model.json").string();
  for (const char* threads : {"1", "2", "3"}) {
    const auto o = testing::run_cli(sweep + " --threads " + threads + " --out " +
                                    (base / threads).string());
    ASSERT_EQ(o.code, 0) << threads << " threads\n" << o.output;
  }
  const std::string one = read_file(base / "1" / "trials.csv");
  const auto rows = exp::read_trials_csv(base / "1" / "trials.csv");
  EXPECT_EQ(rows.size(), 7u * 3u * 2u);
  for (const auto& row : rows) EXPECT_EQ(row.status, "ok") << row.planner << " " << row.agents;
  for (const char* threads : {"2", "3"}) {
    EXPECT_EQ(read_file(base / threads / "trials.csv"), one) << threads << " threads";
    EXPECT_EQ(read_file(base / threads / "summary.csv"), read_file(base / "1" / "summary.csv"))
        << threads << " threads";
    EXPECT_EQ(read_file(base / threads / "summary.md"), read_file(base / "1" / "summary.md"))
        << threads << " threads";
  }
  std::error_code ec;
  fs::remove_all(base, ec);
}

TEST(Determinism, TrainingTwiceWritesTheSameLogsModelAndCheckpoint) {
  const fs::path base = testing::make_temp_dir("determinism");
  const std::string train =
      "train --map-size 50x40 --map-seed 2 --agents 1-3 --episodes 8 --batch 8 --widths 8 "
      "--seed 7 --eval-every 4 --eval-trials 2 --eval-agents 2 -q";
  for (const char* run : {"a", "b"}) {
    const auto o = testing::run_cli(train + " --out " + (base / run).string());
    ASSERT_EQ(o.code, 0) << o.output;
  }
  for (const char* file : {"train.csv", "eval.csv", "model.json", "checkpoint.bin"}) {
    EXPECT_EQ(read_file(base / "a" / file), read_file(base / "b" / file)) << file;
  }
  const std::string log = read_file(base / "a" / "train.csv");
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 9);  // header + 8 episodes
  std::error_code ec;
  fs::remove_all(base, ec);
}

}  // namespace
}  // namespace magex
