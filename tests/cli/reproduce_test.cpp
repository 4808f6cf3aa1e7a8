// SPDX-License-Identifier: MIT
// `magex reproduce` end to end on the embedded map (the shared maps are hidden from it).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "magex/core/files.hpp"
#include "magex/exp/trials_csv.hpp"
#include "test_support.hpp"

namespace magex {
namespace {

using ::testing::HasSubstr;

const std::string kNoShared = "MAGEX_SHARED_DIR=/nonexistent-shared ";

testing::CliOutcome reproduce(const std::string& args) {
  testing::CliOutcome o;
  // Run from a folder without ../shared/maps so that the embedded default is used.
  o.code = testing::run_command("cd / && " + kNoShared + testing::cli_path() + " reproduce " + args,
                                &o.output);
  return o;
}

TEST(Reproduce, QuickRunWritesTheReportFiguresAndTrials) {
  const auto dir = testing::make_temp_dir("repro") / "out";
  const auto o = reproduce("--quick -q --out " + dir.string());
  ASSERT_EQ(o.code, 0) << o.output;
  const std::string report = read_file(dir / "REPORT.md");
  EXPECT_THAT(report, HasSubstr("## Table I: distance per agent"));
  EXPECT_THAT(report, HasSubstr("| Hungarian (paper) | 1.000 | 1.000 | 1.000 | 1.000 |"));
  EXPECT_THAT(report, HasSubstr("| hungarian (ours) | 1.000 |"));
  const auto rows = exp::read_trials_csv(dir / "eval" / "trials.csv");
  EXPECT_EQ(rows.size(), 5u * 4u * 3u);  // planners (magdqn too) x team sizes 1-4 x trials
  // Trained here (the committed model is out of reach from /): both modes, Figure 5 from
  // scratch, and the centralised model in Table I and Figure 4.
  EXPECT_THAT(report, HasSubstr("| magdqn (ours) |"));
  EXPECT_THAT(report, HasSubstr("## Figure 5: centralised against decentralised learning"));
  EXPECT_THAT(report, HasSubstr("| centralised | [model.json](train/centralised/model.json)"));
  for (const char* f : {"train/centralised/model.json", "train/centralised/train.csv",
                        "train/centralised/checkpoint.bin", "train/decentralised/model.json",
                        "train/decentralised/model-agent3.json", "figure5/figure5.csv",
                        "figure5/figure5.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  }
  const std::string curves = read_file(dir / "figure5" / "figure5.csv");
  EXPECT_THAT(curves, HasSubstr("centralised,1,30,10,"));
  EXPECT_THAT(curves, HasSubstr("decentralised,2,30,10,"));
  std::size_t magdqn_rows = 0;
  for (const auto& row : rows) magdqn_rows += row.planner == "magdqn" ? 1 : 0;
  EXPECT_EQ(magdqn_rows, 4u * 3u);
  for (const auto& row : rows) EXPECT_EQ(row.status, "ok");
  for (const char* f : {"maps", "figures", "manifest.json"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  }
  bool has_fig3 = false;
  for (const auto& e : std::filesystem::directory_iterator(dir / "maps")) {
    has_fig3 |= std::filesystem::exists(e.path() / "segments.png");
  }
  EXPECT_TRUE(has_fig3);

  // A rerun with the same folder reuses every stage and leaves the trials as they were.
  const std::string trials = read_file(dir / "eval" / "trials.csv");
  const auto again = reproduce("--quick -q --out " + dir.string());
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_THAT(again.output, HasSubstr("table1"));
  EXPECT_THAT(again.output, HasSubstr("(reused)"));
  EXPECT_EQ(read_file(dir / "eval" / "trials.csv"), trials);
  EXPECT_THAT(again.output, HasSubstr("training"));

  // Another configuration in the same folder is refused, naming the folder's record.
  const auto other = reproduce("--quick -q --train-episodes 41 --out " + dir.string());
  EXPECT_EQ(other.code, 3) << other.output;
  EXPECT_THAT(other.output, HasSubstr("reproduce_config.json: the folder holds a run of another "
                                      "configuration; use another --out"));
}

// The team recipe trains a team-acting model under the joint rule and says so in the report.
TEST(Reproduce, TeamRecipeTrainsATeamActingModel) {
  const auto dir = testing::make_temp_dir("repro_team") / "out";
  const auto o = reproduce(
      "--quick -q --recipe team --train-episodes 6 --figure5-episodes 4 "
      "--figure5-agents 1 --out " +
      dir.string());
  ASSERT_EQ(o.code, 0) << o.output;
  const std::string report = read_file(dir / "REPORT.md");
  EXPECT_THAT(report, HasSubstr("features `paper+territory` with the distance prior, decision "
                                "rule `team` (trained under `joint`), reward `team-distance`, "
                                "Monte Carlo returns"));
  const std::string model = read_file(dir / "train" / "centralised" / "model.json");
  EXPECT_THAT(model, HasSubstr("\"decision\":\"team\""));
  EXPECT_THAT(model, HasSubstr("\"layer_widths\":[1]"));
  const std::string train_config = read_file(dir / "reproduce_config.json");
  EXPECT_THAT(train_config, HasSubstr("\"train_decision\": \"joint\""));
  EXPECT_THAT(train_config, HasSubstr("\"n_step\": 0"));
}

TEST(Reproduce, FullRunWithoutTheSharedMapsSaysWhatToDo) {
  const auto o = reproduce("--out " + testing::make_temp_dir("repro").string());
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.output, HasSubstr("error: the shared maps were not found"));
  EXPECT_THAT(o.output, HasSubstr("--quick"));
}

}  // namespace
}  // namespace magex
