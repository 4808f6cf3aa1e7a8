// SPDX-License-Identifier: MIT
#include "magex/env/environment.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "../plan/plan_test_util.hpp"
#include "env_test_util.hpp"
#include "magex/core/error.hpp"
#include "magex/map/distance_field.hpp"
#include "magex/plan/graph_frontier_planner.hpp"
#include "magex/plan/hungarian_planner.hpp"

namespace magex::env {
namespace {

using ::testing::HasSubstr;
using testutil::Corridor;

// The corridor with sensor range 0 (an agent detects only the cells it enters) and the centre
// rule: a node is explored once an agent has entered its centre.
EnvConfig corridor_config(FeatureSet features, DecisionRule rule, RewardKind reward) {
  EnvConfig c;
  c.features = features;
  c.decision = rule;
  c.reward.kind = reward;
  c.reward.coverage_weight = 1.0;
  c.reward.terminal_bonus = 1.0;
  c.planner.explored_rule = plan::ExploredRule::kCentreVisited;
  c.sim.sensor_range_cells = 0;
  return c;
}

std::vector<float> as_vector(std::span<const float> x) {
  return {x.begin(), x.end()};
}

// Two agents start in B's centre (B counts explored). Sequential turns: at t = 0 agent 0 takes
// A, then agent 1 takes C (A is pending for it). Both arrive at t = 3; agent 0 is asked first
// and its A transition closes before it chooses D; agent 1 has no node left and waits. At t = 13
// D's centre is visited: every node is explored and both open transitions close as terminated
// with the bonus. Then the clean-up visits cells 0 and 12 within the same step.
TEST(Environment, SequentialTurnsAndTheTransitionsTheyCloseOnAHandMadeEpisode) {
  const Corridor corridor;
  Environment env(
      corridor_config(FeatureSet::kPaperDistance, DecisionRule::kSequential, RewardKind::kTeam));
  env.reset(corridor.env_map(), 2, Cell{4, 0});
  const double d = 10.0 / 3.0;     // mean edge length
  const double cell = 13.0 / 4.0;  // mean segment size
  EXPECT_DOUBLE_EQ(env.distance_unit(), d);
  EXPECT_DOUBLE_EQ(env.cell_unit(), cell);
  ASSERT_FALSE(env.done());
  EXPECT_EQ(env.num_nodes(), 4);
  EXPECT_EQ(env.feature_count(), 5);
  EXPECT_EQ(env.turn().agents, std::vector<int>{0});
  EXPECT_EQ(env.turn().valid, (std::vector<std::uint8_t>{1, 0, 1, 1}));
  ASSERT_EQ(env.observations().size(), 20u);  // 1 row x 4 nodes x 5 features
  const std::vector<float> s_a = as_vector(env.observation(0));
  EXPECT_TRUE(env.closed().empty());
  env.step(std::vector<int>{0});
  EXPECT_EQ(env.turn().agents, std::vector<int>{1});
  EXPECT_EQ(env.turn().valid, (std::vector<std::uint8_t>{0, 0, 1, 1}));
  EXPECT_EQ(env.turn().pending, std::vector<int>{0});
  EXPECT_TRUE(env.closed().empty());
  env.step(std::vector<int>{2});

  // t = 3: agent 0 is asked again; its transition closed first, s' is this turn's observation.
  ASSERT_FALSE(env.done());
  EXPECT_EQ(env.world().time(), 3.0);
  EXPECT_EQ(env.turn().agents, std::vector<int>{0});
  EXPECT_EQ(env.turn().valid, (std::vector<std::uint8_t>{0, 0, 0, 1}));
  ASSERT_EQ(env.closed().size(), 1u);
  const EnvTransition& a = env.closed()[0];
  EXPECT_EQ(a.agent, 0);
  EXPECT_EQ(a.action, 0);
  EXPECT_EQ(a.start_time, 0.0);
  EXPECT_EQ(a.end_time, 3.0);
  // Cells 1-7 are detected by t = 3, cell 4 was at t = 0: 6 new cells for the team.
  EXPECT_NEAR(a.reward, -3 / d + 6 / cell, 1e-12);
  EXPECT_FALSE(a.ended());
  EXPECT_EQ(a.observation, s_a);
  EXPECT_EQ(a.next_observation, as_vector(env.observation(0)));
  EXPECT_EQ(a.next_valid, env.turn().valid);
  env.step(std::vector<int>{3});

  // t = 13: all explored; the clean-up ends the episode in the same call.
  ASSERT_TRUE(env.done());
  ASSERT_EQ(env.closed().size(), 2u);
  const EnvTransition& to_d = env.closed()[0];
  EXPECT_EQ(to_d.agent, 0);
  EXPECT_EQ(to_d.action, 3);
  EXPECT_EQ(to_d.start_time, 3.0);
  EXPECT_EQ(to_d.end_time, 13.0);
  EXPECT_NEAR(to_d.reward, -10 / d + 4 / cell + 1, 1e-12);  // cells 8-11 and the bonus
  EXPECT_TRUE(to_d.terminated);
  EXPECT_FALSE(to_d.truncated);
  EXPECT_TRUE(to_d.next_observation.empty());
  const EnvTransition& to_c = env.closed()[1];
  EXPECT_EQ(to_c.agent, 1);
  EXPECT_EQ(to_c.action, 2);
  EXPECT_EQ(to_c.start_time, 0.0);
  EXPECT_EQ(to_c.end_time, 13.0);
  EXPECT_NEAR(to_c.reward, -3 / d + 10 / cell + 1, 1e-12);
  EXPECT_TRUE(to_c.terminated);
  EXPECT_EQ(env.result().status, sim::EpisodeStatus::kCovered);
  EXPECT_EQ(env.result().coverage, 1.0);
}

// The team rule: every agent is a row at every event. At t = 0 agents 0 and 1 take A and C; at
// t = 3 only D is left: agent 1 takes it (its C transition closes), agent 0 answers -1 and keeps
// its transition open. At t = 7 every node is explored.
TEST(Environment, TeamTurnsCloseATransitionOnlyWhenTheAgentChoosesAnotherNode) {
  const Corridor corridor;
  Environment env(
      corridor_config(FeatureSet::kPaperTerritory, DecisionRule::kTeam, RewardKind::kDistance));
  env.reset(corridor.env_map(), 2, Cell{4, 0});
  const double d = 10.0 / 3.0;
  EXPECT_EQ(env.turn().agents, (std::vector<int>{0, 1}));
  EXPECT_TRUE(env.turn().distinct);
  ASSERT_EQ(env.observations().size(), 2u * 4u * 6u);
  EXPECT_EQ(as_vector(env.observation(1)),
            std::vector<float>(env.observations().begin() + 24, env.observations().end()));
  env.step(std::vector<int>{0, 2});
  EXPECT_EQ(env.world().time(), 3.0);
  EXPECT_EQ(env.turn().agents, (std::vector<int>{0, 1}));
  EXPECT_EQ(env.turn().idle, (std::vector<int>{0, 1}));
  EXPECT_EQ(env.turn().valid, (std::vector<std::uint8_t>{0, 0, 0, 1}));
  EXPECT_TRUE(env.closed().empty());  // nobody chose yet
  env.step(std::vector<int>{-1, 3});
  ASSERT_FALSE(env.closed().empty());
  EXPECT_EQ(env.closed()[0].agent, 1);
  EXPECT_EQ(env.closed()[0].action, 2);
  EXPECT_EQ(env.closed()[0].end_time, 3.0);
  EXPECT_NEAR(env.closed()[0].reward, -3 / d, 1e-12);
  ASSERT_TRUE(env.done());
  ASSERT_EQ(env.closed().size(), 3u);
  EXPECT_EQ(env.closed()[1].agent, 0);
  EXPECT_EQ(env.closed()[1].action, 0);
  EXPECT_EQ(env.closed()[1].end_time, 7.0);
  EXPECT_NEAR(env.closed()[1].reward, -3 / d + 1, 1e-12);
  EXPECT_TRUE(env.closed()[1].terminated);
  EXPECT_EQ(env.closed()[2].agent, 1);
  EXPECT_EQ(env.closed()[2].start_time, 3.0);
  EXPECT_NEAR(env.closed()[2].reward, -4 / d + 1, 1e-12);
  // The clean-up takes each agent one cell further, to cells 0 and 12: 4 + 8 cells walked.
  EXPECT_DOUBLE_EQ(env.result().mean_distance, 6.0);
}

// A decision cap ends the episode with the open transitions truncated, without the bonus.
TEST(Environment, AnEpisodeEndedByACapTruncatesTheOpenTransitions) {
  const Corridor corridor;
  EnvConfig c = corridor_config(FeatureSet::kPaper, DecisionRule::kJoint, RewardKind::kDistance);
  c.sim.max_decisions = 1;
  Environment env(c);
  env.reset(corridor.env_map(), 2, Cell{4, 0});
  env.step(std::vector<int>{0, 2});  // the second assignment is over the cap
  ASSERT_TRUE(env.done());
  EXPECT_EQ(env.result().status, sim::EpisodeStatus::kStepCap);
  EXPECT_EQ(env.result().decisions, 1);  // agent 1's choice was never applied...
  ASSERT_EQ(env.closed().size(), 2u);    // ...but its transition opened and closes too
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(env.closed()[i].agent, i);
    EXPECT_TRUE(env.closed()[i].truncated);
    EXPECT_FALSE(env.closed()[i].terminated);
    EXPECT_EQ(env.closed()[i].reward, 0.0);  // nothing was walked
  }
}

TEST(Environment, ChoicesATurnDoesNotAllowArePlanningErrors) {
  const Corridor corridor;
  Environment env(
      corridor_config(FeatureSet::kPaper, DecisionRule::kSequential, RewardKind::kDistance));
  env.reset(corridor.env_map(), 2, Cell{4, 0});
  EXPECT_THAT([&] { env.step(std::vector<int>{1}); },
              ::testing::ThrowsMessage<PlanningError>(
                  HasSubstr("agent 0 chose node 1, which this turn does not offer")));
  EXPECT_THAT(
      [&] {
        env.step(std::vector<int>{0, 2});
      },
      ::testing::ThrowsMessage<PlanningError>(HasSubstr("was given 2 choice(s)")));
  env.step(std::vector<int>{0});  // the turn is still open
  EXPECT_EQ(env.turn().agents, std::vector<int>{1});
}

TEST(Environment, ResetRefusesMapsWithoutAGraphAndBadStarts) {
  const Corridor corridor;
  Environment env(EnvConfig{});
  EnvMap no_graph = corridor.env_map();
  no_graph.graph = nullptr;
  EXPECT_THAT(
      [&] {
        env.reset(no_graph, 1, Cell{4, 0});
      },
      ::testing::ThrowsMessage<PlanningError>(HasSubstr("has no region graph")));
  seg::RegionGraph small = corridor.graph;
  small.width = 12;
  EnvMap wrong = corridor.env_map();
  wrong.graph = &small;
  EXPECT_THAT(
      [&] {
        env.reset(wrong, 1, Cell{4, 0});
      },
      ::testing::ThrowsMessage<PlanningError>(HasSubstr("map 'corridor': region graph")));
  EXPECT_THAT(
      [&] {
        env.reset(corridor.env_map(), 1, Cell{20, 0});
      },
      ::testing::ThrowsMessage<PlanningError>(HasSubstr("off the map")));
  EXPECT_THROW(env.reset(corridor.env_map(), 0, Cell{4, 0}), ConfigError);
  EnvConfig bad;
  bad.reward.coverage_weight = -1.0;
  EXPECT_THROW(Environment{bad}, ConfigError);
}

// reset(map, team size, seed) draws the start from the seed alone, among start_cells().
TEST(Environment, SeededResetDrawsTheStartFromTheSeed) {
  const map::GridMap m = plan::testutil::random_connected_map(30, 20, 0.2, 4);
  const seg::RegionGraph g = plan::testutil::tile_region_graph(m, 6);
  const EnvMap em{"random", &m, &g};
  const std::vector<Cell> cells = start_cells(em);
  ASSERT_FALSE(cells.empty());
  Environment a(EnvConfig{});
  Environment b(EnvConfig{});
  for (std::uint64_t seed : {0u, 1u, 2u, 77u}) {
    a.reset(em, 3, seed);
    b.reset(em, 3, seed);
    EXPECT_EQ(a.world().start(), b.world().start());
    EXPECT_NE(std::find(cells.begin(), cells.end(), a.world().start()), cells.end());
  }
}

// The environment's node rules are the graph planners': answering every sequential turn with
// the valid node whose centre is nearest (ties to the lowest id) plays graph-frontier's episode.
TEST(Environment, NearestNodeChoicesPlayTheGraphFrontierPlannersEpisode) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const map::GridMap m = plan::testutil::random_connected_map(36, 24, 0.25, seed);
    const seg::RegionGraph g = plan::testutil::tile_region_graph(m, 6);
    const Cell start = plan::testutil::random_free_cell(m, seed);
    for (int agents : {1, 3, 5}) {
      SCOPED_TRACE(plan::testutil::describe(seed, m, start, agents));
      Environment env(EnvConfig{});
      env.reset({"random", &m, &g}, agents, start);
      while (!env.done()) {
        const Turn& turn = env.turn();
        const int agent = turn.agents.front();
        const map::DistanceField& field =
            env.world().distances().field(env.world().agent(agent).position);
        int best = -1;
        for (int v = 0; v < env.num_nodes(); ++v) {
          if (turn.valid[static_cast<std::size_t>(v)] != 0 &&
              (best < 0 || field.distance(env.tracker().centre(v)) <
                               field.distance(env.tracker().centre(best))))
            best = v;
        }
        env.step(std::vector<int>{best});
      }
      plan::GraphFrontierPlanner frontier{plan::PlannerConfig{}};
      const sim::EpisodeResult expected = [&] {
        plan::Problem p;
        p.map = &m;
        p.graph = &g;
        p.start = start;
        p.num_agents = agents;
        frontier.reset(p);
        plan::PlannerController controller(frontier);
        return sim::run_episode(m, start, agents, controller, sim::SimConfig{});
      }();
      const sim::EpisodeResult& got = env.result();
      ASSERT_EQ(got.decision_log.size(), expected.decision_log.size());
      for (std::size_t i = 0; i < got.decision_log.size(); ++i) {
        EXPECT_EQ(got.decision_log[i].agent, expected.decision_log[i].agent) << i;
        EXPECT_EQ(got.decision_log[i].target, expected.decision_log[i].target) << i;
        EXPECT_EQ(got.decision_log[i].t, expected.decision_log[i].t) << i;
      }
      EXPECT_EQ(got.mean_distance, expected.mean_distance);
      EXPECT_EQ(got.status, expected.status);
    }
  }
}

// A teacher acts in the environment: the Hungarian planner, watching every step and asked at
// every team turn on the environment's World, gives labels (its node per agent, -1 to keep a
// target) that replay its own episode exactly.
TEST(Environment, AHungarianTeacherCallableOnTheEnvironmentsStateReplaysItsEpisode) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const map::GridMap m = plan::testutil::random_connected_map(36, 24, 0.25, seed);
    const seg::RegionGraph g = plan::testutil::tile_region_graph(m, 6);
    const Cell start = plan::testutil::random_free_cell(m, seed + 10);
    for (int agents : {2, 4}) {
      SCOPED_TRACE(plan::testutil::describe(seed, m, start, agents));
      plan::Problem p;
      p.map = &m;
      p.graph = &g;
      p.start = start;
      p.num_agents = agents;
      plan::HungarianPlanner reference{plan::PlannerConfig{}};
      reference.reset(p);
      plan::PlannerController reference_controller(reference);
      const sim::EpisodeResult expected =
          sim::run_episode(m, start, agents, reference_controller, sim::SimConfig{});

      EnvConfig c;
      c.decision = DecisionRule::kTeam;
      Environment env(c);
      plan::HungarianPlanner teacher{plan::PlannerConfig{}};
      teacher.reset(p);
      plan::PlannerController watcher(teacher);
      env.set_watcher(&watcher);
      env.reset({"random", &m, &g}, agents, start);
      int labelled_turns = 0;
      while (!env.done()) {
        const Turn& turn = env.turn();
        const plan::PlanResult targets = teacher.plan(env.world(), turn.idle);
        std::vector<int> labels(turn.agents.size(), -1);
        for (const sim::Assignment& a : targets.assignments)
          labels[static_cast<std::size_t>(a.agent)] = env.tracker().node_at_centre(a.target);
        ++labelled_turns;
        env.step(labels);
      }
      EXPECT_GT(labelled_turns, 0);
      const sim::EpisodeResult& got = env.result();
      ASSERT_EQ(got.decision_log.size(), expected.decision_log.size());
      for (std::size_t i = 0; i < got.decision_log.size(); ++i) {
        EXPECT_EQ(got.decision_log[i].agent, expected.decision_log[i].agent) << i;
        EXPECT_EQ(got.decision_log[i].target, expected.decision_log[i].target) << i;
      }
      EXPECT_EQ(got.mean_distance, expected.mean_distance);
    }
  }
}

// Frontier targets on the corridor (sensor range 0, centre rule), one agent from B's centre:
// choosing D sends it to D's undetected cell nearest to it (9, not the centre 11), and it is
// asked again as soon as that cell is detected (on arrival at t = 5, passing C's centre on the
// way, so C counts explored). Choosing D again sends it to 10 (t = 6), then to 11 (t = 7, D's
// centre: D explored); A's nearest undetected cell is then 2 (t = 16), its centre 1 (t = 17,
// every node explored), and the clean-up takes it to 0 and then 12 (t = 30).
TEST(Environment, FrontierTargetsHeadForTheNearestUndetectedCellAndAreAskedAgainWhenItIsSeen) {
  const Corridor corridor;
  EnvConfig c = corridor_config(FeatureSet::kPaperTerritoryFrontier, DecisionRule::kSequential,
                                RewardKind::kDistance);
  c.planner.graph_target = plan::GraphTarget::kFrontier;
  Environment env(c);
  env.reset(corridor.env_map(), 1, Cell{4, 0});
  EXPECT_EQ(env.turn().valid, (std::vector<std::uint8_t>{1, 0, 1, 1}));  // B: explored
  env.step(std::vector<int>{3});
  EXPECT_EQ(env.world().time(), 5.0);
  EXPECT_EQ(env.world().agent(0).position, (Cell{9, 0}));
  EXPECT_EQ(env.turn().valid, (std::vector<std::uint8_t>{1, 0, 0, 1}));  // C's centre passed
  ASSERT_EQ(env.closed().size(), 1u);  // asked again: the transition to D closes
  EXPECT_EQ(env.closed()[0].action, 3);
  EXPECT_EQ(env.closed()[0].end_time, 5.0);
  env.step(std::vector<int>{3});
  EXPECT_EQ(env.world().time(), 6.0);
  EXPECT_EQ(env.world().agent(0).position, (Cell{10, 0}));
  env.step(std::vector<int>{3});
  EXPECT_EQ(env.world().time(), 7.0);
  EXPECT_EQ(env.turn().valid, (std::vector<std::uint8_t>{1, 0, 0, 0}));
  env.step(std::vector<int>{0});
  EXPECT_EQ(env.world().time(), 16.0);
  EXPECT_EQ(env.world().agent(0).position, (Cell{2, 0}));
  env.step(std::vector<int>{0});
  ASSERT_TRUE(env.done());
  EXPECT_TRUE(env.closed().back().terminated);
  EXPECT_DOUBLE_EQ(env.result().mean_distance, 30.0);

  // The centre semantics, the default, walks to D's centre at once.
  Environment centre(corridor_config(FeatureSet::kPaperTerritoryFrontier, DecisionRule::kSequential,
                                     RewardKind::kDistance));
  centre.reset(corridor.env_map(), 1, Cell{4, 0});
  centre.step(std::vector<int>{3});
  EXPECT_EQ(centre.world().time(), 7.0);
  EXPECT_EQ(centre.world().agent(0).position, (Cell{11, 0}));
}

// The Hungarian planner under frontier targets as a teacher (each target cell labelled with
// the node whose segment holds it): its labels replay its own episode, under the team rule
// (--graph-redecide seen, the whole team re-solved) and the joint rule (explored: idle agents
// only, each kept on its region until it counts explored); under frontier targets with the
// segment and cells explored rules, and under view targets with the cells rule.
TEST(Environment, AFrontierTargetHungarianTeacherReplaysItsEpisode) {
  const std::vector<std::pair<plan::GraphTarget, plan::ExploredRule>> semantics = {
      {plan::GraphTarget::kFrontier, plan::ExploredRule::kSegmentDetected},
      {plan::GraphTarget::kFrontier, plan::ExploredRule::kCellsDetected},
      {plan::GraphTarget::kView, plan::ExploredRule::kCellsDetected}};
  for (const auto& [target, rule] : semantics)
    for (const plan::GraphRedecide redecide :
         {plan::GraphRedecide::kSeen, plan::GraphRedecide::kExplored}) {
      plan::PlannerConfig pc;
      pc.graph_target = target;
      pc.graph_redecide = redecide;
      pc.explored_rule = rule;
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        const map::GridMap m = plan::testutil::random_connected_map(36, 24, 0.25, seed);
        const seg::RegionGraph g = plan::testutil::tile_region_graph(m, 6);
        const Cell start = plan::testutil::random_free_cell(m, seed + 10);
        for (int agents : {1, 3, 5}) {
          SCOPED_TRACE(plan::testutil::describe(seed, m, start, agents) + " " +
                       plan::to_string(target) + " " + plan::to_string(rule) + " " +
                       plan::to_string(redecide));
          plan::Problem p;
          p.map = &m;
          p.graph = &g;
          p.start = start;
          p.num_agents = agents;
          plan::HungarianPlanner reference{pc};
          reference.reset(p);
          plan::PlannerController reference_controller(reference);
          const sim::EpisodeResult expected =
              sim::run_episode(m, start, agents, reference_controller, sim::SimConfig{});

          EnvConfig c;
          c.planner = pc;
          c.decision =
              redecide == plan::GraphRedecide::kSeen ? DecisionRule::kTeam : DecisionRule::kJoint;
          Environment env(c);
          plan::HungarianPlanner teacher{pc};
          teacher.reset(p);
          plan::PlannerController watcher(teacher);
          env.set_watcher(&watcher);
          env.reset({"random", &m, &g}, agents, start);
          int labelled_turns = 0;
          while (!env.done()) {
            const Turn& turn = env.turn();
            // The teacher plans for every idle agent of the event, as the simulator asks it (those
            // kept on their region get no turn).
            std::vector<int> idle;
            for (int j = 0; j < env.world().num_agents(); ++j) {
              if (!env.world().agent(j).target)
                idle.push_back(j);
            }
            const plan::PlanResult targets = teacher.plan(env.world(), idle);
            std::vector<int> labels(turn.agents.size(), -1);
            for (const sim::Assignment& a : targets.assignments) {
              const auto row = std::find(turn.agents.begin(), turn.agents.end(), a.agent);
              if (row != turn.agents.end())
                labels[static_cast<std::size_t>(row - turn.agents.begin())] = g.label(a.target);
            }
            ++labelled_turns;
            env.step(labels);
          }
          EXPECT_GT(labelled_turns, 0);
          const sim::EpisodeResult& got = env.result();
          ASSERT_EQ(got.decision_log.size(), expected.decision_log.size());
          for (std::size_t i = 0; i < got.decision_log.size(); ++i) {
            EXPECT_EQ(got.decision_log[i].agent, expected.decision_log[i].agent) << i;
            EXPECT_EQ(got.decision_log[i].target, expected.decision_log[i].target) << i;
            EXPECT_EQ(got.decision_log[i].t, expected.decision_log[i].t) << i;
          }
          EXPECT_EQ(got.mean_distance, expected.mean_distance);
        }
      }
    }
}

}  // namespace
}  // namespace magex::env
