// SPDX-License-Identifier: MIT
// `magex train` end to end: bad input, byte-identical logs for a seed, resume, and the model.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "magex/core/files.hpp"
#include "test_support.hpp"

namespace magex {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

// A few quick episodes on a small generated map.
const std::string kSmall =
    "train --map-size 60x50 --map-seed 3 --agents 1-3 --episodes 6 --batch 8 --seed 5 -q";

TEST(Train, BadArgumentsGiveOneErrorLine) {
  const auto truncated = testing::make_temp_dir("train") / "truncated.json";
  write_file_atomic(truncated, "{\"format\":\"magex-chebgcn\",\"format_version\":1,\"feat");
  const struct {
    std::string args;
    int code;
    std::string message;
  } cases[] = {
      {"--episodes 0", 2, "'--episodes' = 0: must be >= 1"},
      {"--epsilon-start 1.5", 2, "1.5"},
      {"--epsilon-end -0.1", 2, "-0.1"},
      {"--mode both", 2, "'--mode' = both: must be one of centralised, decentralised"},
      {"--reward tem", 2, "'--reward' = tem"},
      {"--features fancy", 2, "fancy"},
      {"--agents 0", 2, "'--agents' = 0-0: must be 1 <= min <= max"},
      {"--model /nonexistent/model.json", 3, "/nonexistent/model.json: no such file"},
      {"--model " + truncated.string(), 3, truncated.string()},
      {"--map /nonexistent/lab.png", 3, "/nonexistent/lab.png: no such file"},
  };
  for (const auto& c : cases) {
    const auto o = testing::run_cli("train --map-size 60x50 --map-seed 3 -q " + c.args + " --out " +
                                    testing::make_temp_dir("train").string() + "/out");
    EXPECT_EQ(o.code, c.code) << c.args << "\n" << o.output;
    EXPECT_THAT(o.output, StartsWith("error: ")) << c.args;
    EXPECT_EQ(std::count(o.output.begin(), o.output.end(), '\n'), 1) << c.args << "\n" << o.output;
    EXPECT_THAT(o.output, HasSubstr(c.message)) << c.args;
  }
}

// A network whose ReLU unit died (bias -100 on a one-unit network) gets one warning, however
// many checkpoints follow; a live one gets none.
TEST(Train, WarnsOnceOfANetworkWhoseUnitsDied) {
  const auto dir = testing::make_temp_dir("train");
  const std::string small_net = " --chebyshev-order 1 --widths 1";
  ASSERT_EQ(testing::run_cli(kSmall + small_net + " --out " + (dir / "a").string()).code, 0);
  nlohmann::json model = nlohmann::json::parse(read_file(dir / "a" / "model.json"));
  ASSERT_EQ(model.at("parameters").size(), 7u);  // 4 features x 1 unit, bias, head w and c
  model["parameters"][4] = -100.0;
  write_file_atomic(dir / "dead.json", model.dump());
  const std::string quiet_small =
      "train --map-size 60x50 --map-seed 3 --agents 1-3 --episodes 6 --batch 8 --seed 5";
  const auto dead = testing::run_cli(quiet_small + small_net + " --checkpoint-every 2 --model " +
                                     (dir / "dead.json").string() + " --out " +
                                     (dir / "b").string());
  ASSERT_EQ(dead.code, 0) << dead.output;
  const std::string warning = "adds only a constant to its prior on every replayed state";
  EXPECT_THAT(dead.output, HasSubstr("warning: after 2 episodes the network " + warning));
  EXPECT_EQ(dead.output.find(warning), dead.output.rfind(warning)) << dead.output;
  // The manifest keeps it, for runs under -q.
  const auto dead_manifest = nlohmann::json::parse(read_file(dir / "b" / "manifest.json"));
  ASSERT_TRUE(dead_manifest.contains("warnings")) << dead_manifest.dump();
  ASSERT_EQ(dead_manifest["warnings"].size(), 1u);
  EXPECT_THAT(dead_manifest["warnings"][0].get<std::string>(), HasSubstr(warning));
  const auto live = testing::run_cli(quiet_small + small_net + " --checkpoint-every 2 --model " +
                                     (dir / "a" / "model.json").string() + " --out " +
                                     (dir / "c").string());
  ASSERT_EQ(live.code, 0) << live.output;
  EXPECT_THAT(live.output, Not(HasSubstr(warning)));
  EXPECT_FALSE(nlohmann::json::parse(read_file(dir / "c" / "manifest.json")).contains("warnings"));
}

TEST(Train, ModelForOtherFeaturesIsRefused) {
  const auto dir = testing::make_temp_dir("train");
  ASSERT_EQ(testing::run_cli(kSmall + " --out " + (dir / "a").string()).code, 0);
  const auto model = dir / "a" / "model.json";
  ASSERT_TRUE(std::filesystem::exists(model));
  const auto o = testing::run_cli(kSmall + " --features paper+distance --model " + model.string() +
                                  " --out " + (dir / "b").string());
  EXPECT_EQ(o.code, 3) << o.output;
  EXPECT_THAT(o.output, HasSubstr("feature set 'paper'"));
  EXPECT_EQ(std::count(o.output.begin(), o.output.end(), '\n'), 1) << o.output;
}

// --state-value: recorded in the model file and the manifest; the model then serves `eval`, is
// refused as a starting point by options without the flag, and a resume must keep it.
TEST(Train, StateValueIsRecordedAndKeptAcrossModelAndResume) {
  const auto dir = testing::make_temp_dir("train");
  const auto valued = dir / "valued";
  const auto o = testing::run_cli(kSmall + " --state-value --stop-after 3 --out " + valued.string());
  ASSERT_EQ(o.code, 0) << o.output;
  const auto model = nlohmann::json::parse(read_file(valued / "model.json"));
  EXPECT_EQ(model.at("state_value"), true);
  const auto manifest = nlohmann::json::parse(read_file(valued / "manifest.json"));
  EXPECT_EQ(manifest.at("config").at("state_value"), true);
  const auto eval = testing::run_cli(
      "eval --map-size 60x50 --map-seed 3 --planners magdqn --agents 2 --trials 1 -q --model " +
      (valued / "model.json").string() + " --out " + (dir / "eval").string());
  EXPECT_EQ(eval.code, 0) << eval.output;
  const auto refused = testing::run_cli(kSmall + " --model " + (valued / "model.json").string() +
                                        " --out " + (dir / "b").string());
  EXPECT_EQ(refused.code, 3) << refused.output;
  EXPECT_THAT(refused.output, HasSubstr("built with a state value, the options ask for a network "
                                        "without one (--state-value)"));
  const auto dropped = testing::run_cli(kSmall + " --resume --out " + valued.string());
  EXPECT_EQ(dropped.code, 3) << dropped.output;
  EXPECT_THAT(dropped.output, HasSubstr("--state-value true, the options give (unset)"));
  EXPECT_EQ(testing::run_cli(kSmall + " --state-value --resume --out " + valued.string()).code, 0);
}

// --snapshot-every 2 keeps the models of episodes 2, 4 and 6 beside the final one: the last is the
// final model, and learning between snapshots changed the weights.
TEST(Train, SnapshotsKeepTheModelOfEveryNthEpisode) {
  const auto dir = testing::make_temp_dir("train");
  const auto o = testing::run_cli(kSmall + " --mode decentralised --snapshot-every 2 --out " +
                                  (dir / "a").string());
  ASSERT_EQ(o.code, 0) << o.output;
  const auto snapshots = dir / "a" / "snapshots";
  for (const char* name : {"model-2.json", "model-4.json", "model-6.json", "model-agent2-4.json"})
    EXPECT_TRUE(std::filesystem::exists(snapshots / name)) << name;
  EXPECT_FALSE(std::filesystem::exists(snapshots / "model-3.json"));
  EXPECT_EQ(read_file(snapshots / "model-6.json"), read_file(dir / "a" / "model.json"));
  EXPECT_EQ(read_file(snapshots / "model-agent2-6.json"),
            read_file(dir / "a" / "model-agent2.json"));
  EXPECT_NE(read_file(snapshots / "model-2.json"), read_file(snapshots / "model-6.json"));
  // A snapshot is a model like any other.
  const auto eval = testing::run_cli(
      "eval --map-size 60x50 --map-seed 3 --planners magdqn --agents 2 --trials 1 -q --model " +
      (snapshots / "model-2.json").string() + " --out " + (dir / "eval").string());
  EXPECT_EQ(eval.code, 0) << eval.output;
}

// `magex switch-model` joins two trained models into one file that `eval` reads; a threshold
// that is not > 0 and models that read other states are one error line each.
TEST(SwitchModel, JoinsTwoTrainedModelsIntoOneThatEvalReads) {
  const auto dir = testing::make_temp_dir("switch");
  ASSERT_EQ(testing::run_cli(kSmall + " --out " + (dir / "a").string()).code, 0);
  ASSERT_EQ(testing::run_cli(kSmall + " --chebyshev-order 2 --out " + (dir / "b").string()).code,
            0);
  ASSERT_EQ(
      testing::run_cli(kSmall + " --features paper+distance --out " + (dir / "c").string()).code,
      0);
  const std::string a = (dir / "a" / "model.json").string();
  const std::string b = (dir / "b" / "model.json").string();
  const std::string c = (dir / "c" / "model.json").string();
  const auto joined = testing::run_cli("switch-model --sparse " + a + " --crowded " + b +
                                       " --threshold 0.1 --out " + (dir / "s.json").string());
  ASSERT_EQ(joined.code, 0) << joined.output;
  const auto doc = nlohmann::json::parse(read_file(dir / "s.json"));
  EXPECT_EQ(doc.at("format"), "magex-chebgcn-switch");
  EXPECT_EQ(doc.at("threshold"), 0.1);
  EXPECT_EQ(doc.at("sparse"), nlohmann::json::parse(read_file(a)));
  EXPECT_EQ(doc.at("crowded"), nlohmann::json::parse(read_file(b)));
  const auto eval = testing::run_cli(
      "eval --map-size 60x50 --map-seed 3 --planners magdqn --agents 1-3 --trials 1 -q --model " +
      (dir / "s.json").string() + " --out " + (dir / "eval").string());
  EXPECT_EQ(eval.code, 0) << eval.output;
  const struct {
    std::string args;
    int code;
    std::string message;
  } bad[] = {
      {"--sparse " + a + " --crowded " + b + " --threshold 0", 2,
       "'--threshold' = 0(\\.0*)?: must be a finite number of agents per node > 0"},
      {"--sparse " + a + " --crowded " + c + " --threshold 0.1", 3, "differ in feature set"},
      {"--sparse " + a + " --crowded " + (dir / "none.json").string() + " --threshold 0.1", 3,
       "none.json: no such file"},
  };
  for (const auto& x : bad) {
    const auto o =
        testing::run_cli("switch-model " + x.args + " --out " + (dir / "x.json").string());
    EXPECT_EQ(o.code, x.code) << x.args << "\n" << o.output;
    EXPECT_THAT(o.output, ::testing::ContainsRegex(x.message)) << x.args;
    EXPECT_EQ(std::count(o.output.begin(), o.output.end(), '\n'), 1) << o.output;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "x.json"));
}

TEST(Train, SameSeedGivesIdenticalLogAndModel) {
  const auto dir = testing::make_temp_dir("train");
  for (const char* run : {"a", "b"}) {
    const auto o = testing::run_cli(kSmall + " --mode decentralised --out " + (dir / run).string());
    ASSERT_EQ(o.code, 0) << o.output;
  }
  const std::string a = read_file(dir / "a" / "train.csv");
  EXPECT_EQ(a, read_file(dir / "b" / "train.csv"));
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 7);  // header + 6 episodes
  EXPECT_THAT(a, StartsWith("episode,map,agents,epsilon,return,mean_distance,coverage,loss"));
  EXPECT_EQ(read_file(dir / "a" / "model.json"), read_file(dir / "b" / "model.json"));
  EXPECT_TRUE(std::filesystem::exists(dir / "a" / "model-agent2.json"));
}

TEST(Train, ResumeContinuesAsAnUninterruptedRun) {
  const auto dir = testing::make_temp_dir("train");
  ASSERT_EQ(testing::run_cli(kSmall + " --out " + (dir / "full").string()).code, 0);
  const auto part = (dir / "part").string();
  ASSERT_EQ(testing::run_cli(kSmall + " --stop-after 4 --out " + part).code, 0);
  EXPECT_NE(read_file(dir / "part" / "model.json"), read_file(dir / "full" / "model.json"));
  const auto o = testing::run_cli(kSmall + " --resume --out " + part);
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_EQ(read_file(dir / "part" / "train.csv"), read_file(dir / "full" / "train.csv"));
  EXPECT_EQ(read_file(dir / "part" / "model.json"), read_file(dir / "full" / "model.json"));
}

TEST(Train, ResumeWithOtherOptionsIsRefused) {
  const auto dir = testing::make_temp_dir("train") / "part";
  ASSERT_EQ(testing::run_cli(kSmall + " --stop-after 2 --out " + dir.string()).code, 0);
  const std::string log = read_file(dir / "train.csv");
  const auto o = testing::run_cli(kSmall + " --lr 0.001 --resume --out " + dir.string());
  EXPECT_EQ(o.code, 3) << o.output;
  EXPECT_THAT(o.output, HasSubstr("manifest.json: the run was started with --lr 0.01, the "
                                  "options give 0.001"));
  EXPECT_EQ(std::count(o.output.begin(), o.output.end(), '\n'), 1) << o.output;
  EXPECT_EQ(read_file(dir / "train.csv"), log);  // nothing appended
  const auto added = testing::run_cli(kSmall + " --lr-end 0.001 --resume --out " + dir.string());
  EXPECT_EQ(added.code, 3) << added.output;
  EXPECT_THAT(added.output, HasSubstr("--lr-end (unset), the options give 0.001"));
  EXPECT_EQ(read_file(dir / "train.csv"), log);
  EXPECT_EQ(testing::run_cli(kSmall + " --resume --out " + dir.string()).code, 0);

  // An option the run was started with and the resume leaves out.
  const auto other = testing::make_temp_dir("train") / "lr_end";
  ASSERT_EQ(
      testing::run_cli(kSmall + " --lr-end 0.005 --stop-after 2 --out " + other.string()).code, 0);
  const auto dropped = testing::run_cli(kSmall + " --resume --out " + other.string());
  EXPECT_EQ(dropped.code, 3) << dropped.output;
  EXPECT_THAT(dropped.output, HasSubstr("--lr-end 0.005, the options give (unset)"));
}

TEST(Train, WithoutResumeAnExistingRunIsNotOverwritten) {
  const auto dir = testing::make_temp_dir("train") / "out";
  ASSERT_EQ(testing::run_cli(kSmall + " --out " + dir.string()).code, 0);
  const auto o = testing::run_cli(kSmall + " --out " + dir.string());
  EXPECT_NE(o.code, 0);
  EXPECT_THAT(o.output, StartsWith("error: "));
}

TEST(Train, PeriodicEvaluationWritesEvalCsv) {
  const auto dir = testing::make_temp_dir("train") / "out";
  const auto o = testing::run_cli(
      kSmall + " --eval-every 3 --eval-trials 2 --eval-agents 2 --out " + dir.string());
  ASSERT_EQ(o.code, 0) << o.output;
  const std::string eval = read_file(dir / "eval.csv");
  EXPECT_THAT(eval, StartsWith("episode,map,agents,trial,magdqn_distance,hungarian_distance"));
  EXPECT_EQ(std::count(eval.begin(), eval.end(), '\n'), 5);  // header + 2 evaluations x 2 trials
}

// Figure 5's trainings are independent: the same numbers, in the same order, on one or two
// threads.
TEST(LearningCurves, ThreadCountDoesNotChangeTheResults) {
  const std::string args =
      "learning-curves --map-size 50x40 --map-seed 2 --episodes 5 --last 2 --agents 1-2 "
      "--seed 4 -q";
  const auto one = testing::make_temp_dir("curves") / "one";
  const auto two = testing::make_temp_dir("curves") / "two";
  ASSERT_EQ(testing::run_cli(args + " --threads 1 --out " + one.string()).code, 0);
  const auto o = testing::run_cli(args + " --threads 2 --out " + two.string());
  ASSERT_EQ(o.code, 0) << o.output;
  const std::string csv = read_file(one / "figure5.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);  // header + 2 modes x 2 team sizes
  EXPECT_EQ(read_file(two / "figure5.csv"), csv);
  EXPECT_TRUE(std::filesystem::exists(two / "figure5.png"));
}

// learning-curves takes the training options of `train` (the team recipe here) and records
// them in its manifest; a rerun into the same folder with another learning rate is refused with
// one line, while a rerun that only adds team sizes reuses the rows already there.
TEST(LearningCurves, RecordsItsTrainingOptionsAndRefusesOthersOnARerun) {
  const std::string args =
      "learning-curves --map-size 50x40 --map-seed 2 --episodes 4 --last 2 --modes centralised "
      "--features paper+territory --distance-prior 1 --widths 1 --chebyshev-order 1 "
      "--decision team --train-decision joint --reward team-distance --n-step 0 "
      "--max-decisions 0 --seed 4 -q";
  const auto dir = testing::make_temp_dir("curves") / "team";
  const auto first = testing::run_cli(args + " --agents 1 --out " + dir.string());
  ASSERT_EQ(first.code, 0) << first.output;
  const auto manifest = nlohmann::json::parse(read_file(dir / "manifest.json"));
  EXPECT_EQ(manifest.at("command"), "learning-curves");
  const nlohmann::json& config = manifest.at("config");
  EXPECT_EQ(config.at("decision"), "team");
  EXPECT_EQ(config.at("train_decision"), "joint");
  EXPECT_EQ(config.at("reward"), "team-distance");
  EXPECT_EQ(config.at("n_step"), 0);
  EXPECT_EQ(config.at("layer_widths"), nlohmann::json::array({1}));
  EXPECT_EQ(config.at("mode"), nlohmann::json::array({"centralised"}));
  EXPECT_FALSE(manifest.at("finished_utc").get<std::string>().empty());

  const auto other = testing::run_cli(args + " --agents 1 --lr 0.001 --out " + dir.string());
  EXPECT_EQ(other.code, 3) << other.output;
  EXPECT_THAT(other.output, HasSubstr("manifest.json: the run was started with --lr 0.01, the "
                                      "options give 0.001"));
  EXPECT_EQ(std::count(other.output.begin(), other.output.end(), '\n'), 1) << other.output;

  const std::string rows = read_file(dir / "figure5.csv");
  const auto wider = testing::run_cli(args + " --agents 1-2 --out " + dir.string());
  ASSERT_EQ(wider.code, 0) << wider.output;
  const std::string csv = read_file(dir / "figure5.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);  // header + 1 and 2 agents
  EXPECT_EQ(csv.substr(0, rows.size()), rows);             // the one-agent row, reused
}

}  // namespace
}  // namespace magex
