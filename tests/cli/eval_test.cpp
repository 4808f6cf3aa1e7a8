// SPDX-License-Identifier: MIT
// `magex eval` end to end: bad input, byte-identical output, resume after SIGKILL.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "magex/core/files.hpp"
#include "magex/exp/trials_csv.hpp"
#include "test_support.hpp"

namespace magex {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

using Outcome = testing::CliOutcome;

Outcome magex_eval_cli(const std::string& args) {
  return testing::run_cli(args);
}

// A small, quick sweep on a generated map.
const std::string kSmall =
    "eval --map-size 60x50 --map-seed 3 --agents 1-3 --trials 3 "
    "--planners graph-frontier,hungarian --no-wall-time -q";

std::string last_line(const std::string& text) {
  std::string t = text;
  while (!t.empty() && t.back() == '\n') t.pop_back();
  const auto pos = t.rfind('\n');
  return pos == std::string::npos ? t : t.substr(pos + 1);
}

TEST(Eval, BadArgumentsGiveOneErrorLine) {
  const struct {
    std::string args;
    int code;
    std::string message;
  } cases[] = {
      {"--planners hungarain", 2, "unknown planner 'hungarain'; known:"},
      {"--agents 5-2", 2, "inverted range"},
      {"--agents 0", 2, "at least 1 agent"},
      {"--agents x", 2, "expected N or MIN-MAX"},
      {"--agents ''", 2, "agents"},
      {"--trials 0", 2, "'--trials' = 0: must be >= 1"},
      {"--map /nonexistent/lab.png", 3, "/nonexistent/lab.png: no such file"},
  };
  for (const auto& c : cases) {
    const auto o =
        magex_eval_cli("eval " + c.args + " --out " + testing::make_temp_dir("eval").string());
    EXPECT_EQ(o.code, c.code) << c.args << "\n" << o.output;
    EXPECT_THAT(o.output, StartsWith("error: ")) << c.args;
    EXPECT_EQ(std::count(o.output.begin(), o.output.end(), '\n'), 1) << c.args << "\n" << o.output;
    EXPECT_THAT(o.output, HasSubstr(c.message)) << c.args;
  }
}

TEST(Eval, SweepFinishesEveryTrialAndWritesSummaries) {
  const auto dir = testing::make_temp_dir("eval") / "out";
  const auto o = magex_eval_cli(kSmall + " --out " + dir.string());
  ASSERT_EQ(o.code, 0) << o.output;
  const auto rows = exp::read_trials_csv(dir / "trials.csv");
  ASSERT_EQ(rows.size(), 2u * 3u * 3u);
  for (const auto& row : rows) {
    EXPECT_EQ(row.status, "ok") << row.planner << " " << row.agents << " " << row.trial;
    EXPECT_DOUBLE_EQ(row.coverage, 1.0);
    ASSERT_TRUE(row.lower_bound.has_value());
    EXPECT_LE(*row.lower_bound, row.makespan + 1e-9);
    EXPECT_FALSE(row.wall_s.has_value());
  }
  // The same starts for every planner and team size.
  for (const auto& row : rows) {
    EXPECT_EQ(row.start_x, rows[static_cast<std::size_t>(row.trial)].start_x);
    EXPECT_EQ(row.start_y, rows[static_cast<std::size_t>(row.trial)].start_y);
  }
  for (const char* f : {"summary.md", "summary.csv", "eval_config.json", "manifest.json"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  }
  EXPECT_THAT(read_file(dir / "summary.md"), HasSubstr("| hungarian |"));
}

TEST(Eval, OutputIsByteIdenticalWhateverTheThreadCount) {
  const auto a = testing::make_temp_dir("eval") / "a";
  const auto b = testing::make_temp_dir("eval") / "b";
  ASSERT_EQ(magex_eval_cli(kSmall + " --threads 1 --out " + a.string()).code, 0);
  ASSERT_EQ(magex_eval_cli(kSmall + " --threads 2 --out " + b.string()).code, 0);
  EXPECT_EQ(read_file(a / "trials.csv"), read_file(b / "trials.csv"));
  EXPECT_EQ(read_file(a / "summary.csv"), read_file(b / "summary.csv"));
}

TEST(Eval, RerunReusesFinishedTrials) {
  const auto dir = testing::make_temp_dir("eval") / "out";
  ASSERT_EQ(magex_eval_cli(kSmall + " --out " + dir.string()).code, 0);
  const std::string first = read_file(dir / "trials.csv");
  const auto o = magex_eval_cli(kSmall + " --out " + dir.string());
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_THAT(last_line(o.output), HasSubstr("0 trials run, 18 reused"));
  EXPECT_EQ(read_file(dir / "trials.csv"), first);
}

TEST(Eval, FolderOfAnotherConfigurationIsRefused) {
  const auto dir = testing::make_temp_dir("eval") / "out";
  ASSERT_EQ(magex_eval_cli(kSmall + " --out " + dir.string()).code, 0);
  const std::string before = read_file(dir / "trials.csv");
  const auto o = magex_eval_cli(kSmall + " --seed 1 --out " + dir.string());
  EXPECT_EQ(o.code, 3);
  EXPECT_THAT(o.output,
              HasSubstr("holds results of a different configuration (--seed was 0, now 1)"));
  EXPECT_EQ(read_file(dir / "trials.csv"), before);
}

// eval_config.json records the model file a learned planner loads: without --model the product
// model's path, not ""; a sweep without a learned planner keeps "" (the classical results).
TEST(Eval, TheConfigRecordsTheModelFileALearnedPlannerLoads) {
  const auto dir = testing::make_temp_dir("eval");
  const std::string sweep =
      "eval --map-size 40x40 --map-seed 2 --agents 2 --trials 1 "
      "--no-wall-time -q --planners ";
  ASSERT_EQ(magex_eval_cli(sweep + "hungarian,magdqn --out " + (dir / "learned").string()).code, 0);
  ASSERT_EQ(magex_eval_cli(sweep + "hungarian --out " + (dir / "classical").string()).code, 0);
  const auto model_of = [](const std::filesystem::path& folder) {
    return nlohmann::json::parse(read_file(folder / "eval_config.json")).at("model");
  };
  const std::string loaded = model_of(dir / "learned").get<std::string>();
  ASSERT_FALSE(loaded.empty());
  EXPECT_THAT(loaded, ::testing::EndsWith("magdqn.json"));
  EXPECT_EQ(read_file(loaded),
            read_file(std::filesystem::path(MAGEX_SOURCE_DIR) / "models" / "magdqn.json"));
  EXPECT_EQ(model_of(dir / "classical"), "");
  // Given, the file is recorded as given.
  const std::string given =
      (std::filesystem::path(MAGEX_SOURCE_DIR) / "models" / "magdqn.json").string();
  ASSERT_EQ(
      magex_eval_cli(sweep + "magdqn --model " + given + " --out " + (dir / "given").string()).code,
      0);
  EXPECT_EQ(model_of(dir / "given"), given);
}

TEST(Eval, KilledRunResumesToTheSameResults) {
  const auto base = testing::make_temp_dir("eval");
  const std::string sweep =
      "eval --map-size 80x60 --map-seed 4 --agents 1-4 --trials 4 "
      "--planners frontier,graph-frontier,hungarian --no-wall-time -q --threads 2";
  ASSERT_EQ(magex_eval_cli(sweep + " --out " + (base / "whole").string()).code, 0);
  const std::string whole = read_file(base / "whole" / "trials.csv");
  const auto total_rows = exp::read_trials_csv(base / "whole" / "trials.csv").size();

  // Start the same sweep, SIGKILL it once a few rows are on disk, then resume it.
  const auto cut = base / "cut";
  const std::string script =
      "bash -c '" + testing::cli_path() + " " + sweep + " --out " + cut.string() +
      " & pid=$!; for i in $(seq 1 600); do n=$(cat " + (cut / "trials.csv").string() +
      " 2>/dev/null | wc -l); if [ \"$n\" -ge 4 ]; then break; fi; sleep 0.01; done; "
      "kill -9 $pid; wait $pid; exit 0'";
  ASSERT_EQ(testing::run_command(script), 0);
  const auto partial = exp::read_trials_csv(cut / "trials.csv");
  ASSERT_LT(partial.size(), total_rows) << "the run finished before it could be killed";
  const auto o = magex_eval_cli(sweep + " --out " + cut.string());
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_EQ(read_file(cut / "trials.csv"), whole);
}

}  // namespace
}  // namespace magex
