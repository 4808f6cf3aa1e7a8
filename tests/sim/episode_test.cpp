// SPDX-License-Identifier: MIT
#include "magex/sim/episode.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "magex/core/error.hpp"
#include "magex/map/floorplan.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/sim/nearest_controller.hpp"
#include "sim_test_util.hpp"

namespace magex::sim {
namespace {

using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testutil::kSqrt2;

// A controller driven by a function, recording every call (time and idle agents).
class ScriptedController final : public Controller {
 public:
  using DecideFn =
      std::function<void(const World&, std::span<const int>, std::vector<Assignment>&)>;
  explicit ScriptedController(DecideFn fn) : fn_(std::move(fn)) {}
  void decide(const World& world, std::span<const int> idle,
              std::vector<Assignment>& out) override {
    calls.push_back({world.time(), std::vector<int>(idle.begin(), idle.end())});
    fn_(world, idle, out);
  }
  void on_episode_end(const World&) override { ++ended; }
  struct Call {
    double t;
    std::vector<int> idle;
  };
  std::vector<Call> calls;
  int ended = 0;

 private:
  DecideFn fn_;
};

// Assigns each agent its targets from a list, one per time it is idle; then leaves it idle.
ScriptedController::DecideFn script(std::vector<std::vector<Cell>> targets) {
  auto next = std::make_shared<std::vector<std::size_t>>(targets.size(), 0);
  return [targets, next](const World&, std::span<const int> idle, std::vector<Assignment>& out) {
    for (int i : idle) {
      auto& k = (*next)[static_cast<std::size_t>(i)];
      if (k < targets[static_cast<std::size_t>(i)].size()) {
        out.push_back({i, targets[static_cast<std::size_t>(i)][k++]});
      }
    }
  };
}

const map::GridMap kRoom = map::GridMap::from_ascii(
    "#########\n"
    "#.......#\n"
    "#.......#\n"
    "#...#...#\n"
    "#.......#\n"
    "#########\n");

std::string planning_error(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const PlanningError& e) {
    return e.what();
  }
  return "";
}

TEST(EpisodeStatus, StatusWords) {
  EXPECT_EQ(to_string(EpisodeStatus::kCovered), "ok");
  EXPECT_EQ(to_string(EpisodeStatus::kStepCap), "step_cap");
  EXPECT_EQ(to_string(EpisodeStatus::kStalled), "stalled");
}

TEST(RunEpisode, StartOffTheMapIsAPlanningError) {
  NearestUndetectedController c;
  const std::string msg = planning_error([&] { run_episode(kRoom, {20, 1}, 2, c, {}); });
  EXPECT_THAT(msg, AllOf(HasSubstr("start (20, 1) is off the map"), HasSubstr("9 x 6")));
  EXPECT_THAT(planning_error([&] {
                run_episode(kRoom, {-1, 0}, 1, c, {});
              }),
              HasSubstr("start (-1, 0) is off the map"));
}

TEST(RunEpisode, StartInAWallIsAPlanningError) {
  NearestUndetectedController c;
  EXPECT_THAT(planning_error([&] {
                run_episode(kRoom, {4, 3}, 2, c, {});
              }),
              HasSubstr("start (4, 3) is inside an obstacle"));
}

TEST(RunEpisode, FewerThanOneAgentIsAConfigError) {
  NearestUndetectedController c;
  try {
    run_episode(kRoom, {1, 1}, 0, c, {});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("num_agents"), HasSubstr("0"), HasSubstr(">= 1")));
  }
}

TEST(RunEpisode, BadConfigIsAConfigError) {
  NearestUndetectedController c;
  SimConfig config;
  config.sensor_range_cells = -1;
  EXPECT_THROW(run_episode(kRoom, {1, 1}, 1, c, config), ConfigError);
  config.sensor_range_cells = 3;
  config.coverage_target = 0.0;
  EXPECT_THROW(run_episode(kRoom, {1, 1}, 1, c, config), ConfigError);
}

TEST(RunEpisode, ControllerTargetOnAnObstacleNamesAgentAndCell) {
  SimConfig config;
  config.sensor_range_cells = 1;
  ScriptedController c(script({{{7, 4}}, {{4, 3}}}));
  EXPECT_THAT(planning_error([&] {
                run_episode(kRoom, {1, 1}, 2, c, config);
              }),
              AllOf(HasSubstr("agent 1"), HasSubstr("(4, 3)"), HasSubstr("obstacle")));
}

TEST(RunEpisode, ControllerTargetUnreachableOrOffTheMapIsAPlanningError) {
  const map::GridMap split = map::GridMap::from_ascii(
      "...#...\n"
      "...#...\n");
  SimConfig config;
  config.sensor_range_cells = 1;
  ScriptedController unreachable(script({{{5, 0}}}));
  EXPECT_THAT(planning_error([&] {
                run_episode(split, {0, 0}, 1, unreachable, config);
              }),
              AllOf(HasSubstr("agent 0"), HasSubstr("(5, 0)"), HasSubstr("not reachable"),
                    HasSubstr("from (0, 0)")));
  ScriptedController off(script({{{0, 9}}}));
  EXPECT_THAT(planning_error([&] {
                run_episode(split, {0, 0}, 1, off, config);
              }),
              AllOf(HasSubstr("agent 0"), HasSubstr("(0, 9)"), HasSubstr("off the map")));
  ScriptedController bad_agent(
      [](const World&, std::span<const int>, std::vector<Assignment>& out) {
        out.push_back({3, {1, 1}});
      });
  EXPECT_THAT(planning_error([&] {
                run_episode(split, {0, 0}, 2, bad_agent, config);
              }),
              AllOf(HasSubstr("agent 3"), HasSubstr("[0, 2)")));
}

TEST(RunEpisode, CoveredAtTimeZeroWhenTheStartSeesEverything) {
  const map::GridMap m = map::GridMap::from_ascii(
      "....\n"
      "....\n");
  ScriptedController c(script({{}}));
  const EpisodeResult r = run_episode(m, {1, 1}, 3, c, {});
  EXPECT_EQ(r.status, EpisodeStatus::kCovered);
  EXPECT_EQ(r.end_time, 0.0);
  EXPECT_EQ(r.coverage, 1.0);
  EXPECT_EQ(r.decisions, 0);
  EXPECT_TRUE(c.calls.empty());
  EXPECT_EQ(c.ended, 1);
  EXPECT_THAT(r.agent_distance, ElementsAre(0.0, 0.0, 0.0));
  EXPECT_EQ(r.trace.size(), 3u);
}

TEST(RunEpisode, StallsWhenTheControllerGivesNobodyATarget) {
  SimConfig config;
  config.sensor_range_cells = 1;
  ScriptedController c(script({{}, {}}));
  const EpisodeResult r = run_episode(kRoom, {1, 1}, 2, c, config);
  EXPECT_EQ(r.status, EpisodeStatus::kStalled);
  EXPECT_EQ(r.end_time, 0.0);
  EXPECT_LT(r.coverage, 1.0);
  ASSERT_EQ(c.calls.size(), 1u);
  EXPECT_THAT(c.calls[0].idle, ElementsAre(0, 1));
  testutil::check_episode(kRoom, {1, 1}, 2, config, r);
}

TEST(RunEpisode, WalksTheShortestPathAndRecordsTheTrace) {
  SimConfig config;
  config.sensor_range_cells = 0;
  ScriptedController c(script({{{3, 3}}}));
  const EpisodeResult r = run_episode(kRoom, {1, 1}, 1, c, config);
  EXPECT_EQ(r.status, EpisodeStatus::kStalled);
  ASSERT_EQ(r.trace.size(), 3u);
  EXPECT_EQ(r.trace[1].t, kSqrt2);
  EXPECT_EQ(r.trace[2].t, 2 * kSqrt2);
  EXPECT_EQ(r.trace[2].cell, (Cell{3, 3}));
  EXPECT_DOUBLE_EQ(r.agent_distance[0], 2 * kSqrt2);
  ASSERT_EQ(r.decision_log.size(), 1u);
  EXPECT_EQ(r.decision_log[0].target, (Cell{3, 3}));
  EXPECT_EQ(r.steps, 2);
  EXPECT_EQ(r.first_detected[kRoom.index({2, 2})], kSqrt2);
  EXPECT_EQ(r.first_detected[kRoom.index({1, 1})], 0.0);
  EXPECT_EQ(r.first_detected[kRoom.index({7, 4})], testutil::kInf);
  testutil::check_episode(kRoom, {1, 1}, 1, config, r);
}

TEST(RunEpisode, StepInProgressAtTheEndCountsTheWalkedPart) {
  const map::GridMap m = map::GridMap::from_ascii(
      "#####\n"
      "#...#\n"
      "#...#\n"
      "#####\n");
  SimConfig config;
  config.sensor_range_cells = 0;
  config.coverage_target = 0.3;  // 2 of 6 cells: reached when agent 0 enters (2, 1) at t = 1
  ScriptedController c(script({{{3, 1}}, {{2, 2}}}));
  const EpisodeResult r = run_episode(m, {1, 1}, 2, c, config);
  EXPECT_EQ(r.status, EpisodeStatus::kCovered);
  EXPECT_EQ(r.end_time, 1.0);
  // Agent 1 is one unit into its sqrt(2) diagonal step.
  EXPECT_THAT(r.agent_distance, ElementsAre(1.0, 1.0));
  EXPECT_EQ(r.makespan, 1.0);
  EXPECT_EQ(r.mean_distance, 1.0);
  EXPECT_EQ(testutil::check_episode(m, {1, 1}, 2, config, r), 1);
}

TEST(RunEpisode, SimultaneousArrivalsAreDecidedTogether) {
  const map::GridMap open(12, 9, map::Occupancy::kFree);
  SimConfig config;
  config.sensor_range_cells = 0;
  // Both targets are 2 + sqrt(2) away, reached through different step orders.
  ScriptedController c(script({{{8, 6}}, {{2, 4}}}));
  const EpisodeResult r = run_episode(open, {5, 5}, 2, c, config);
  ASSERT_EQ(c.calls.size(), 2u);
  EXPECT_DOUBLE_EQ(c.calls[1].t, 2.0 + kSqrt2);
  EXPECT_THAT(c.calls[1].idle, ElementsAre(0, 1));
  EXPECT_EQ(r.status, EpisodeStatus::kStalled);
  testutil::check_episode(open, {5, 5}, 2, config, r);
}

TEST(RunEpisode, IdleAgentsAreAskedAgainAtLaterEvents) {
  const map::GridMap open(12, 3, map::Occupancy::kFree);
  SimConfig config;
  config.sensor_range_cells = 0;
  // Agent 1 gets nothing at first; it is asked again when agent 0 arrives at t = 2 and at t = 4.
  ScriptedController c(script({{{3, 1}, {5, 1}}, {}}));
  const EpisodeResult r = run_episode(open, {1, 1}, 2, c, config);
  ASSERT_EQ(c.calls.size(), 3u);
  EXPECT_THAT(c.calls[0].idle, ElementsAre(0, 1));
  EXPECT_EQ(c.calls[1].t, 2.0);
  EXPECT_THAT(c.calls[1].idle, ElementsAre(0, 1));
  EXPECT_EQ(c.calls[2].t, 4.0);
  EXPECT_THAT(r.agent_distance, ElementsAre(4.0, 0.0));
  testutil::check_episode(open, {1, 1}, 2, config, r);
}

TEST(RunEpisode, BusyAgentRetargetedMidStepFinishesItsStepFirst) {
  const map::GridMap corridor(12, 1, map::Occupancy::kFree);
  SimConfig config;
  config.sensor_range_cells = 0;
  int call = 0;
  ScriptedController c([&](const World& w, std::span<const int>, std::vector<Assignment>& out) {
    ++call;
    if (call == 1) {
      out.push_back({0, {10, 0}});
      out.push_back({1, {1, 0}});  // arrives at t = 1, while agent 0 is between cells
    } else if (call == 2) {
      EXPECT_EQ(w.time(), 1.0);
      out.push_back({0, {0, 0}});  // agent 0 is entering (1, 0) right now, so it turns at once
    }
  });
  config.max_decisions = 0;
  const EpisodeResult r = run_episode(corridor, {0, 0}, 2, c, config);
  std::vector<Cell> walk0;
  for (const TraceEntry& e : r.trace) {
    if (e.agent == 0)
      walk0.push_back(e.cell);
  }
  EXPECT_THAT(walk0, ElementsAre(Cell{0, 0}, Cell{1, 0}, Cell{0, 0}));
  testutil::check_episode(corridor, {0, 0}, 2, config, r);
}

TEST(RunEpisode, RetargetBetweenCellsKeepsTheStepInProgress) {
  const map::GridMap open(12, 3, map::Occupancy::kFree);
  SimConfig config;
  config.sensor_range_cells = 0;
  int call = 0;
  ScriptedController c([&](const World&, std::span<const int>, std::vector<Assignment>& out) {
    ++call;
    if (call == 1) {
      out.push_back({0, {10, 1}});  // straight steps: enters cells at t = 1, 2, 3, ...
      out.push_back({1, {1, 0}});   // one diagonal step, arrives at t = sqrt(2)
    } else if (call == 2) {
      out.push_back({0, {0, 1}});  // agent 0 is part-way from (1, 1) to (2, 1)
    }
  });
  const EpisodeResult r = run_episode(open, {0, 1}, 2, c, config);
  std::vector<TraceEntry> walk0;
  for (const TraceEntry& e : r.trace) {
    if (e.agent == 0)
      walk0.push_back(e);
  }
  ASSERT_EQ(walk0.size(), 5u);
  EXPECT_EQ(walk0[2].cell, (Cell{2, 1}));  // finishes the step it was in
  EXPECT_EQ(walk0[2].t, 2.0);
  EXPECT_EQ(walk0[4].cell, (Cell{0, 1}));
  EXPECT_EQ(walk0[4].t, 4.0);
  EXPECT_EQ(r.agent_distance[0], 4.0);
  testutil::check_episode(open, {0, 1}, 2, config, r);
}

TEST(RunEpisode, StoppedAgentsAddNoDistance) {
  NearestUndetectedController nearest;
  ScriptedController only_first(
      [&](const World& w, std::span<const int> idle, std::vector<Assignment>& out) {
        const int first = 0;
        if (std::find(idle.begin(), idle.end(), first) != idle.end()) {
          nearest.decide(w, std::span<const int>(&first, 1), out);
        }
      });
  SimConfig config;
  config.sensor_range_cells = 2;
  const EpisodeResult r = run_episode(kRoom, {1, 1}, 3, only_first, config);
  EXPECT_EQ(r.status, EpisodeStatus::kCovered);
  EXPECT_GT(r.agent_distance[0], 0.0);
  EXPECT_EQ(r.agent_distance[1], 0.0);
  EXPECT_EQ(r.agent_distance[2], 0.0);
  EXPECT_EQ(r.makespan, r.agent_distance[0]);
  for (const TraceEntry& e : r.trace) {
    if (e.agent != 0) {
      EXPECT_EQ(e.t, 0.0);
    }
  }
  testutil::check_episode(kRoom, {1, 1}, 3, config, r);
}

TEST(RunEpisode, CoverageTargetBelowOneEndsEarly) {
  map::GridMap raw = testutil::random_map(40, 30, 0.2, 9);
  raw.set(Cell{1, 1}, map::Occupancy::kFree);
  const map::GridMap m = testutil::keep_reachable(raw, {1, 1});
  ASSERT_TRUE(m.is_free({1, 1})) << m.to_ascii();
  SimConfig full;
  full.sensor_range_cells = 4;
  SimConfig partial = full;
  partial.coverage_target = 0.6;
  NearestUndetectedController c1;
  NearestUndetectedController c2;
  const EpisodeResult a = run_episode(m, {1, 1}, 3, c1, full);
  const EpisodeResult b = run_episode(m, {1, 1}, 3, c2, partial);
  EXPECT_EQ(a.status, EpisodeStatus::kCovered);
  EXPECT_EQ(b.status, EpisodeStatus::kCovered);
  EXPECT_EQ(a.coverage, 1.0);
  EXPECT_GE(b.coverage, 0.6);
  EXPECT_LT(b.coverage, 1.0);
  EXPECT_LT(b.end_time, a.end_time);
  EXPECT_LT(b.steps, a.steps);
  testutil::check_episode(m, {1, 1}, 3, full, a);
  testutil::check_episode(m, {1, 1}, 3, partial, b);
}

TEST(RunEpisode, StepCapGivesStepCap) {
  SimConfig config;
  config.sensor_range_cells = 1;
  config.max_steps = 5;
  NearestUndetectedController c;
  const EpisodeResult r = run_episode(kRoom, {1, 1}, 1, c, config);
  EXPECT_EQ(r.status, EpisodeStatus::kStepCap);
  EXPECT_EQ(r.steps, 5);
  EXPECT_LT(r.coverage, 1.0);
  testutil::check_episode(kRoom, {1, 1}, 1, config, r);

  // With two agents stepping together the cap is never exceeded.
  config.max_steps = 7;
  NearestUndetectedController c2;
  const EpisodeResult r2 = run_episode(kRoom, {1, 1}, 2, c2, config);
  EXPECT_EQ(r2.status, EpisodeStatus::kStepCap);
  EXPECT_LE(r2.steps, 7);
  EXPECT_GE(r2.steps, 6);
  testutil::check_episode(kRoom, {1, 1}, 2, config, r2);
}

TEST(RunEpisode, DecisionCapGivesStepCap) {
  SimConfig config;
  config.sensor_range_cells = 1;
  config.max_decisions = 3;
  NearestUndetectedController c;
  const EpisodeResult r = run_episode(kRoom, {1, 1}, 2, c, config);
  EXPECT_EQ(r.status, EpisodeStatus::kStepCap);
  EXPECT_EQ(r.decisions, 3);
  testutil::check_episode(kRoom, {1, 1}, 2, config, r);
}

TEST(RunEpisode, TraceCanBeSwitchedOff) {
  SimConfig config;
  config.record_trace = false;
  config.sensor_range_cells = 2;
  NearestUndetectedController c;
  const EpisodeResult r = run_episode(kRoom, {1, 1}, 2, c, config);
  EXPECT_EQ(r.status, EpisodeStatus::kCovered);
  EXPECT_TRUE(r.trace.empty());
  EXPECT_GT(r.steps, 0);
}

// Watches the world at every call: time and coverage never go back, and a detected cell stays
// detected with the same first-detection time.
class WatchingController final : public Controller {
 public:
  void decide(const World& world, std::span<const int> idle,
              std::vector<Assignment>& out) override {
    watch(world);
    inner_.decide(world, idle, out);
  }
  bool should_replan(const World& world, int agent) override {
    watch(world);
    return inner_.should_replan(world, agent);
  }
  int checks = 0;

 private:
  void watch(const World& world) {
    ++checks;
    EXPECT_GE(world.time(), last_time_);
    EXPECT_GE(world.coverage(), last_coverage_);
    if (seen_.empty())
      seen_.assign(world.map().size(), testutil::kInf);
    for (std::size_t i = 0; i < seen_.size(); ++i) {
      if (seen_[i] < testutil::kInf) {
        EXPECT_TRUE(world.is_detected(i));
        EXPECT_EQ(world.first_detected()[i], seen_[i]);
      } else if (world.is_detected(i)) {
        seen_[i] = world.first_detected()[i];
        EXPECT_LE(seen_[i], world.time());
      }
    }
    last_time_ = world.time();
    last_coverage_ = world.coverage();
  }
  NearestUndetectedController inner_;
  double last_time_ = 0.0;
  double last_coverage_ = 0.0;
  std::vector<double> seen_;
};

TEST(RunEpisode, CoverageNeverShrinks) {
  map::GridMap raw = testutil::random_map(30, 20, 0.25, 4);
  raw.set(Cell{2, 2}, map::Occupancy::kFree);
  const map::GridMap m = testutil::keep_reachable(raw, {2, 2});
  ASSERT_TRUE(m.is_free({2, 2}));
  SimConfig config;
  config.sensor_range_cells = 3;
  WatchingController c;
  const EpisodeResult r = run_episode(m, {2, 2}, 3, c, config);
  EXPECT_GT(c.checks, 10);
  EXPECT_EQ(r.status, EpisodeStatus::kCovered);
  // The coverage curve rebuilt from first-detection times, sampled at every trace time.
  double last = 0.0;
  for (const TraceEntry& e : r.trace) {
    std::size_t n = 0;
    for (double t : r.first_detected)
      n += t <= e.t ? 1 : 0;
    const double cov = static_cast<double>(n);
    EXPECT_GE(cov, last);
    last = cov;
  }
  testutil::check_episode(m, {2, 2}, 3, config, r);
}

TEST(RunEpisode, EveryEpisodeOnConnectedRandomMapsEndsCovered) {
  int partial_steps = 0;
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    Rng rng(seed);
    const int w = static_cast<int>(rng.uniform_int(1, 30));
    const int h = static_cast<int>(rng.uniform_int(1, 30));
    map::GridMap raw = testutil::random_map(w, h, rng.uniform(0.0, 0.4), seed);
    if (raw.count_free() == 0)
      continue;
    const Cell start = testutil::random_free_cell(raw, seed);
    // Half the maps keep their unreachable pockets: they must not block termination.
    const map::GridMap m = seed % 2 == 0 ? testutil::keep_reachable(raw, start) : raw;
    const int agents = static_cast<int>(rng.uniform_int(1, 6));
    SimConfig config;
    config.sensor_range_cells = static_cast<int>(rng.uniform_int(0, 8));
    NearestUndetectedController c;
    const EpisodeResult r = run_episode(m, start, agents, c, config);
    ASSERT_EQ(r.status, EpisodeStatus::kCovered) << testutil::describe(m, seed);
    ASSERT_EQ(r.coverage, 1.0);
    partial_steps += testutil::check_episode(m, start, agents, config, r);
    ASSERT_FALSE(::testing::Test::HasFailure()) << testutil::describe(m, seed);
  }
  EXPECT_GT(partial_steps, 0) << "no episode ended with an agent between cells";
}

TEST(RunEpisode, EveryEpisodeOnGeneratedFloorplansEndsCovered) {
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    map::FloorplanConfig fc;
    fc.width_cells = 50 + static_cast<int>(seed) * 10;
    fc.height_cells = 45;
    const map::GridMap m = map::generate_floorplan(fc, seed);
    ASSERT_GT(m.count_free(), 0u);
    const Cell start = testutil::random_free_cell(m, seed);
    const int agents = 1 + static_cast<int>(seed) * 2;
    SimConfig config;
    NearestUndetectedController c;
    const EpisodeResult r = run_episode(m, start, agents, c, config);
    ASSERT_EQ(r.status, EpisodeStatus::kCovered) << testutil::describe(m, seed);
    EXPECT_EQ(r.coverage, 1.0);
    testutil::check_episode(m, start, agents, config, r);
    ASSERT_FALSE(::testing::Test::HasFailure()) << testutil::describe(m, seed);
  }
}

TEST(RunEpisode, RangeZeroVisitsEveryReachableCell) {
  map::GridMap raw = testutil::random_map(12, 10, 0.2, 21);
  raw.set(Cell{0, 0}, map::Occupancy::kFree);
  const map::GridMap m = testutil::keep_reachable(raw, {0, 0});
  ASSERT_TRUE(m.is_free({0, 0})) << m.to_ascii();
  SimConfig config;
  config.sensor_range_cells = 0;
  NearestUndetectedController c;
  const EpisodeResult r = run_episode(m, {0, 0}, 2, c, config);
  ASSERT_EQ(r.status, EpisodeStatus::kCovered);
  std::vector<std::uint8_t> visited(m.size(), 0);
  for (const TraceEntry& e : r.trace)
    visited[m.index(e.cell)] = 1;
  for (std::size_t i = 0; i < m.size(); ++i)
    EXPECT_EQ(visited[i] != 0, m.is_free(i));
}

TEST(RunEpisode, SameSeedGivesIdenticalTrace) {
  auto run = [](std::uint64_t seed) {
    const map::GridMap raw = testutil::random_map(35, 25, 0.25, seed);
    const Cell start = testutil::random_free_cell(raw, seed);
    NearestUndetectedController c;
    SimConfig config;
    config.sensor_range_cells = 5;
    return run_episode(raw, start, 4, c, config);
  };
  const EpisodeResult a = run(17);
  const EpisodeResult b = run(17);
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (std::size_t k = 0; k < a.trace.size(); ++k) {
    ASSERT_EQ(a.trace[k].agent, b.trace[k].agent);
    ASSERT_EQ(a.trace[k].t, b.trace[k].t);
    ASSERT_EQ(a.trace[k].cell, b.trace[k].cell);
  }
  ASSERT_EQ(a.decision_log.size(), b.decision_log.size());
  for (std::size_t k = 0; k < a.decision_log.size(); ++k) {
    ASSERT_EQ(a.decision_log[k].t, b.decision_log[k].t);
    ASSERT_EQ(a.decision_log[k].target, b.decision_log[k].target);
  }
  EXPECT_EQ(a.agent_distance, b.agent_distance);
  EXPECT_EQ(a.first_detected, b.first_detected);
  // A different seed gives a different episode (so the comparison above can fail).
  const EpisodeResult c = run(18);
  EXPECT_NE(a.first_detected, c.first_detected);
}

}  // namespace
}  // namespace magex::sim
