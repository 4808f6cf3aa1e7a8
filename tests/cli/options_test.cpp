// SPDX-License-Identifier: MIT
// Options declared once (docs/cli.md): every identity option of the option tables is compared
// when a run resumes, a command offers only the options it reads, team-size lists, `run` with
// every planner, the output folder's lock, and the test split in `train`.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <utility>

#include "magex/core/files.hpp"
#include "magex/core/folder_lock.hpp"
#include "magex/exp/map_source.hpp"
#include "magex/exp/map_split.hpp"
#include "magex/exp/segmentation_settings.hpp"
#include "magex/exp/training_run.hpp"
#include "magex/exp/trial.hpp"
#include "magex/map/floorplan.hpp"
#include "magex/map/map_io.hpp"
#include "magex/plan/planner.hpp"
#include "magex/sim/sim_config.hpp"
#include "test_support.hpp"

namespace magex {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

int lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

// The command-line text that changes a row from its default: the flag, or the flag and its
// example value.
template <class C>
std::string change_of(const params::Param<C>& p) {
  if (p.kind == params::Kind::kFlag)
    return "--" + p.spec.option;
  return "--" + p.spec.option + " " + p.spec.example;
}

// Every command-line identity row names a value to change it to, so that the loops below cover
// an option as soon as it is added to a table.
TEST(Options, EveryIdentityRowHasAnExampleValue) {
  for (const auto& p : sim::sim_params().params()) {
    if (p.spec.cli && p.spec.identity && p.kind != params::Kind::kFlag) {
      EXPECT_FALSE(p.spec.example.empty()) << p.spec.option;
    }
  }
  for (const auto& p : plan::planner_params().params()) {
    if (p.spec.cli && p.spec.identity && p.kind != params::Kind::kFlag &&
        p.kind != params::Kind::kText) {
      EXPECT_FALSE(p.spec.example.empty()) << p.spec.option;
    }
  }
  for (const auto& p : exp::training_params().params()) {
    if (p.spec.cli && p.spec.identity && p.kind != params::Kind::kFlag) {
      EXPECT_FALSE(p.spec.example.empty()) << p.spec.option;
    }
  }
  for (const auto& p : exp::training_run_params().params()) {
    if (p.spec.cli && p.spec.identity && p.kind != params::Kind::kFlag) {
      EXPECT_FALSE(p.spec.example.empty()) << p.spec.option;
    }
  }
  for (const auto& p : exp::map_params().params()) {
    if (p.spec.cli && p.spec.identity && p.kind != params::Kind::kFlag) {
      EXPECT_FALSE(p.spec.example.empty()) << p.spec.option;
    }
  }
  for (const auto& p : exp::segmentation_params().params()) {
    if (p.spec.cli && p.spec.identity && p.kind != params::Kind::kFlag) {
      EXPECT_FALSE(p.spec.example.empty()) << p.spec.option;
    }
  }
}

// A row the loops below change: on the command line, in the identity, and with a value to change
// it to (text rows, such as a model path, only when they name one).
template <class C>
bool changeable(const params::Param<C>& p) {
  return p.spec.cli && p.spec.identity &&
         (p.kind != params::Kind::kText || !p.spec.example.empty());
}

const std::string kOptionsTrain =
    "train --map-size 50x40 --map-seed 3 --agents 1-2 --episodes 3 --batch 8 --seed 5 -q";

// `base` with `change` ("--batch 16") in place of the option's value there, if it has one.
std::string with_change(const std::string& base, const std::string& change) {
  const std::string option = change.substr(0, change.find(' '));
  std::string args = base;
  const auto at = args.find(" " + option + " ");
  if (at != std::string::npos) {
    const auto value_end = args.find(' ', at + option.size() + 2);
    args.erase(at, value_end - at);
  }
  return args + " " + change;
}

std::string train_with(const std::string& change) {
  return with_change(kOptionsTrain, change);
}

template <class C>
void expect_train_resume_refuses(const params::Table<C>& table, const fs::path& dir) {
  for (const auto& p : table.params()) {
    if (!changeable(p) || !p.spec.read_by("magdqn"))
      continue;
    const auto o = testing::run_cli(train_with(change_of(p)) + " --resume --out " + dir.string());
    EXPECT_EQ(o.code, 3) << p.spec.option << "\n" << o.output;
    EXPECT_THAT(o.output,
                HasSubstr("manifest.json: the run was started with --" + p.spec.option + " "))
        << o.output;
    EXPECT_EQ(lines(o.output), 1) << o.output;
  }
}

TEST(Options, TrainResumeRefusesEveryChangedTableOption) {
  const auto dir = testing::make_temp_dir("options") / "train";
  ASSERT_EQ(testing::run_cli(kOptionsTrain + " --stop-after 1 --out " + dir.string()).code, 0);
  const std::string log = read_file(dir / "train.csv");
  expect_train_resume_refuses(sim::sim_params(), dir);
  expect_train_resume_refuses(plan::planner_params(), dir);
  expect_train_resume_refuses(exp::training_params(), dir);
  expect_train_resume_refuses(exp::training_run_params(), dir);
  expect_train_resume_refuses(exp::map_params(), dir);
  expect_train_resume_refuses(exp::segmentation_params(), dir);
  EXPECT_EQ(read_file(dir / "train.csv"), log);  // nothing appended by a refused resume
  // The message names the option and both values, the default included.
  const auto o =
      testing::run_cli(kOptionsTrain + " --coverage 0.95 --resume --out " + dir.string());
  EXPECT_THAT(o.output, HasSubstr("the run was started with --coverage 1.0, the options give 0.95; "
                                  "resume with the options it started with"));
  EXPECT_EQ(testing::run_cli(kOptionsTrain + " --resume --out " + dir.string()).code, 0);
}

// The options whose value is not one plain number or word: a list (--widths), a feature set that
// also sets the input count and the prior (--features, --distance-prior), options unset by
// default (--lr-end, --train-decision) and the generated plans (--generated). A changed one is
// refused on resume with its name and both values; the same ones resume.
TEST(Options, TrainResumeRefusesAChangedListFeatureSetUnsetOrGeneratedOption) {
  const auto dir = testing::make_temp_dir("options") / "kinds";
  const std::string started =
      kOptionsTrain + " --features paper+territory --distance-prior 1 --generated 1";
  ASSERT_EQ(testing::run_cli(started + " --stop-after 1 --out " + dir.string()).code, 0);
  const auto manifest = nlohmann::json::parse(read_file(dir / "manifest.json")).at("config");
  EXPECT_EQ(manifest.at("generated"), 1);
  EXPECT_EQ(manifest.at("distance_prior"), 1.0);
  EXPECT_EQ(manifest.at("layer_widths"), nlohmann::json::array({32, 32}));
  EXPECT_FALSE(manifest.contains("lr_end"));
  EXPECT_FALSE(manifest.contains("train_decision"));
  const std::pair<const char*, const char*> cases[] = {
      {"--widths 16 8", "--widths [32,32], the options give [16,8]"},
      {"--features paper+territory+team",
       "--features \"paper+territory\", the options give \"paper+territory+team\""},
      {"--distance-prior 0.5", "--distance-prior 1.0, the options give 0.5"},
      {"--lr-end 0.001", "--lr-end (unset), the options give 0.001"},
      {"--train-decision joint", "--train-decision (unset), the options give \"joint\""},
      {"--generated 2", "--generated 1, the options give 2"},
  };
  for (const auto& [change, message] : cases) {
    const auto o =
        testing::run_cli(with_change(started, change) + " --resume --out " + dir.string());
    EXPECT_EQ(o.code, 3) << change << "\n" << o.output;
    EXPECT_THAT(o.output,
                HasSubstr("manifest.json: the run was started with " + std::string(message) +
                          "; resume with the options it started with"))
        << o.output;
    EXPECT_EQ(lines(o.output), 1) << o.output;
  }
  EXPECT_EQ(testing::run_cli(started + " --resume --out " + dir.string()).code, 0);

  // A run started with the unset options set resumes with them and refuses them dropped.
  const auto set = testing::make_temp_dir("options") / "set";
  const std::string with_set = kOptionsTrain + " --lr-end 0.001 --train-decision joint";
  ASSERT_EQ(testing::run_cli(with_set + " --stop-after 1 --out " + set.string()).code, 0);
  const auto o =
      testing::run_cli(kOptionsTrain + " --train-decision joint --resume --out " + set.string());
  EXPECT_THAT(o.output, HasSubstr("the run was started with --lr-end 0.001, the options give "
                                  "(unset)"));
  EXPECT_EQ(testing::run_cli(with_set + " --resume --out " + set.string()).code, 0);
}

// A training recorded before --generated was (its manifest without "generated") still resumes
// with the --generated it was started with: the count is read from its maps' names.
TEST(Options, TrainResumeReadsTheGeneratedCountOfAnEarlierManifestFromItsMaps) {
  const auto dir = testing::make_temp_dir("options") / "earlier";
  const std::string started = kOptionsTrain + " --generated 2";
  ASSERT_EQ(testing::run_cli(started + " --stop-after 1 --out " + dir.string()).code, 0);
  auto manifest = nlohmann::json::parse(read_file(dir / "manifest.json"));
  // Without --map the generated plans replace the --map-size one.
  ASSERT_EQ(manifest.at("config").at("maps").size(), 2u);
  manifest["config"].erase("generated");
  write_file_atomic(dir / "manifest.json", manifest.dump(2) + "\n");
  const auto other =
      testing::run_cli(kOptionsTrain + " --generated 1 --resume --out " + dir.string());
  EXPECT_EQ(other.code, 3) << other.output;
  EXPECT_THAT(other.output,
              HasSubstr("the run was started with --generated 2, the options give 1"));
  EXPECT_EQ(testing::run_cli(started + " --resume --out " + dir.string()).code, 0);
}

TEST(Options, TrainOffersOnlyThePlannerOptionsTrainingReads) {
  const auto out = testing::make_temp_dir("options") / "unread";
  int refused = 0;
  for (const auto& p : plan::planner_params().params()) {
    if (!p.spec.cli || p.spec.read_by("magdqn"))
      continue;
    const auto o = testing::run_cli(kOptionsTrain + " " + change_of(p) + " --out " + out.string());
    EXPECT_EQ(o.code, 2) << p.spec.option << "\n" << o.output;
    EXPECT_THAT(o.output, HasSubstr("--" + p.spec.option)) << o.output;
    EXPECT_THAT(o.output, HasSubstr("not expected")) << o.output;
    ++refused;
  }
  EXPECT_GE(refused, 4);  // --frontier-beta, --frontier-radius, --hungarian-idle-only, --mtsp-*
  EXPECT_FALSE(fs::exists(out / "train.csv"));
}

const std::string kEval =
    "eval --map-size 40x40 --map-seed 2 --agents 1 --trials 1 --planners frontier,graph-frontier "
    "--no-wall-time -q";

TEST(Options, EvalIntoAnExistingFolderRefusesEveryChangedTableOption) {
  const auto dir = testing::make_temp_dir("options") / "eval";
  ASSERT_EQ(testing::run_cli(kEval + " --out " + dir.string()).code, 0);
  const std::string trials = read_file(dir / "trials.csv");
  const auto check = [&](const auto& table) {
    for (const auto& p : table.params()) {
      if (!changeable(p))
        continue;
      const auto o = testing::run_cli(with_change(kEval, change_of(p)) + " --out " + dir.string());
      EXPECT_EQ(o.code, 3) << p.spec.option << "\n" << o.output;
      // "was X" for an option recorded at its default, "is new" for one recorded only when
      // changed (options added after results were recorded).
      EXPECT_THAT(o.output,
                  HasSubstr("holds results of a different configuration (--" + p.spec.option +
                            (p.spec.recorded_when_default ? " was " : " is new")))
          << o.output;
      EXPECT_EQ(lines(o.output), 1) << o.output;
    }
  };
  check(sim::sim_params());
  check(plan::planner_params());
  check(exp::map_params());
  check(exp::segmentation_params());
  EXPECT_EQ(read_file(dir / "trials.csv"), trials);
}

TEST(Options, EvalReportsAPlannerOptionNoChosenPlannerReads) {
  const auto dir = testing::make_temp_dir("options");
  const auto o = testing::run_cli_streams(
      "eval --map-size 40x40 --agents 1 --trials 1 --planners graph-frontier --frontier-beta 2 "
      "--out " +
      (dir / "a").string());
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_THAT(o.err, HasSubstr("option '--frontier-beta' is read by none of the planners "
                               "graph-frontier; it is ignored"));
  const auto read = testing::run_cli_streams(
      "eval --map-size 40x40 --agents 1 --trials 1 --planners frontier --frontier-beta 2 --out " +
      (dir / "b").string());
  EXPECT_EQ(read.code, 0) << read.err;
  EXPECT_THAT(read.err, Not(HasSubstr("ignored")));
}

TEST(Options, EvalTakesListsAndRangesOfTeamSizes) {
  const auto dir = testing::make_temp_dir("options") / "list";
  const auto o = testing::run_cli(
      "eval --map-size 40x40 --agents 1,3-4 --trials 1 --planners "
      "graph-frontier --no-wall-time -q --out " +
      dir.string());
  ASSERT_EQ(o.code, 0) << o.output;
  const std::string csv = read_file(dir / "trials.csv");
  EXPECT_EQ(lines(csv), 4);  // header + team sizes 1, 3 and 4
  EXPECT_THAT(csv, HasSubstr(",graph-frontier,1,"));
  EXPECT_THAT(csv, Not(HasSubstr(",graph-frontier,2,")));
  EXPECT_THAT(csv, HasSubstr(",graph-frontier,4,"));
  const auto twice = testing::run_cli("eval --agents 1-3,2 --out " + dir.string() + "x");
  EXPECT_EQ(twice.code, 2);
  EXPECT_THAT(twice.output, HasSubstr("option '--agents' = 1-3,2: lists team size 2 twice"));
  const auto train = testing::run_cli(train_with("--agents 2,5") + " --out " + dir.string() + "t");
  EXPECT_EQ(train.code, 2);
  EXPECT_THAT(train.output, HasSubstr("option '--agents' = 2,5: training draws each episode's "
                                      "team from one range"));
}

TEST(Options, RunTakesEveryRegisteredPlannerAndOneTeamSize) {
  const auto dir = testing::make_temp_dir("options");
  for (const std::string& name : exp::planner_registry().names()) {
    const auto out = dir / ("run-" + name);
    const auto o = testing::run_cli("run --map-size 40x40 --map-seed 4 --agents 2 --planner " +
                                    name + " -q --out " + out.string());
    ASSERT_EQ(o.code, 0) << name << "\n" << o.output;
    for (const char* f : {"trials.csv", "trace.csv", "map.pgm", "exploration.png", "manifest.json"})
      EXPECT_TRUE(fs::exists(out / f)) << name << " " << f;
    EXPECT_THAT(read_file(out / "trials.csv"), HasSubstr("," + name + ",2,")) << name;
  }
  const auto list = testing::run_cli("run --agents 4,6 --out " + (dir / "x").string());
  EXPECT_EQ(list.code, 2);
  EXPECT_THAT(list.output, HasSubstr("option '--agents' = 4,6: run takes one team size"));
  EXPECT_EQ(lines(list.output), 1);
}

TEST(Options, AFolderAnotherProcessIsWritingIsRefusedWithItsPid) {
  const auto dir = testing::make_temp_dir("options") / "locked";
  // A sweep long enough to be running while the second one starts.
  const std::string sweep =
      "eval --map-size 90x80 --agents 1-10 --trials 50 --planners mtsp "
      "--threads 1 -q --out " +
      dir.string();
  const int pid = testing::spawn_cli(sweep);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(dir / FolderLock::kFileName) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(testing::is_running(pid)) << "the first sweep ended before the second started";
  const auto second = testing::run_cli(sweep);
  EXPECT_EQ(second.code, 3) << second.output;
  EXPECT_THAT(second.output, HasSubstr("another magex process (pid " + std::to_string(pid) +
                                       " on host " + host_name() + ") is writing this folder"));
  EXPECT_EQ(lines(second.output), 1);
  // Killed, it holds the folder no more: the lock it left is taken over with a warning (the
  // sweep's own resume after SIGKILL is Eval.KilledRunResumesToTheSameResults).
  ASSERT_TRUE(testing::kill_cli(pid));
  ASSERT_TRUE(fs::exists(dir / FolderLock::kFileName));
  const auto after = testing::run_cli(
      "eval --map-size 90x80 --agents 1 --trials 1 --planners "
      "mtsp --out " +
      dir.string());
  EXPECT_THAT(after.output, HasSubstr("taking over the lock of process " + std::to_string(pid)));
  EXPECT_THAT(after.output, Not(HasSubstr("another magex process")));
  EXPECT_FALSE(fs::exists(dir / FolderLock::kFileName));  // released at exit
}

TEST(Options, TrainRefusesATestSplitMapUnlessForced) {
  const fs::path splits = fs::path(MAGEX_SOURCE_DIR) / "configs" / "splits.json";
  const exp::MapSplit split = exp::MapSplit::read(splits);
  ASSERT_FALSE(split.files(exp::Split::kTest).empty());
  ASSERT_FALSE(split.files(exp::Split::kTrain).empty());
  // Small maps under the names of a test and a train map (the split goes by file name).
  const auto dir = testing::make_temp_dir("options");
  map::FloorplanConfig plan;
  plan.width_cells = 60;
  plan.height_cells = 50;
  const map::GridMap grid = map::generate_floorplan(plan, 3);
  const fs::path test_map = dir / split.files(exp::Split::kTest).front();
  const fs::path train_map = dir / split.files(exp::Split::kTrain).front();
  map::write_map(test_map, grid);  // PNG or PGM by the listed name's extension
  map::write_map(train_map, grid);
  const std::string args = "train --agents 1 --episodes 1 --batch 8 --widths 4 -q --map ";
  const auto refused =
      testing::run_cli(args + test_map.string() + " --out " + (dir / "a").string());
  EXPECT_EQ(refused.code, 2) << refused.output;
  EXPECT_THAT(refused.output,
              StartsWith("error: train --map may use only train or validation maps of "));
  EXPECT_THAT(refused.output, HasSubstr(test_map.string() + " (test)"));
  EXPECT_THAT(refused.output, HasSubstr("give --force-test-map"));
  EXPECT_EQ(lines(refused.output), 1);
  EXPECT_FALSE(fs::exists(dir / "a" / "train.csv"));
  const auto forced = testing::run_cli(args + test_map.string() + " --force-test-map --out " +
                                       (dir / "b").string());
  EXPECT_THAT(forced.output, Not(HasSubstr("may use only"))) << forced.output;
  const auto allowed =
      testing::run_cli(args + train_map.string() + " --out " + (dir / "c").string());
  EXPECT_THAT(allowed.output, Not(HasSubstr("may use only"))) << allowed.output;
}

}  // namespace
}  // namespace magex
