// SPDX-License-Identifier: MIT
// End-to-end tests of `magex view`: its files, and that its episodes are those of `magex trace`.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "magex/core/files.hpp"
#include "magex/exp/trials_csv.hpp"
#include "test_support.hpp"

namespace magex {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

const std::string kOptions = "--map-size 60x50 --agents 3 --planners frontier,hungarian --seed 4";

TEST(View, WritesThePageTheGifAndTheFilesOfTrace) {
  const auto dir = testing::make_temp_dir("cli-view") / "view";
  const auto o = testing::run_cli("view " + kOptions +
                                  " --gif --gif-planner hungarian "
                                  "--gif-frames 20 --out " +
                                  dir.string());
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_THAT(o.output, HasSubstr("index.html"));
  EXPECT_THAT(o.output, HasSubstr("20 frames (hungarian)"));
  for (const char* name : {"index.html", "episode.gif", "traces.png", "trials.csv",
                           "trace_frontier.csv", "trace_hungarian.csv", "map.pgm"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / name)) << name;
  }
  const std::string page = read_file(dir / "index.html");
  EXPECT_THAT(page, HasSubstr("\"planner\":\"frontier\""));
  EXPECT_THAT(page, HasSubstr("\"planner\":\"hungarian\""));
  EXPECT_THAT(page, HasSubstr("\"graph\":"));
  EXPECT_THAT(page, Not(HasSubstr("http")));
  EXPECT_EQ(read_file(dir / "episode.gif").substr(0, 6), "GIF89a");
  const auto rows = exp::read_trials_csv(dir / "trials.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].planner, "frontier");
  EXPECT_EQ(rows[1].status, "ok");
}

TEST(View, ShowsTheEpisodesThatTraceWrites) {
  const auto base = testing::make_temp_dir("cli-view");
  ASSERT_EQ(testing::run_cli("view " + kOptions + " --out " + (base / "view").string()).code, 0);
  ASSERT_EQ(testing::run_cli("trace " + kOptions + " --out " + (base / "trace").string()).code, 0);
  for (const char* name : {"trace_frontier.csv", "trace_hungarian.csv", "trials.csv", "map.pgm"}) {
    EXPECT_EQ(read_file(base / "view" / name), read_file(base / "trace" / name)) << name;
  }
  // The same seed gives the same page.
  ASSERT_EQ(testing::run_cli("view " + kOptions + " --out " + (base / "again").string()).code, 0);
  EXPECT_EQ(read_file(base / "view" / "index.html"), read_file(base / "again" / "index.html"));
}

TEST(View, AGivenStartIsUsed) {
  const auto dir = testing::make_temp_dir("cli-view") / "start";
  const auto o = testing::run_cli("view --map-size 60x50 --agents 2 --planners nearest --start " +
                                  std::string("3 3 --out ") + dir.string());
  ASSERT_EQ(o.code, 0) << o.output;
  const auto rows = exp::read_trials_csv(dir / "trials.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].start_x, 3);
  EXPECT_EQ(rows[0].start_y, 3);
  EXPECT_THAT(read_file(dir / "trace_nearest.csv"), HasSubstr("\n0,0.000000,3,3\n"));
}

// trace and view take only options the run reads: a planner option none of the chosen planners
// reads, the generated plan's options beside --map and (view) the GIF's options without --gif
// are refused with one line naming the option, before any folder is made.
TEST(View, TraceAndViewRefuseOptionsTheRunWouldNotRead) {
  const auto base = testing::make_temp_dir("cli-view");
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases = {
      {"trace --map-size 40x40 --planners hungarian,mtsp --frontier-beta 2",
       "option '--frontier-beta' is read by none of the planners hungarian,mtsp; drop it"},
      {"view --map-size 40x40 --planners frontier --rollout-candidates 3",
       "option '--rollout-candidates' is read by none of the planners frontier"},
      {"trace --map " + (base / "none.png").string() + " --map-seed 3 --planners hungarian",
       "option '--map-seed' sets the generated floor plan, which --map replaces"},
      {"view --map " + (base / "none.png").string() + " --map-size 50x40 --planners hungarian",
       "option '--map-size' sets the generated floor plan, which --map replaces"},
      {"view --map-size 40x40 --planners hungarian --gif-frames 20",
       "option '--gif-frames' = 20: needs --gif"},
      {"view --map-size 40x40 --planners hungarian --gif-scale 2",
       "option '--gif-scale' = 2: needs --gif"},
  };
  int k = 0;
  for (const Case& c : cases) {
    const auto dir = base / ("refused-" + std::to_string(k++));
    const auto o = testing::run_cli(c.args + " --out " + dir.string());
    EXPECT_EQ(o.code, 2) << c.args << "\n" << o.output;
    EXPECT_THAT(o.output, HasSubstr(c.message)) << c.args;
    EXPECT_EQ(std::count(o.output.begin(), o.output.end(), '\n'), 1) << o.output;
    EXPECT_FALSE(std::filesystem::exists(dir)) << c.args;
  }
  // An option one of the planners reads is taken (--frontier-beta by frontier).
  const auto read = testing::run_cli(
      "trace --map-size 40x40 --planners frontier,hungarian "
      "--frontier-beta 2 -q --out " +
      (base / "read").string());
  EXPECT_EQ(read.code, 0) << read.output;
}

}  // namespace
}  // namespace magex
