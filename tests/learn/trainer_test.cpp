// SPDX-License-Identifier: MIT
#include "magex/learn/trainer.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "../env/env_test_util.hpp"
#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "magex/learn/magdqn_planner.hpp"
#include "magex/learn/model_file.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/plan/hungarian_planner.hpp"
#include "magex/seg/region_graph.hpp"
#include "magex/sim/episode.hpp"
#include "magex/sim/lidar.hpp"
#include "magex/sim/world.hpp"
#include "test_support.hpp"

namespace magex::learn {
namespace {

using ::testing::HasSubstr;

// The env tests' corridor (tests/env/env_test_util.hpp: four segments, centres 1, 4, 7 and 11;
// edges 3, 3 and 4 cells), as training maps.
struct Corridor : env::testutil::Corridor {
  std::vector<TrainingMap> maps() const { return {{"corridor", &map, &graph}}; }
};

// A one-layer network with Q(s, v) = -(normalised distance of v): greedy = nearest node.
ChebGcn nearest_network() {
  ChebGcnConfig c;
  c.feature_set = "paper+distance";
  c.input_features = 5;
  c.chebyshev_order = 1;
  c.layer_widths = {1};
  ChebGcn net(c, 1);
  const std::vector<float> p = {0, 0, 0, 0, 1, /*bias*/ 0, /*head w*/ -1, /*head c*/ 0};
  EXPECT_EQ(net.parameter_count(), p.size());
  std::copy(p.begin(), p.end(), net.parameters().begin());
  return net;
}

// The same on paper+territory (column 4: grid path distance in 10 mean edge lengths) with the
// team decision rule: the untrained distance-prior network, i.e. Hungarian's costs.
ChebGcn team_distance_network(const char* decision = kTeamDecision) {
  ChebGcnConfig c;
  c.feature_set = "paper+territory";
  c.input_features = 6;
  c.chebyshev_order = 1;
  c.layer_widths = {1};
  c.decision = decision;
  ChebGcn net(c, 1);
  const std::vector<float> p = {0, 0, 0, 0, 1, 0, /*bias*/ 0, /*head w*/ -1, /*head c*/ 0};
  EXPECT_EQ(net.parameter_count(), p.size());
  std::copy(p.begin(), p.end(), net.parameters().begin());
  return net;
}

// One episode of `planner` on the corridor from (5, 0), sensor range 1: its decision log.
std::vector<sim::DecisionRecord> corridor_decisions(const Corridor& corridor,
                                                    plan::Planner& planner, int agents) {
  plan::Problem p;
  p.map = &corridor.map;
  p.graph = &corridor.graph;
  p.start = Cell{5, 0};
  p.num_agents = agents;
  planner.reset(p);
  plan::PlannerController controller(planner);
  sim::SimConfig sim;
  sim.sensor_range_cells = 1;
  const auto r = sim::run_episode(corridor.map, p.start, agents, controller, sim);
  EXPECT_EQ(r.status, sim::EpisodeStatus::kCovered);
  return r.decision_log;
}

void expect_same_decisions(const std::vector<sim::DecisionRecord>& a,
                           const std::vector<sim::DecisionRecord>& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_FALSE(a.empty());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].agent, b[i].agent);
    EXPECT_EQ(a[i].target, b[i].target);
    EXPECT_EQ(a[i].t, b[i].t);
  }
}

TrainConfig hand_config(RewardKind reward) {
  TrainConfig c;
  c.network = nearest_network().config();
  c.episodes = 1;
  c.epsilon_start = 0.0;
  c.epsilon_end = 0.0;
  c.agents_min = c.agents_max = 2;
  c.reward = reward;
  c.coverage_weight = 1.0;
  c.terminal_bonus = 1.0;
  c.discount_mode = DiscountMode::kElapsed;
  c.max_decisions = 0;
  c.updates_per_transition = 0;  // keep the hand-made network
  c.start = Cell{4, 0};
  c.planner.explored_rule = plan::ExploredRule::kCentreVisited;
  c.sim.sensor_range_cells = 0;  // an agent detects only the cells it enters
  return c;
}

// Two agents start in B's centre. At t = 0 agent 0 takes A (nearest, tie with C to the lower
// index), agent 1 takes C. Both arrive at t = 3; agent 0 decides again and takes D (10 cells
// away), agent 1 has nothing left and waits. At t = 13 D's centre is visited: every node is
// explored, so both open transitions close as terminal with the bonus. Distance unit = mean
// edge length 10/3 cells; cell unit = mean segment size 13/4 cells.
TEST(Trainer, AsynchronousTransitionsOfAHandMadeEpisode) {
  const Corridor corridor;
  const double d = 10.0 / 3.0;
  const double cell = 13.0 / 4.0;
  struct Expected {
    int agent;
    int action;
    double start;
    double end;
    double team;   // reward under "team"
    double own;    // reward under "agent"
    double plain;  // reward under "distance"
    double shared;  // reward under "team-distance"; "team-mean-distance" halves its walking
    double discount;
    bool done;
  };
  // Cells newly detected: t 0-3: 3, 2, 1 (agent 0) and 5, 6, 7 (agent 1); t 3-13: 8-11.
  const std::vector<Expected> expected = {
      {0, 0, 0.0, 3.0, -3 / d + 6 / cell, -3 / d + 3 / cell, -3 / d, -6 / d, std::pow(0.7, 3 / d),
       false},
      {0, 3, 3.0, 13.0, -10 / d + 4 / cell + 1, -10 / d + 4 / cell + 1, -10 / d + 1, -10 / d + 1,
       0.0, true},
      {1, 2, 0.0, 13.0, -3 / d + 10 / cell + 1, -3 / d + 3 / cell + 1, -3 / d + 1, -16 / d + 1, 0.0,
       true},
  };
  for (RewardKind kind : {RewardKind::kTeam, RewardKind::kAgent, RewardKind::kDistance,
                          RewardKind::kTeamDistance, RewardKind::kTeamMeanDistance}) {
    SCOPED_TRACE(to_string(kind));
    Trainer trainer(hand_config(kind), corridor.maps());
    trainer.set_initial_network(nearest_network());
    const EpisodeLog log = trainer.run_episode();
    EXPECT_EQ(log.agents, 2);
    EXPECT_EQ(log.transitions, 3);
    const auto& got = trainer.last_transitions();
    ASSERT_EQ(got.size(), expected.size());
    double total = 0.0;
    for (std::size_t i = 0; i < got.size(); ++i) {
      SCOPED_TRACE(i);
      const Expected& e = expected[i];
      const double bonus = e.done ? 1.0 : 0.0;
      const double reward = kind == RewardKind::kTeam           ? e.team
                            : kind == RewardKind::kAgent        ? e.own
                            : kind == RewardKind::kTeamDistance ? e.shared
                            : kind == RewardKind::kTeamMeanDistance
                                ? (e.shared - bonus) / 2.0 + bonus  // two agents
                                : e.plain;
      EXPECT_EQ(got[i].agent, e.agent);
      EXPECT_EQ(got[i].action, e.action);
      EXPECT_DOUBLE_EQ(got[i].start_time, e.start);
      EXPECT_DOUBLE_EQ(got[i].end_time, e.end);
      EXPECT_NEAR(got[i].reward, reward, 1e-12);
      EXPECT_NEAR(got[i].discount, e.discount, 1e-12);
      EXPECT_EQ(got[i].done, e.done);
      total += reward;
    }
    EXPECT_NEAR(log.episode_return, total, 1e-9);
  }
}

TEST(Trainer, PerDecisionDiscountIsGamma) {
  const Corridor corridor;
  TrainConfig c = hand_config(RewardKind::kTeam);
  c.discount_mode = DiscountMode::kPerDecision;
  c.dqn.discount = 0.5;
  Trainer trainer(c, corridor.maps());
  trainer.set_initial_network(nearest_network());
  trainer.run_episode();
  ASSERT_EQ(trainer.last_transitions().size(), 3u);
  EXPECT_DOUBLE_EQ(trainer.last_transitions()[0].discount, 0.5);
  EXPECT_DOUBLE_EQ(trainer.last_transitions()[1].discount, 0.0);
}

// n-step returns on the hand-made episode of AsynchronousTransitionsOfAHandMadeEpisode (gamma
// 0.5 per decision, reward "distance"): agent 0's two transitions (A: -3/d, then D: -10/d + 1,
// terminal) and agent 1's one (C: -3/d + 1, terminal). With n = 2, 3 or 0 agent 0's first
// carries both rewards, r_A + 0.5 r_D, and is terminal; with n = 1 it bootstraps from the state
// at t = 3.
TEST(Trainer, NStepReturnsFoldTheAgentsNextRewardsIn) {
  const Corridor corridor;
  const double d = 10.0 / 3.0;
  TrainConfig c = hand_config(RewardKind::kDistance);
  c.discount_mode = DiscountMode::kPerDecision;
  c.dqn.discount = 0.5;
  const double r_a = -3 / d;
  const double r_d = -10 / d + 1;
  const double r_c = -3 / d + 1;
  for (int n : {1, 2, 3, 0}) {
    SCOPED_TRACE(n);
    c.n_step = n;
    Trainer trainer(c, corridor.maps());
    trainer.set_initial_network(nearest_network());
    std::vector<CollectedTransition> got;
    const EpisodeLog log = trainer.collect_episode(0, got);
    EXPECT_EQ(log.transitions, 3);  // the log counts one-step transitions whatever n is
    ASSERT_EQ(got.size(), 3u);
    // Emitted when each return is complete: n = 1 sends agent 0's first at t = 3.
    const Transition& first = got[0].transition;
    EXPECT_EQ(first.action, 0);
    if (n == 1) {
      EXPECT_NEAR(first.reward, r_a, 1e-6);
      EXPECT_FLOAT_EQ(first.discount, 0.5f);
      EXPECT_FALSE(first.done);
    } else {
      EXPECT_NEAR(first.reward, r_a + 0.5 * r_d, 1e-6);
      EXPECT_FLOAT_EQ(first.discount, 0.0f);
      EXPECT_TRUE(first.done);
      // s' of the folded transition is the terminal one's s' (its own state again), s is A's.
      EXPECT_EQ(first.next_state, got[1].transition.next_state);
      EXPECT_NE(first.state, got[1].transition.state);
    }
    EXPECT_EQ(got[1].transition.action, 3);
    EXPECT_NEAR(got[1].transition.reward, r_d, 1e-6);
    EXPECT_TRUE(got[1].transition.done);
    EXPECT_EQ(got[2].transition.action, 2);
    EXPECT_NEAR(got[2].transition.reward, r_c, 1e-6);
    EXPECT_TRUE(got[2].transition.done);
  }
}

// One agent walks the corridor from B: A, then C, then D (terminal). With n = 2 each return
// folds in the next transition's reward: the first bootstraps from the second's s' with gamma^2,
// the second ends with the terminal third, and the third is its own reward. Every field is
// checked against the one-step transitions of the same episode.
TEST(Trainer, NStepReturnsBootstrapFromTheNthState) {
  const Corridor corridor;
  TrainConfig c = hand_config(RewardKind::kTeamDistance);
  c.discount_mode = DiscountMode::kPerDecision;
  c.dqn.discount = 0.5;
  c.agents_min = c.agents_max = 1;
  Trainer one(c, corridor.maps());
  one.set_initial_network(nearest_network());
  std::vector<CollectedTransition> steps;
  one.collect_episode(0, steps);
  ASSERT_GE(steps.size(), 3u);  // one agent from (4, 0): B's neighbours, then the far end
  c.n_step = 2;
  Trainer two(c, corridor.maps());
  two.set_initial_network(nearest_network());
  std::vector<CollectedTransition> folded;
  two.collect_episode(0, folded);
  ASSERT_EQ(folded.size(), steps.size());
  for (std::size_t i = 0; i < steps.size(); ++i) {
    SCOPED_TRACE(i);
    const Transition& a = steps[i].transition;
    const Transition& b = folded[i].transition;
    EXPECT_EQ(b.action, a.action);
    EXPECT_EQ(b.state, a.state);
    if (i + 1 < steps.size()) {
      const Transition& next = steps[i + 1].transition;
      EXPECT_NEAR(b.reward, a.reward + a.discount * next.reward, 1e-5);
      EXPECT_FLOAT_EQ(b.discount, a.discount * next.discount);
      EXPECT_EQ(b.done, next.done);
      EXPECT_EQ(b.next_state, next.next_state);
      EXPECT_EQ(b.next_valid, next.next_valid);
    } else {
      EXPECT_NEAR(b.reward, a.reward, 1e-6);
      EXPECT_TRUE(b.done);
    }
  }
}

// The team rule on the hand-made episode: at t = 0 agents 0 and 1 (in B) take A and C; at t = 3
// both arrive, D is left and goes to agent 1 (4 cells away, agent 0 is 10 away); agent 0 has no
// node, keeps its transition open and stops. At t = 7 every node is explored (the MDP ends);
// the clean-up then takes each agent one cell further, to cells 0 and 12: 4 + 8 cells walked.
TEST(Trainer, TeamDecisionsReassignTheWholeTeam) {
  const Corridor corridor;
  const double d = 10.0 / 3.0;
  TrainConfig c = hand_config(RewardKind::kDistance);
  c.network = team_distance_network().config();
  Trainer trainer(c, corridor.maps());
  trainer.set_initial_network(team_distance_network());
  const EpisodeLog log = trainer.run_episode();
  EXPECT_DOUBLE_EQ(log.mean_distance, 6.0);
  const auto& got = trainer.last_transitions();
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0].agent, 1);
  EXPECT_EQ(got[0].action, 2);
  EXPECT_DOUBLE_EQ(got[0].end_time, 3.0);
  EXPECT_NEAR(got[0].reward, -3 / d, 1e-12);
  EXPECT_NEAR(got[0].discount, std::pow(0.7, 3 / d), 1e-12);
  EXPECT_FALSE(got[0].done);
  EXPECT_EQ(got[1].agent, 0);
  EXPECT_EQ(got[1].action, 0);
  EXPECT_DOUBLE_EQ(got[1].start_time, 0.0);
  EXPECT_DOUBLE_EQ(got[1].end_time, 7.0);
  EXPECT_NEAR(got[1].reward, -3 / d + 1, 1e-12);
  EXPECT_TRUE(got[1].done);
  EXPECT_EQ(got[2].agent, 1);
  EXPECT_EQ(got[2].action, 3);
  EXPECT_DOUBLE_EQ(got[2].start_time, 3.0);
  EXPECT_NEAR(got[2].reward, -4 / d + 1, 1e-12);
  EXPECT_TRUE(got[2].done);
}

// train_decision makes the training episodes use another rule than the one the model acts with:
// a team-acting model trained under the joint rule plays exactly the joint model's episode (and
// not the team model's, which differs on this start).
TEST(Trainer, TrainDecisionOverridesTheModelsRuleInTraining) {
  const Corridor corridor;
  std::vector<std::vector<TransitionRecord>> runs;
  for (const char* rule : {kJointDecision, kTeamDecision, kJointDecision}) {
    TrainConfig c = hand_config(RewardKind::kDistance);
    c.agents_min = c.agents_max = 3;
    c.start = Cell{2, 0};
    c.network = team_distance_network(rule).config();
    if (runs.size() == 2) {
      c.network.decision = kTeamDecision;
      c.train_decision = kJointDecision;
    }
    Trainer trainer(c, corridor.maps());
    trainer.set_initial_network(team_distance_network(c.network.decision.c_str()));
    trainer.run_episode();
    runs.push_back(trainer.last_transitions());
  }
  const auto same = [](const std::vector<TransitionRecord>& a,
                       const std::vector<TransitionRecord>& b) {
    if (a.size() != b.size())
      return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (a[i].agent != b[i].agent || a[i].action != b[i].action || a[i].end_time != b[i].end_time)
        return false;
    }
    return true;
  };
  EXPECT_FALSE(same(runs[0], runs[1]));  // the two rules do differ on this episode
  ASSERT_EQ(runs[0].size(), runs[2].size());
  for (std::size_t i = 0; i < runs[0].size(); ++i) {
    EXPECT_EQ(runs[0][i].agent, runs[2][i].agent);
    EXPECT_EQ(runs[0][i].action, runs[2][i].action);
    EXPECT_EQ(runs[0][i].end_time, runs[2][i].end_time);
  }
  TrainConfig bad = hand_config(RewardKind::kDistance);
  bad.train_decision = "greedy";
  EXPECT_THAT([&] { bad.validate(); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("train_decision")));
}

TrainConfig learning_config(TrainMode mode) {
  TrainConfig c;
  c.episodes = 6;
  c.agents_min = 1;
  c.agents_max = 3;
  c.mode = mode;
  c.dqn.batch_size = 4;
  c.dqn.target_sync_updates = 5;
  c.seed = 7;
  c.sim.sensor_range_cells = 1;
  return c;
}

std::vector<float> parameters(const Trainer& t, int k) {
  const auto p = t.network(k).parameters();
  return {p.begin(), p.end()};
}

// min_agents_per_node draws only teams of at least that many agents per node: on the four-node
// corridor 0.5 means 2 or 3 of --agents 1-3, and 5 means 3 (the most there is); 0 is the plain
// draw, which gives one agent at times; a negative value is refused.
TEST(Trainer, MinAgentsPerNodeDrawsOnlyCrowdedTeams) {
  const Corridor corridor;
  const auto sizes = [&](double per_node) {
    TrainConfig c = learning_config(TrainMode::kCentralised);
    c.episodes = 16;
    c.min_agents_per_node = per_node;
    Trainer t(c, corridor.maps());
    std::set<int> out;
    for (int e = 0; e < 16; ++e)
      out.insert(t.run_episode().agents);
    return out;
  };
  EXPECT_EQ(sizes(0.0), (std::set<int>{1, 2, 3}));
  EXPECT_EQ(sizes(0.5), (std::set<int>{2, 3}));
  EXPECT_EQ(sizes(5.0), (std::set<int>{3}));
  TrainConfig bad = learning_config(TrainMode::kCentralised);
  bad.min_agents_per_node = -0.1;
  EXPECT_THAT([&] { bad.validate(); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("agents per node >= 0")));
}

TEST(Trainer, FixedSeedRunsAreIdentical) {
  const Corridor corridor;
  for (TrainMode mode : {TrainMode::kCentralised, TrainMode::kDecentralised}) {
    SCOPED_TRACE(to_string(mode));
    Trainer a(learning_config(mode), corridor.maps());
    Trainer b(learning_config(mode), corridor.maps());
    std::int64_t updates = 0;
    for (int e = 0; e < 6; ++e) {
      const EpisodeLog la = a.run_episode();
      const EpisodeLog lb = b.run_episode();
      EXPECT_EQ(la.agents, lb.agents);
      EXPECT_EQ(la.episode_return, lb.episode_return);
      EXPECT_EQ(la.loss, lb.loss);
      EXPECT_EQ(la.mean_distance, lb.mean_distance);
      updates += la.updates;
    }
    EXPECT_GT(updates, 0);  // the networks did learn
    ASSERT_EQ(a.num_networks(), mode == TrainMode::kCentralised ? 1 : 3);
    for (int k = 0; k < a.num_networks(); ++k)
      EXPECT_EQ(parameters(a, k), parameters(b, k));
  }
}

// A network whose one ReLU unit is dead stays dead under gradient descent (no gradient reaches
// its weights), and the trainer tells it from a live one.
TEST(Trainer, TellsANetworkWhoseUnitsDied) {
  const Corridor corridor;
  TrainConfig c = learning_config(TrainMode::kCentralised);
  c.network.chebyshev_order = 1;
  c.network.layer_widths = {1};
  Trainer live(c, corridor.maps());
  Trainer dead(c, corridor.maps());
  ChebGcn net(c.network, 1);
  const std::vector<float> p = {1, 1, 1, 1, /*bias*/ -100, /*head w*/ 1, /*head c*/ 0};
  ASSERT_EQ(net.parameter_count(), p.size());
  std::copy(p.begin(), p.end(), net.parameters().begin());
  dead.set_initial_network(net);
  EXPECT_TRUE(dead.constant_networks().empty());  // nothing replayed yet
  std::int64_t updates = 0;
  for (int e = 0; e < 6; ++e) {
    live.run_episode();
    updates += dead.run_episode().updates;
  }
  EXPECT_GT(updates, 0);
  EXPECT_EQ(dead.constant_networks(), std::vector<int>{0});
  EXPECT_TRUE(live.constant_networks().empty());
  EXPECT_FLOAT_EQ(dead.network().parameters()[4], -100.0f);  // the dead unit got no gradient
}

TEST(Trainer, LearningRateFallsLinearlyWhenAnEndIsSet) {
  TrainConfig c = learning_config(TrainMode::kCentralised);
  c.episodes = 5;
  c.dqn.adam.learning_rate = 0.01;
  EXPECT_DOUBLE_EQ(c.learning_rate(3), 0.01);  // unset: constant
  c.learning_rate_end = 0.002;
  EXPECT_DOUBLE_EQ(c.learning_rate(0), 0.01);
  EXPECT_NEAR(c.learning_rate(2), 0.006, 1e-15);
  EXPECT_EQ(c.learning_rate(4), 0.002);  // exactly the end, as epsilon's schedule
  EXPECT_EQ(c.learning_rate(9), 0.002);  // past the schedule
  c.learning_rate_end = 0.0;
  EXPECT_THAT([&] { c.validate(); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("learning_rate_end")));

  // The trainer uses it: an end equal to the start is the constant rate bit for bit, a lower
  // end moves the weights less and so ends elsewhere.
  const Corridor corridor;
  const auto train = [&](std::optional<double> end) {
    TrainConfig t = learning_config(TrainMode::kCentralised);
    t.learning_rate_end = end;
    Trainer trainer(t, corridor.maps());
    std::int64_t updates = 0;
    for (int e = 0; e < t.episodes; ++e)
      updates += trainer.run_episode().updates;
    EXPECT_GT(updates, 0);
    return parameters(trainer, 0);
  };
  const double lr = learning_config(TrainMode::kCentralised).dqn.adam.learning_rate;
  const std::vector<float> constant = train(std::nullopt);
  EXPECT_EQ(train(lr), constant);
  EXPECT_NE(train(lr / 10), constant);
}

TEST(Trainer, ResumedRunMatchesAnUninterruptedOne) {
  const Corridor corridor;
  const auto path = std::filesystem::path(::testing::TempDir()) / "magex_trainer_resume.bin";
  TrainConfig config = learning_config(TrainMode::kDecentralised);
  config.learning_rate_end = config.dqn.adam.learning_rate / 10;  // the rate follows the episode
  Trainer straight(config, corridor.maps());
  for (int e = 0; e < 6; ++e)
    straight.run_episode();
  {
    Trainer first(config, corridor.maps());
    for (int e = 0; e < 3; ++e)
      first.run_episode();
    first.save_checkpoint(path);
  }
  Trainer resumed(config, corridor.maps());
  resumed.load_checkpoint(path);
  EXPECT_EQ(resumed.episode(), 3);
  for (int e = 0; e < 3; ++e)
    resumed.run_episode();
  for (int k = 0; k < straight.num_networks(); ++k) {
    EXPECT_EQ(parameters(straight, k), parameters(resumed, k));
  }
}

TEST(Trainer, RefusesTruncatedAndForeignCheckpoints) {
  const Corridor corridor;
  const auto path = std::filesystem::path(::testing::TempDir()) / "magex_trainer_bad.bin";
  Trainer t(learning_config(TrainMode::kCentralised), corridor.maps());
  t.run_episode();
  t.save_checkpoint(path);
  TrainConfig other = learning_config(TrainMode::kCentralised);
  other.seed = 8;
  Trainer foreign(other, corridor.maps());
  EXPECT_THAT([&] { foreign.load_checkpoint(path); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("another --seed")));
  TrainConfig valued = learning_config(TrainMode::kCentralised);
  valued.network.state_value = true;  // 4 parameters more
  Trainer other_shape(valued, corridor.maps());
  const std::size_t params = t.network(0).parameter_count();
  EXPECT_THAT([&] { other_shape.load_checkpoint(path); },
              ::testing::ThrowsMessage<InputError>(HasSubstr(
                  "written for another network (" + std::to_string(params) +
                  " parameters, this one has " + std::to_string(params + 4) + ")")));
  std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2);
  Trainer same(learning_config(TrainMode::kCentralised), corridor.maps());
  EXPECT_THAT([&] { same.load_checkpoint(path); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("truncated")));
}

TEST(TrainConfig, RejectsBadValues) {
  TrainConfig c;
  c.episodes = 0;
  EXPECT_THAT([&] { c.validate(); }, ::testing::ThrowsMessage<ConfigError>(HasSubstr("episodes")));
  c = TrainConfig{};
  c.epsilon_start = 1.5;
  EXPECT_THROW(c.validate(), ConfigError);
  c = TrainConfig{};
  c.agents_min = 3;
  c.agents_max = 2;
  EXPECT_THAT([&] { c.validate(); }, ::testing::ThrowsMessage<ConfigError>(HasSubstr("agents")));
  EXPECT_THAT([] { parse_reward("tem"); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("team, agent, distance")));
  EXPECT_EQ(parse_train_mode("decentralised"), TrainMode::kDecentralised);
  EXPECT_EQ(parse_reward("team-distance"), RewardKind::kTeamDistance);
  EXPECT_EQ(to_string(RewardKind::kTeamDistance), "team-distance");
  EXPECT_EQ(parse_reward("team-mean-distance"), RewardKind::kTeamMeanDistance);
  EXPECT_EQ(to_string(RewardKind::kTeamMeanDistance), "team-mean-distance");
  EXPECT_EQ(parse_discount_mode("elapsed"), DiscountMode::kElapsed);
  c = TrainConfig{};
  c.n_step = -1;
  EXPECT_THAT([&] { c.validate(); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("0 (the return to the episode")));
}

TEST(MagDqnPlanner, SavedAndLoadedModelsDecideAlike) {
  const Corridor corridor;
  TrainConfig c = learning_config(TrainMode::kCentralised);
  c.network.feature_set = "extended";
  c.network.input_features = 7;
  Trainer trainer(c, corridor.maps());
  for (int e = 0; e < 4; ++e)
    trainer.run_episode();
  const auto path = std::filesystem::path(::testing::TempDir()) / "magex_magdqn_model.json";
  save_model(path, trainer.network());
  plan::PlannerConfig pc;
  pc.model_path = path.string();
  for (int agents : {1, 2, 3}) {
    MagDqnPlanner in_memory(pc, trainer.network());
    MagDqnPlanner loaded(pc);
    expect_same_decisions(corridor_decisions(corridor, in_memory, agents),
                          corridor_decisions(corridor, loaded, agents));
  }
}

// A decentralised model's agent k decides with model-agent<k>.json; agents beyond the files fall
// back to model.json; a sibling of another shape is refused.
TEST(MagDqnPlanner, LoadsEveryAgentsNetworkOfADecentralisedModel) {
  const auto dir = magex::testing::make_temp_dir("magdqn_dec");
  ChebGcnConfig shape;
  ChebGcn shared(shape, 1);
  save_model(dir / "model.json", shared);
  save_model(dir / "model-agent1.json", ChebGcn(shape, 2));
  save_model(dir / "model-agent2.json", ChebGcn(shape, 3));
  plan::PlannerConfig pc;
  pc.model_path = (dir / "model.json").string();
  const MagDqnPlanner planner(pc);
  ASSERT_EQ(planner.agent_network_count(), 2);
  const auto params = [](const ChebGcn& n) {
    return std::vector<float>(n.parameters().begin(), n.parameters().end());
  };
  EXPECT_EQ(params(planner.network_for(0)), params(shared));
  EXPECT_EQ(params(planner.network_for(1)), params(ChebGcn(shape, 2)));
  EXPECT_EQ(params(planner.network_for(2)), params(ChebGcn(shape, 3)));
  EXPECT_EQ(params(planner.network_for(7)), params(shared));
  ChebGcnConfig wider = shape;
  wider.layer_widths = {16, 16};
  save_model(dir / "model-agent3.json", ChebGcn(wider, 4));
  EXPECT_THAT([&] { MagDqnPlanner p(pc); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("model-agent3.json")));
}

// A switched model decides with its sparse network below the threshold (agents per region-graph
// node) and with its crowded one from it on: on the four-node corridor with threshold 0.5, one
// agent is sparse, two and three are crowded.
TEST(MagDqnPlanner, SwitchedModelDecidesWithTheNetworkOfTheTeamsCrowding) {
  const Corridor corridor;
  const ChebGcn nearest = nearest_network();
  ChebGcn farthest = nearest_network();
  farthest.parameters()[6] = 1.0f;  // head w: Q = +normalised distance, the farthest node
  const auto dir = magex::testing::make_temp_dir("magdqn_switch");
  save_switched_model(dir / "switch.json", SwitchedModel{nearest, farthest, 0.5});
  plan::PlannerConfig pc;
  pc.model_path = (dir / "switch.json").string();
  const auto targets = [](const std::vector<sim::DecisionRecord>& d) {
    std::vector<std::pair<int, int>> out;
    for (const auto& r : d)
      out.emplace_back(r.target.x, r.target.y);
    return out;
  };
  for (int agents : {1, 2, 3}) {
    MagDqnPlanner by_nearest(pc, nearest);
    MagDqnPlanner by_farthest(pc, farthest);
    MagDqnPlanner switched(pc);
    const auto a = corridor_decisions(corridor, by_nearest, agents);
    const auto b = corridor_decisions(corridor, by_farthest, agents);
    ASSERT_NE(targets(a), targets(b)) << agents << " agents: the two rules must differ here";
    expect_same_decisions(corridor_decisions(corridor, switched, agents), agents < 2 ? a : b);
  }
  // A file that is not a switched model still loads as one network.
  save_model(dir / "one.json", nearest);
  pc.model_path = (dir / "one.json").string();
  MagDqnPlanner one(pc);
  MagDqnPlanner by_nearest(pc, nearest);
  expect_same_decisions(corridor_decisions(corridor, one, 3),
                        corridor_decisions(corridor, by_nearest, 3));
}

TEST(MagDqnPlanner, RefusesModelsForOtherFeaturesAndMissingFiles) {
  const auto path = std::filesystem::path(::testing::TempDir()) / "magex_magdqn_paper.json";
  save_model(path, ChebGcn(ChebGcnConfig{}, 3));  // feature set "paper"
  plan::PlannerConfig pc;
  pc.model_path = path.string();
  ChebGcnConfig wanted;
  wanted.feature_set = "paper+distance";
  wanted.input_features = 5;
  EXPECT_THAT([&] { MagDqnPlanner planner(pc, wanted); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("feature set 'paper'")));
  EXPECT_NO_THROW(MagDqnPlanner planner(pc));
  pc.model_path = (std::filesystem::path(::testing::TempDir()) / "no_such_model.json").string();
  EXPECT_THAT([&] { MagDqnPlanner planner(pc); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("no_such_model.json")));
  pc.model_path.clear();
  EXPECT_THAT([&] { MagDqnPlanner planner(pc); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("model")));
}

TEST(MagDqnPlanner, TargetsOnlyUnexploredUntargetedNodes) {
  const Corridor corridor;
  plan::PlannerConfig pc;
  pc.explored_rule = plan::ExploredRule::kCentreVisited;
  MagDqnPlanner planner(pc, nearest_network());
  plan::Problem p;
  p.map = &corridor.map;
  p.graph = &corridor.graph;
  p.start = Cell{4, 0};
  p.num_agents = 4;
  planner.reset(p);
  plan::PlannerController controller(planner);
  sim::SimConfig sim;
  sim.sensor_range_cells = 0;
  const auto r = sim::run_episode(corridor.map, p.start, 4, controller, sim);
  // At t = 0: three unexplored nodes A, C, D for four agents; agent 3 waits.
  ASSERT_GE(r.decision_log.size(), 3u);
  EXPECT_EQ(r.decision_log[0].target, (Cell{1, 0}));
  EXPECT_EQ(r.decision_log[1].target, (Cell{7, 0}));
  EXPECT_EQ(r.decision_log[2].target, (Cell{11, 0}));
  EXPECT_EQ(r.decision_log[2].agent, 2);
  EXPECT_EQ(r.status, sim::EpisodeStatus::kCovered);
}

// With Q = -(Hungarian's cost), the team rule makes Hungarian's decisions, event by event, and
// the joint rule those of Hungarian assigning only the idle agents.
TEST(MagDqnPlanner, JointAndTeamRulesOnDistancesDecideAsHungarian) {
  const Corridor corridor;
  for (const bool team : {true, false}) {
    plan::PlannerConfig pc;
    pc.hungarian_reassign_all = team;
    for (int agents : {1, 2, 3, 5}) {
      SCOPED_TRACE(std::to_string(agents) + (team ? " team" : " joint"));
      MagDqnPlanner magdqn(pc, team_distance_network(team ? kTeamDecision : kJointDecision));
      plan::HungarianPlanner hungarian(pc);
      expect_same_decisions(corridor_decisions(corridor, magdqn, agents),
                            corridor_decisions(corridor, hungarian, agents));
    }
  }
}

// Frontier targets (--graph-target frontier): with Q = -(the distance to each node's nearest
// undetected cell, paper+territory+frontier column 6), the team rule makes the decisions of
// Hungarian under frontier targets (redecide seen, the whole team re-solved) event by event, and
// the joint rule those of Hungarian assigning only the idle agents.
TEST(MagDqnPlanner, FrontierTargetsOnFrontierDistancesDecideAsHungarian) {
  const Corridor corridor;
  for (const bool team : {true, false}) {
    plan::PlannerConfig pc;
    pc.graph_target = plan::GraphTarget::kFrontier;
    pc.hungarian_reassign_all = team;
    ChebGcnConfig c;
    c.feature_set = "paper+territory+frontier";
    c.input_features = 8;
    c.chebyshev_order = 1;
    c.layer_widths = {1};
    c.decision = team ? kTeamDecision : kJointDecision;
    ChebGcn net(c, 1);
    const std::vector<float> p = {0, 0, 0, 0, 0, 0, 1, 0, /*bias*/ 0, /*head w*/ -1, /*c*/ 0};
    ASSERT_EQ(net.parameter_count(), p.size());
    std::copy(p.begin(), p.end(), net.parameters().begin());
    // Three or more agents re-solved as a team meet equal-cost assignments on the corridor (at
    // t = 1 with three, agents at 4 and 6 to cells 8 and 9 either way: 4 + 3 = 5 + 2), which
    // the two solvers break differently.
    for (int agents : team ? std::vector<int>{1, 2} : std::vector<int>{1, 2, 3, 5}) {
      SCOPED_TRACE(std::to_string(agents) + (team ? " team" : " joint"));
      MagDqnPlanner magdqn(pc, net);
      plan::HungarianPlanner hungarian(pc);
      const auto got = corridor_decisions(corridor, magdqn, agents);
      const auto want = corridor_decisions(corridor, hungarian, agents);
      expect_same_decisions(got, want);
      // Not the centre semantics: some target is not a node's centre.
      EXPECT_TRUE(std::any_of(got.begin(), got.end(), [&](const sim::DecisionRecord& d) {
        return d.target.x != 1 && d.target.x != 4 && d.target.x != 7 && d.target.x != 11;
      }));
    }
  }
}

// The frontier-distance network of the test above as a model file trained under frontier targets.
ChebGcn frontier_distance_network(bool record_semantics) {
  ChebGcnConfig c;
  c.feature_set = "paper+territory+frontier";
  c.input_features = 8;
  c.chebyshev_order = 1;
  c.layer_widths = {1};
  c.decision = kTeamDecision;
  if (record_semantics)
    c.graph_target = "frontier";
  ChebGcn net(c, 1);
  const std::vector<float> p = {0, 0, 0, 0, 0, 0, 1, 0, 0, -1, 0};
  std::copy(p.begin(), p.end(), net.parameters().begin());
  return net;
}

// A model file records the target semantics it was trained under; the planner follows it where
// the options give none, accepts the same one given, and refuses another one given with one
// error naming the file, the option and both values. A file without them (written before they
// were recorded) was trained under centre.
TEST(MagDqnPlanner, FollowsTheModelFilesTargetSemanticsUnlessTheOptionsGiveAnother) {
  const Corridor corridor;
  const auto dir = magex::testing::make_temp_dir("magdqn_semantics");
  const auto file = dir / "frontier.json";
  save_model(file, frontier_distance_network(true));
  plan::PlannerConfig frontier;
  frontier.graph_target = plan::GraphTarget::kFrontier;
  MagDqnPlanner trained(frontier, frontier_distance_network(true));
  const auto as_trained = corridor_decisions(corridor, trained, 2);

  // None given: the file's semantics, so the decisions of the planner run under frontier.
  plan::PlannerConfig none;
  none.model_path = file.string();
  MagDqnPlanner followed(none);
  EXPECT_EQ(followed.config().graph_target, plan::GraphTarget::kFrontier);
  EXPECT_EQ(followed.config().graph_redecide, plan::GraphRedecide::kSeen);
  expect_same_decisions(corridor_decisions(corridor, followed, 2), as_trained);
  MagDqnPlanner centre_run(plan::PlannerConfig{}, frontier_distance_network(true));
  const auto under_centre = corridor_decisions(corridor, centre_run, 2);
  const bool same_targets =
      under_centre.size() == as_trained.size() &&
      std::equal(under_centre.begin(), under_centre.end(), as_trained.begin(),
                 [](const sim::DecisionRecord& a, const sim::DecisionRecord& b) {
                   return a.target == b.target;
                 });
  EXPECT_FALSE(same_targets) << "the corridor must tell the two semantics apart";

  // The same one given: accepted, by the option table as the command line sets it.
  plan::PlannerConfig same = none;
  plan::planner_params().set(same, "graph-target", "frontier");
  plan::planner_params().set(same, "graph-redecide", "seen");
  EXPECT_TRUE(same.graph_target_given && same.graph_redecide_given);
  EXPECT_NO_THROW(MagDqnPlanner planner(same));

  // Another one given: refused, naming the file, the option and both values.
  plan::PlannerConfig centre = none;
  plan::planner_params().set(centre, "graph-target", "centre");
  EXPECT_THAT([&] { MagDqnPlanner planner(centre); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("frontier.json: trained under --graph-target frontier "
                            "--graph-redecide seen, the options ask for --graph-target centre")));
  plan::PlannerConfig explored = none;
  plan::planner_params().set(explored, "graph-redecide", "explored");
  EXPECT_THAT([&] { MagDqnPlanner planner(explored); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("the options ask for --graph-redecide explored")));

  // An old file (no semantics recorded): centre, whatever the redecide rule; frontier refused.
  const auto old_file = dir / "old.json";
  save_model(old_file, frontier_distance_network(false));
  EXPECT_EQ(read_file(old_file).find("graph_target"), std::string::npos);
  plan::PlannerConfig old_none;
  old_none.model_path = old_file.string();
  EXPECT_EQ(MagDqnPlanner(old_none).config().graph_target, plan::GraphTarget::kCentre);
  plan::PlannerConfig old_redecide = old_none;
  plan::planner_params().set(old_redecide, "graph-redecide", "explored");
  EXPECT_NO_THROW(MagDqnPlanner planner(old_redecide));
  plan::PlannerConfig old_frontier = old_none;
  plan::planner_params().set(old_frontier, "graph-target", "frontier");
  EXPECT_THAT([&] { MagDqnPlanner planner(old_frontier); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("old.json: trained under --graph-target centre, the options ask for "
                            "--graph-target frontier")));
}

// A model file trained under the cells explored rule records it; the planner follows it where
// the options give no explored rule, accepts it given, and refuses another one given. Files
// without it leave the options' rule in force.
TEST(MagDqnPlanner, FollowsTheModelFilesExploredRuleUnlessTheOptionsGiveAnother) {
  const auto dir = magex::testing::make_temp_dir("magdqn_explored_rule");
  ChebGcn net = frontier_distance_network(true);
  ChebGcnConfig cells_config = net.config();
  cells_config.explored_rule = "cells";
  ChebGcn cells_net(cells_config, 1);
  std::copy(net.parameters().begin(), net.parameters().end(), cells_net.parameters().begin());
  const auto file = dir / "cells.json";
  save_model(file, cells_net);
  EXPECT_NE(read_file(file).find("\"explored_rule\":\"cells\""), std::string::npos);

  plan::PlannerConfig none;
  none.model_path = file.string();
  const MagDqnPlanner followed(none);
  EXPECT_EQ(followed.config().explored_rule, plan::ExploredRule::kCellsDetected);
  EXPECT_EQ(followed.config().graph_target, plan::GraphTarget::kFrontier);

  plan::PlannerConfig same = none;
  plan::planner_params().set(same, "graph-target", "frontier");
  plan::planner_params().set(same, "explored-rule", "cells");
  EXPECT_TRUE(same.explored_rule_given);
  EXPECT_NO_THROW(MagDqnPlanner planner(same));

  plan::PlannerConfig segment = none;
  plan::planner_params().set(segment, "explored-rule", "segment");
  EXPECT_THAT([&] { MagDqnPlanner planner(segment); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("cells.json: trained under --graph-target frontier --graph-redecide "
                            "seen --explored-rule cells, the options ask for --explored-rule "
                            "segment")));

  // A file without the field: the options' rule, whichever it is.
  const auto plain = dir / "plain.json";
  save_model(plain, frontier_distance_network(true));
  EXPECT_EQ(read_file(plain).find("explored_rule"), std::string::npos);
  plan::PlannerConfig plain_centre;
  plain_centre.model_path = plain.string();
  plan::planner_params().set(plain_centre, "explored-rule", "centre");
  EXPECT_EQ(MagDqnPlanner(plain_centre).config().explored_rule, plan::ExploredRule::kCentreVisited);

  // The recorded rule is checked on load: only cells, and not under centre targets.
  ChebGcnConfig bad = cells_config;
  bad.explored_rule = "segment";
  EXPECT_THROW(bad.validate(), ConfigError);
  bad.explored_rule = "cells";
  bad.graph_target = "centre";
  EXPECT_THROW(bad.validate(), ConfigError);
  // with_planner_semantics records cells and nothing for the other rules.
  plan::PlannerConfig pc;
  pc.graph_target = plan::GraphTarget::kFrontier;
  pc.explored_rule = plan::ExploredRule::kCellsDetected;
  EXPECT_EQ(with_planner_semantics({}, pc).explored_rule, "cells");
  pc.explored_rule = plan::ExploredRule::kCentreVisited;
  EXPECT_EQ(with_planner_semantics({}, pc).explored_rule, "");
}

// The trainer records what it trained under: the network and its file carry frontier targets
// (and the redecide rule) when the episodes used them, and nothing under centre.
TEST(Trainer, RecordsTheTargetSemanticsOfItsEpisodes) {
  const Corridor corridor;
  const auto dir = magex::testing::make_temp_dir("trainer_semantics");
  TrainConfig c = learning_config(TrainMode::kCentralised);
  {
    Trainer centre(c, corridor.maps());
    EXPECT_EQ(centre.network().config().graph_target, "centre");
    save_model(dir / "centre.json", centre.network());
    EXPECT_EQ(read_file(dir / "centre.json").find("graph_"), std::string::npos);
  }
  c.planner.graph_target = plan::GraphTarget::kFrontier;
  c.planner.graph_redecide = plan::GraphRedecide::kExplored;
  Trainer frontier(c, corridor.maps());
  frontier.run_episode();
  save_model(dir / "frontier.json", frontier.network());
  const ChebGcn back = load_model(dir / "frontier.json");
  EXPECT_EQ(back.config().graph_target, "frontier");
  EXPECT_EQ(back.config().graph_redecide, "explored");
}

}  // namespace
}  // namespace magex::learn
