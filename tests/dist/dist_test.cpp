// SPDX-License-Identifier: MIT
// magex::dist without mpirun: the single-process view of the communicator, the row packing of the
// distributed sweep, and the trainer's actor/learner operations it is built on. The runs under
// mpirun are in tests/cli/mpi_test.cpp.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include "magex/core/binary_io.hpp"
#include "magex/core/error.hpp"
#include "magex/core/rng.hpp"
#include "magex/dist/communicator.hpp"
#include "magex/dist/eval.hpp"
#include "magex/dist/train.hpp"
#include "magex/exp/eval_runner.hpp"
#include "magex/exp/trial.hpp"
#include "magex/learn/register.hpp"
#include "magex/learn/trainer.hpp"

namespace magex {
namespace {

TEST(DistCommunicator, PlainProcessIsRankZeroOfOne) {
  if (dist::launched_by_mpi())
    GTEST_SKIP() << "the test itself runs under an MPI launcher";
  EXPECT_EQ(dist::rank(), 0);
  EXPECT_EQ(dist::size(), 1);
  EXPECT_FALSE(dist::is_distributed());
  EXPECT_EQ(dist::local_size(), 1);
  EXPECT_EQ(dist::threads_per_rank(3), 3);
  EXPECT_GE(dist::threads_per_rank(0), 1);
  EXPECT_EQ(dist::make_eval_dispatcher(), nullptr);
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof(double)) == 0;
}

TEST(DistEval, PackedRowRoundTripsExactly) {
  exp::TrialRow row;
  row.map = "lab_b_scan";
  row.planner = "graph-frontier";
  row.agents = 7;
  row.trial = 19;
  row.seed = std::numeric_limits<std::uint64_t>::max();
  row.start_x = 12;
  row.start_y = -3;
  row.mean_distance = 0.1 + 0.2;  // not a short decimal: the printed form would round it
  row.makespan = std::nextafter(1234.5, 2000.0);
  row.lower_bound = 99.25;
  row.coverage = 0.99999999999;
  row.decisions = 1LL << 40;
  row.wall_s = std::nullopt;
  row.status = "error:bad, \"quoted\" start";
  row.explored_rule = "centre";
  const exp::TrialRow back = dist::unpack_row(dist::pack_row(row));
  EXPECT_EQ(back.map, row.map);
  EXPECT_EQ(back.planner, row.planner);
  EXPECT_EQ(back.agents, row.agents);
  EXPECT_EQ(back.trial, row.trial);
  EXPECT_EQ(back.seed, row.seed);
  EXPECT_EQ(back.start_x, row.start_x);
  EXPECT_EQ(back.start_y, row.start_y);
  EXPECT_TRUE(same_bits(back.mean_distance, row.mean_distance));
  EXPECT_TRUE(same_bits(back.makespan, row.makespan));
  ASSERT_TRUE(back.lower_bound.has_value());
  EXPECT_TRUE(same_bits(*back.lower_bound, *row.lower_bound));
  EXPECT_TRUE(same_bits(back.coverage, row.coverage));
  EXPECT_EQ(back.decisions, row.decisions);
  EXPECT_FALSE(back.wall_s.has_value());
  EXPECT_EQ(back.status, row.status);
  EXPECT_EQ(back.explored_rule, row.explored_rule);
  EXPECT_EQ(exp::to_csv_line(back), exp::to_csv_line(row));
}

TEST(DistEval, ATruncatedRowIsAnInputErrorNamingTheSender) {
  exp::TrialRow row;
  row.map = "m";
  const std::string bytes = dist::pack_row(row);
  EXPECT_THAT(
      [&] { dist::unpack_row(bytes.substr(0, bytes.size() / 2), "MPI message from rank 2"); },
      ::testing::ThrowsMessage<InputError>(
          ::testing::HasSubstr("MPI message from rank 2: not a usable trial row: truncated")));
  EXPECT_THAT([&] { dist::unpack_row(bytes + "x"); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("trailing bytes")));
}

exp::EvalConfig small_sweep() {
  exp::EvalConfig c;
  exp::MapSource m;
  m.floorplan_seed = 3;
  m.floorplan.width_cells = 60;
  m.floorplan.height_cells = 50;
  c.maps = {m};
  c.agents_min = 1;
  c.agents_max = 2;
  c.trials = 2;
  c.planners = {"frontier", "hungarian"};
  c.wall_time = false;
  return c;
}

TEST(DistEval, SweepRunsAnySubsetOfJobsToTheSameRows) {
  const exp::EvalSweep sweep(small_sweep());
  ASSERT_EQ(sweep.num_jobs(), 8u);  // 1 map x 2 planners x 2 team sizes x 2 trials
  const auto all = sweep.unfinished({});
  ASSERT_EQ(all.size(), 8u);
  // Jobs run one by one, in any order, give the rows a pool gives.
  std::vector<exp::TrialRow> one_by_one;
  for (std::size_t j : {5u, 0u, 7u, 2u, 1u, 6u, 3u, 4u})
    one_by_one.push_back(sweep.run(j));
  std::vector<exp::TrialRow> pooled;
  std::mutex mutex;
  std::atomic<bool> stop{false};
  sweep.run_pool(
      all, 2,
      [&](const exp::TrialRow& r) {
        std::lock_guard lock(mutex);
        pooled.push_back(r);
      },
      stop);
  const auto a = sweep.in_job_order(one_by_one);
  const auto b = sweep.in_job_order(pooled);
  ASSERT_EQ(a.size(), 8u);
  ASSERT_EQ(b.size(), 8u);
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_EQ(exp::to_csv_line(a[i]), exp::to_csv_line(b[i]));
  // A resumed sweep has only the jobs whose rows are missing left.
  const std::vector<exp::TrialRow> some = {a[1], a[6]};
  EXPECT_EQ(sweep.unfinished(some), (std::vector<std::size_t>{0, 2, 3, 4, 5, 7}));
}

struct SmallTraining {
  exp::PreparedMap prepared;
  learn::TrainConfig config;
  SmallTraining() {
    learn::register_planners();
    exp::MapSource m;
    m.floorplan_seed = 3;
    m.floorplan.width_cells = 60;
    m.floorplan.height_cells = 50;
    prepared = exp::prepare(m, exp::SegmentationSettings{}, 10);
    config.episodes = 6;
    config.agents_min = 1;
    config.agents_max = 3;
    config.dqn.batch_size = 8;
    config.seed = 5;
  }
  std::vector<learn::TrainingMap> maps() const {
    return {{prepared.name, &prepared.map, &prepared.graph}};
  }
};

TEST(DistTrainer, CollectedEpisodeLearnsNothingAndKeepsTheCounter) {
  const SmallTraining t;
  learn::Trainer trainer(t.config, t.maps());
  const std::vector<float> before = trainer.parameters();
  std::vector<learn::CollectedTransition> out;
  const learn::EpisodeLog log = trainer.collect_episode(3, out);
  EXPECT_EQ(log.episode, 3);
  EXPECT_EQ(trainer.episode(), 0);
  EXPECT_EQ(static_cast<std::int64_t>(out.size()), log.transitions);
  EXPECT_GT(out.size(), 0u);
  EXPECT_EQ(log.updates, 0);
  EXPECT_EQ(trainer.parameters(), before);
  EXPECT_EQ(out.back().network, 0);
  EXPECT_TRUE(out.back().transition.done);
  // The episode is drawn from (seed, episode) alone, as run_episode draws it.
  learn::Trainer other(t.config, t.maps());
  for (int e = 0; e < 3; ++e)
    other.run_episode();
  std::vector<learn::CollectedTransition> ignored;
  const learn::EpisodeLog same = trainer.collect_episode(3, ignored);
  EXPECT_EQ(same.map, log.map);
  EXPECT_EQ(same.agents, log.agents);
  EXPECT_EQ(same.epsilon, other.config().epsilon().value(3));
}

TEST(DistTrainer, LearnerUpdatesOnceABatchIsStoredAndParametersTravel) {
  const SmallTraining t;
  learn::Trainer actor(t.config, t.maps());
  learn::Trainer learner(t.config, t.maps());
  std::vector<learn::CollectedTransition> out;
  for (int e = 0; e < 3; ++e)
    actor.collect_episode(e, out);
  ASSERT_GT(out.size(), 8u);
  Rng rng(1);
  double loss = 0.0;
  std::int64_t updates = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const std::int64_t u = learner.learn(out[i], rng, loss);
    EXPECT_EQ(u, i + 1 < 8 ? 0 : 1) << i;  // batch 8, one update per transition after
    updates += u;
  }
  EXPECT_EQ(updates, static_cast<std::int64_t>(out.size()) - 7);
  EXPECT_GT(loss, 0.0);
  EXPECT_NE(learner.parameters(), actor.parameters());
  actor.set_parameters(learner.parameters());
  EXPECT_EQ(actor.parameters(), learner.parameters());
}

// An actor's episode message carries the log and every transition in the checkpoint's binary
// form, exactly; cut short, it is one InputError naming the sender.
TEST(DistTrainer, EpisodeMessagesRoundTripExactly) {
  SmallTraining t;
  t.config.mode = learn::TrainMode::kDecentralised;
  const learn::Trainer trainer(t.config, t.maps());
  std::vector<learn::CollectedTransition> out;
  const learn::EpisodeLog log = trainer.collect_episode(2, out);
  ASSERT_GT(out.size(), 2u);
  const std::string bytes = dist::pack_episode(log, out);
  BinaryReader in(bytes, "MPI message from rank 1", "not a usable episode message");
  std::vector<learn::CollectedTransition> back;
  const learn::EpisodeLog got = dist::unpack_episode(in, trainer, back);
  EXPECT_EQ(got.episode, log.episode);
  EXPECT_EQ(got.map, log.map);
  EXPECT_EQ(got.agents, log.agents);
  EXPECT_EQ(got.epsilon, log.epsilon);
  EXPECT_EQ(got.episode_return, log.episode_return);
  EXPECT_EQ(got.mean_distance, log.mean_distance);
  EXPECT_EQ(got.coverage, log.coverage);
  EXPECT_EQ(got.transitions, log.transitions);
  EXPECT_EQ(got.status, log.status);
  ASSERT_EQ(back.size(), out.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(back[i].network, out[i].network);
    EXPECT_EQ(back[i].map, out[i].map);
    const learn::Transition& a = out[i].transition;
    const learn::Transition& b = back[i].transition;
    EXPECT_EQ(b.state, a.state);
    EXPECT_EQ(b.next_state, a.next_state);
    EXPECT_EQ(b.action, a.action);
    EXPECT_EQ(b.reward, a.reward);
    EXPECT_EQ(b.discount, a.discount);
    EXPECT_EQ(b.done, a.done);
    EXPECT_EQ(b.next_valid, a.next_valid);
    EXPECT_EQ(b.graph, trainer.graph_operators()[back[i].map]);
  }
  BinaryReader cut(bytes.substr(0, bytes.size() - 3), "MPI message from rank 1",
                   "not a usable episode message");
  EXPECT_THAT([&] { dist::unpack_episode(cut, trainer, back); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr(
                  "MPI message from rank 1: not a usable episode message: truncated")));
}

}  // namespace
}  // namespace magex
