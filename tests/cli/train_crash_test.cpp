// SPDX-License-Identifier: MIT
// Crash safety of `magex train`: a run killed with SIGKILL at seeded random moments and resumed
// with --resume each time keeps whole rows in train.csv, leaves a checkpoint that loads, and ends
// with the same train.csv and model.json, byte for byte, as a run that was never interrupted.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "magex/core/files.hpp"
#include "magex/learn/model_file.hpp"
#include "test_support.hpp"

namespace magex {
namespace {

namespace fs = std::filesystem;
using ::testing::StartsWith;

constexpr int kEpisodes = 40;
// Small and quick: about 10 ms per episode in Release, a checkpoint every 3 episodes.
const std::string kCrashTrain = "train --map-size 50x40 --map-seed 2 --agents 1-3 --episodes " +
                                std::to_string(kEpisodes) +
                                " --batch 8 --widths 8 --checkpoint-every 3 --seed 11 -q";
constexpr int kTrainColumns = 11;

std::vector<std::string> lines_of(const std::string& text, bool* torn) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    if (end == std::string::npos) {
      *torn = true;
      return out;
    }
    out.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  *torn = false;
  return out;
}

/// Number of complete rows of train.csv (0 when absent); checks that they are whole and in order.
int check_train_csv(const fs::path& path) {
  if (!fs::exists(path)) return 0;
  bool torn = false;
  const auto lines = lines_of(read_file(path), &torn);
  EXPECT_FALSE(torn) << path << " ends with a partial line";
  if (lines.empty()) return 0;
  EXPECT_THAT(lines[0], StartsWith("episode,map,agents,"));
  for (std::size_t i = 1; i < lines.size(); ++i) {
    EXPECT_EQ(std::count(lines[i].begin(), lines[i].end(), ','), kTrainColumns - 1)
        << "row " << i << ": " << lines[i];
    EXPECT_THAT(lines[i], StartsWith(std::to_string(i - 1) + ",")) << "row " << i;
  }
  return static_cast<int>(lines.size()) - 1;
}

TEST(TrainCrash, KilledAndResumedRunEndsAsAnUninterruptedOne) {
  const auto started = std::chrono::steady_clock::now();
  const fs::path base = testing::make_temp_dir("train-crash");
  const fs::path whole = base / "whole";
  const fs::path cut = base / "cut";
  {
    const auto o = testing::run_cli(kCrashTrain + " --out " + whole.string());
    ASSERT_EQ(o.code, 0) << o.output;
  }
  const std::string whole_csv = read_file(whole / "train.csv");
  const std::string whole_model = read_file(whole / "model.json");
  ASSERT_EQ(check_train_csv(whole / "train.csv"), kEpisodes);

  std::mt19937 rng(20261213);  // seeded: the same kill points (in rows written) every run
  int killed = 0;
  std::string kill_points;  // rows on disk after each kill, for the test's XML report
  for (int round = 0; round < 6; ++round) {
    // Kill once the log has reached a seeded number of rows beyond what it holds now, plus a
    // seeded delay of up to 15 ms, so that some kills land inside an episode, some inside a
    // checkpoint write.
    const int have = check_train_csv(cut / "train.csv");
    const int target = std::min(kEpisodes - 1, have + 1 + static_cast<int>(rng() % 8));
    const auto delay = std::chrono::microseconds(rng() % 15000);
    const int pid =
        testing::spawn_cli(kCrashTrain + (round > 0 ? " --resume" : "") + " --out " + cut.string());
    ASSERT_GT(pid, 0);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (testing::is_running(pid) && std::chrono::steady_clock::now() < deadline) {
      std::error_code ec;
      const auto size = fs::file_size(cut / "train.csv", ec);
      if (!ec && size > 0) {
        const std::string text = read_file(cut / "train.csv");
        if (std::count(text.begin(), text.end(), '\n') - 1 >= target) break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    std::this_thread::sleep_for(delay);
    const bool was_killed = testing::kill_cli(pid);
    if (was_killed) ++killed;
    SCOPED_TRACE("round " + std::to_string(round));

    // What a kill leaves: whole rows only, and files that load.
    const int rows = check_train_csv(cut / "train.csv");
    kill_points += (kill_points.empty() ? "" : " ") + std::to_string(rows);
    if (!was_killed) kill_points += "(finished)";
    if (fs::exists(cut / "model.json")) {
      EXPECT_NO_THROW(learn::load_model(cut / "model.json", std::nullopt));
    }
  }
  EXPECT_GE(killed, 3) << "most runs should have been killed before they finished";

  // A row of an episode after the last checkpoint and a torn last line, as a kill in the middle
  // of a write would leave it: the resume must drop both.
  ASSERT_TRUE(fs::exists(cut / "train.csv"));
  append_line_durable(cut / "train.csv", "999,generated,1,0.5,-1,2,1,0,1,0,ok");
  write_file_atomic(cut / "train.csv", read_file(cut / "train.csv") + "1000,genera");

  // Resume to the end; the checkpoint left by the last kill must load.
  const auto o = testing::run_cli(kCrashTrain + " --resume --out " + cut.string());
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_EQ(check_train_csv(cut / "train.csv"), kEpisodes);
  EXPECT_EQ(read_file(cut / "train.csv"), whole_csv);
  EXPECT_EQ(read_file(cut / "model.json"), whole_model);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  RecordProperty("wall_s", std::to_string(wall));
  RecordProperty("rows_after_each_kill", kill_points);
  std::error_code ec;
  fs::remove_all(base, ec);
}

}  // namespace
}  // namespace magex
