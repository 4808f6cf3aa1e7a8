// SPDX-License-Identifier: MIT
// `magex eval` and `magex train` under mpirun (magex::dist, docs/distributed.md): ranks on this
// machine only, each run bounded by `timeout`. Skipped when magex was built without MPI or
// mpirun is missing.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>

#include "magex/core/files.hpp"
#include "magex/exp/trials_csv.hpp"
#include "test_support.hpp"

#ifndef MAGEX_TEST_MPI
#define MAGEX_TEST_MPI 0
#endif

namespace magex {
namespace {

using ::testing::HasSubstr;

// Skips the test unless ranks can be started here.
#define MAGEX_REQUIRE_MPIRUN()                                            \
  do {                                                                    \
    if (!MAGEX_TEST_MPI)                                                  \
      GTEST_SKIP() << "magex was built without MPI (MAGEX_WITH_MPI=OFF)"; \
    if (testing::run_command("command -v mpirun") != 0) {                 \
      GTEST_SKIP() << "mpirun not found (apt-get install openmpi-bin)";   \
    }                                                                     \
  } while (false)

// `magex ARGS` on `ranks` local ranks; root is allowed (CI containers), the two cores of a small
// machine may be oversubscribed, and the whole job is killed after `seconds`.
testing::CliOutcome mpirun(int ranks, const std::string& args, int seconds = 120) {
  testing::CliOutcome o;
  o.code = testing::run_command("timeout " + std::to_string(seconds) +
                                    " mpirun --allow-run-as-root --oversubscribe -np " +
                                    std::to_string(ranks) + " " + testing::cli_path() + " " + args,
                                &o.output);
  return o;
}

const std::string kSweep =
    "eval --map-size 80x60 --map-seed 4 --agents 1-4 --trials 4 "
    "--planners frontier,graph-frontier,hungarian --no-wall-time -q --threads 1";

TEST(MpiEval, SweepOverTwoAndThreeRanksIsByteIdenticalToOneProcess) {
  MAGEX_REQUIRE_MPIRUN();
  const auto base = testing::make_temp_dir("mpi-eval");
  ASSERT_EQ(testing::run_cli(kSweep + " --out " + (base / "single").string()).code, 0);
  for (int ranks : {2, 3}) {
    const auto dir = base / ("ranks" + std::to_string(ranks));
    const auto o = mpirun(ranks, kSweep + " --out " + dir.string());
    ASSERT_EQ(o.code, 0) << o.output;
    for (const char* file : {"trials.csv", "summary.md", "summary.csv", "eval_config.json"}) {
      EXPECT_EQ(read_file(dir / file), read_file(base / "single" / file)) << ranks << " " << file;
    }
    EXPECT_THAT(read_file(dir / "manifest.json"),
                HasSubstr("\"mpi_ranks\": " + std::to_string(ranks)));
  }
}

TEST(MpiEval, ResumedRunDistributesOnlyTheMissingTrials) {
  MAGEX_REQUIRE_MPIRUN();
  const auto base = testing::make_temp_dir("mpi-eval");
  const auto whole = base / "whole";
  ASSERT_EQ(testing::run_cli(kSweep + " --out " + whole.string()).code, 0);
  const std::string expected = read_file(whole / "trials.csv");
  const auto rows = exp::read_trials_csv(whole / "trials.csv");

  // A run cut short: its config and the rows finished so far, in finishing order (not job
  // order), the last one torn by the crash.
  const auto cut = base / "cut";
  std::filesystem::create_directories(cut);
  std::filesystem::copy_file(whole / "eval_config.json", cut / "eval_config.json");
  std::string partial = exp::trials_csv_header() + "\n";
  for (std::size_t i : {7u, 2u, 30u, 0u, 11u})
    partial += exp::to_csv_line(rows[i]) + "\n";
  partial += exp::to_csv_line(rows[5]).substr(0, 12);
  write_file_atomic(cut / "trials.csv", partial);

  const auto o = mpirun(3, kSweep + " --out " + cut.string());
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_THAT(o.output, HasSubstr(std::to_string(rows.size() - 5) + " trials run, 5 reused"));
  EXPECT_EQ(read_file(cut / "trials.csv"), expected);
}

TEST(MpiEval, ErrorOnRankZeroEndsEveryRank) {
  MAGEX_REQUIRE_MPIRUN();
  const auto dir = testing::make_temp_dir("mpi-eval") / "out";
  ASSERT_EQ(testing::run_cli(kSweep + " --out " + dir.string()).code, 0);
  const std::string before = read_file(dir / "trials.csv");
  // Only rank 0 looks at the folder: the other ranks must be released, not left waiting.
  const auto o = mpirun(3, kSweep + " --seed 1 --out " + dir.string(), 60);
  EXPECT_NE(o.code, 0);
  EXPECT_NE(o.code, 124) << "timed out: a rank was left waiting\n" << o.output;
  EXPECT_THAT(o.output,
              HasSubstr("holds results of a different configuration (--seed was 0, now 1)"));
  EXPECT_EQ(read_file(dir / "trials.csv"), before);
}

// train.csv's episode column (the first) of every data row.
std::multiset<long long> episodes_of(const std::string& csv) {
  std::multiset<long long> out;
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    if (!line.empty())
      out.insert(std::stoll(line.substr(0, line.find(','))));
  }
  return out;
}

const std::string kMpiTrain =
    "train --map-size 60x50 --map-seed 3 --agents 1-3 --episodes 12 --batch 8 --seed 5 "
    "--checkpoint-every 5 -q";

TEST(MpiTrain, ActorsAndLearnerWriteLogCheckpointAndModel) {
  MAGEX_REQUIRE_MPIRUN();
  const auto base = testing::make_temp_dir("mpi-train");
  for (int ranks : {2, 3}) {
    const auto dir = base / ("ranks" + std::to_string(ranks));
    const auto o = mpirun(ranks, kMpiTrain + " --out " + dir.string());
    ASSERT_EQ(o.code, 0) << o.output;
    const std::string csv = read_file(dir / "train.csv");
    EXPECT_THAT(csv, ::testing::StartsWith(
                         "episode,map,agents,epsilon,return,mean_distance,coverage,loss"));
    // Every episode exactly once (in arrival order).
    std::multiset<long long> expected;
    for (long long e = 0; e < 12; ++e)
      expected.insert(e);
    EXPECT_EQ(episodes_of(csv), expected) << csv;
    EXPECT_TRUE(std::filesystem::exists(dir / "checkpoint.bin"));
    EXPECT_THAT(read_file(dir / "model.json"), HasSubstr("magex-chebgcn"));
    EXPECT_THAT(read_file(dir / "manifest.json"),
                HasSubstr("\"mpi_ranks\": " + std::to_string(ranks)));
    // The model the learner wrote is one magex can use.
    const auto e = testing::run_cli(
        "eval --map-size 60x50 --map-seed 3 --agents 2 --trials 1 "
        "--planners magdqn --model " +
        (dir / "model.json").string() + " -q --out " + (dir / "eval").string());
    EXPECT_EQ(e.code, 0) << e.output;
  }
}

TEST(MpiTrain, OneRankIsTheSingleProcessTrainer) {
  MAGEX_REQUIRE_MPIRUN();
  const auto base = testing::make_temp_dir("mpi-train");
  ASSERT_EQ(testing::run_cli(kMpiTrain + " --out " + (base / "plain").string()).code, 0);
  const auto o = mpirun(1, kMpiTrain + " --out " + (base / "one").string());
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_EQ(read_file(base / "one" / "train.csv"), read_file(base / "plain" / "train.csv"));
  EXPECT_EQ(read_file(base / "one" / "model.json"), read_file(base / "plain" / "model.json"));
}

}  // namespace
}  // namespace magex
