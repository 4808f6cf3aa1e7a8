// SPDX-License-Identifier: MIT
// The committed Table I results reproduce byte for byte (wall_s aside): a part of each sweep,
// rerun and checked against the committed rows with `magex compare-trials --subset` (the whole
// sweeps are tests/identity, labelled slow). Also the command's own behaviour.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "magex/core/files.hpp"
#include "test_support.hpp"

namespace magex {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string source_file(const std::string& relative) {
  return (std::filesystem::path(MAGEX_SOURCE_DIR) / relative).string();
}

// Reruns `planners` on lab_b_scan (cropped, downsampled by 6, as Table I) for 1-3 agents and
// trials 0-1, and checks every row against the committed trials.csv of `results`.
void expect_rows_reproduce(const std::filesystem::path& maps, const std::string& planners,
                           const std::string& extra, const std::string& results) {
  const auto out = testing::make_temp_dir("table1") / "run";
  const auto run =
      testing::run_cli("eval --map " + (maps / "lab_b_scan.png").string() +
                       " --crop --downsample 6 --agents 1-3 --trials 2 --planners " + planners +
                       " " + extra + " --threads 2 -q --out " + out.string());
  ASSERT_EQ(run.code, 0) << run.output;
  const auto check = testing::run_cli("compare-trials " + (out / "trials.csv").string() + " " +
                                      source_file(results + "/trials.csv") + " --subset");
  EXPECT_EQ(check.code, 0) << check.output;
  const auto planner_count = 1 + std::count(planners.begin(), planners.end(), ',');
  EXPECT_THAT(check.output,
              HasSubstr("identical: " + std::to_string(3 * 2 * planner_count) + " rows"));
}

TEST(Table1Identity, ClassicalRowsReproduce) {
  MAGEX_REQUIRE_SHARED_MAPS(maps);
  expect_rows_reproduce(maps, "frontier,graph-frontier,hungarian,mtsp", "",
                        "results/table1-classical");
}

TEST(Table1Identity, FrontierPaperRowsReproduce) {
  MAGEX_REQUIRE_SHARED_MAPS(maps);
  expect_rows_reproduce(maps, "frontier-paper", "", "results/table1-frontier-paper");
}

TEST(Table1Identity, ShippedModelRowsReproduce) {
  MAGEX_REQUIRE_SHARED_MAPS(maps);
  expect_rows_reproduce(maps, "hungarian,magdqn", "--model " + source_file("models/magdqn.json"),
                        "results/table1-magdqn");
}

const std::string kHeader =
    "map,planner,agents,trial,seed,start_x,start_y,mean_distance,makespan,lower_bound,coverage,"
    "decisions,wall_s,status,explored_rule\n";

TEST(CompareTrials, IgnoresTheGivenColumnsAndReportsTheFirstDifference) {
  const auto dir = testing::make_temp_dir("compare");
  write_file_atomic(dir / "a.csv", kHeader +
                                       "m,hungarian,2,0,0,1,2,10.0000,12.0000,5.0000,1.000000,7,"
                                       "0.5000,ok,segment\n"
                                       "m,hungarian,2,1,0,3,4,11.0000,13.0000,5.0000,1.000000,8,"
                                       "0.6000,ok,segment\n");
  write_file_atomic(dir / "b.csv", kHeader +
                                       "m,hungarian,2,0,0,1,2,10.0000,12.0000,5.0000,1.000000,7,"
                                       "0.9000,ok,segment\n"
                                       "m,hungarian,2,1,0,3,4,11.0000,13.5000,5.0000,1.000000,8,"
                                       "0.1000,ok,segment\n");
  const std::string a = (dir / "a.csv").string();
  const std::string b = (dir / "b.csv").string();
  const auto differ = testing::run_cli_streams("compare-trials " + a + " " + b);
  EXPECT_EQ(differ.code, 1);
  EXPECT_THAT(differ.out, HasSubstr("a.csv:3 (map m planner hungarian agents 2 trial 1): column "
                                    "'makespan' is '13.0000', in " +
                                    b + " '13.5000'"));
  EXPECT_THAT(differ.err, StartsWith("error: trials differ: 1 of 2 rows of " + a));
  // Without makespan the files agree; without ignoring anything wall_s differs too.
  const auto same = testing::run_cli("compare-trials " + a + " " + b + " --ignore wall_s,makespan");
  EXPECT_EQ(same.code, 0) << same.output;
  EXPECT_THAT(same.output, HasSubstr("identical: 2 rows, 13 of 15 columns compared"));
  EXPECT_EQ(testing::run_cli("compare-trials " + a + " " + b + " --ignore ''").code, 1);
  // --subset matches rows by map, planner, agents and trial, in any order.
  write_file_atomic(dir / "c.csv", kHeader +
                                       "m,hungarian,2,0,0,1,2,10.0000,12.0000,5.0000,1.000000,7,"
                                       "0.2000,ok,segment\n");
  EXPECT_EQ(
      testing::run_cli("compare-trials " + (dir / "c.csv").string() + " " + b + " --subset").code,
      0);
  EXPECT_EQ(testing::run_cli("compare-trials " + (dir / "c.csv").string() + " " + b).code, 1);
}

TEST(CompareTrials, RefusesBadInputWithOneErrorLine) {
  const auto dir = testing::make_temp_dir("compare");
  write_file_atomic(dir / "a.csv", kHeader);
  write_file_atomic(dir / "other.csv", "map,planner\nm,x\n");
  write_file_atomic(dir / "short.csv", kHeader + "m,hungarian,2\n");
  const std::string a = (dir / "a.csv").string();
  const struct {
    std::string args;
    int code;
    std::string message;
  } cases[] = {
      {a + " " + (dir / "other.csv").string(), 3, "has another header than"},
      {(dir / "short.csv").string() + " " + a, 3, "short.csv:2: row has 3 columns, expected 15"},
      {a + " " + a + " --ignore nosuch", 3, "has no column 'nosuch'"},
      {a + " /nonexistent.csv", 2, "nonexistent.csv"},
  };
  for (const auto& c : cases) {
    const auto o = testing::run_cli("compare-trials " + c.args);
    EXPECT_EQ(o.code, c.code) << c.args << "\n" << o.output;
    EXPECT_THAT(o.output, StartsWith("error: ")) << c.args;
    EXPECT_THAT(o.output, HasSubstr(c.message)) << c.args;
  }
}

}  // namespace
}  // namespace magex
