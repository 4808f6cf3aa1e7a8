// SPDX-License-Identifier: MIT
#include "magex/learn/policy.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>
#include <vector>

#include "../plan/plan_test_util.hpp"
#include "magex/env/environment.hpp"
#include "magex/learn/action_selection.hpp"
#include "magex/learn/magdqn_planner.hpp"
#include "magex/learn/node_features.hpp"

namespace magex::learn {
namespace {

// A random network on paper+territory (Glorot weights from the seed, the head made larger so
// that its choices differ from the prior's), acting by `rule`.
ChebGcn territory_network(const char* rule, std::uint64_t seed) {
  ChebGcnConfig c;
  c.feature_set = "paper+territory";
  c.input_features = 6;
  c.chebyshev_order = 2;
  c.layer_widths = {4};
  c.decision = rule;
  c.input_prior = distance_prior(FeatureSet::kPaperTerritory, 1.0);
  ChebGcn net(c, seed);
  for (float& p : net.parameters())
    p *= 3.0f;
  return net;
}

// A two-row turn over four nodes of which 0, 2 and 3 are valid, and its observations.
struct TwoRows {
  env::Turn turn;
  std::vector<float> observations;
  ScaledLaplacian graph;
  TwoRows() {
    turn.agents = {0, 1};
    turn.idle = {0, 1};
    turn.valid = {1, 0, 1, 1};
    turn.distinct = true;
    Eigen::MatrixXd w = Eigen::MatrixXd::Zero(4, 4);
    w(0, 1) = w(1, 0) = w(1, 2) = w(2, 1) = w(2, 3) = w(3, 2) = 1.0;
    graph = ScaledLaplacian(scaled_laplacian_from_weights(w));
    Rng rng(3);
    for (int i = 0; i < 2 * 4 * 6; ++i)
      observations.push_back(static_cast<float>(rng.uniform(0.0, 2.0)));
  }
  FeatureMatrix row(int r) const {
    return Eigen::Map<const FeatureMatrix>(observations.data() + r * 24, 4, 6);
  }
};

TEST(QChooser, GreedyChoicesAreTheArgmaxOfOneRowAndTheMaxQAssignmentOfSeveral) {
  const TwoRows t;
  const ChebGcn a = territory_network("joint", 1);
  const ChebGcn b = territory_network("joint", 2);
  const auto network_of = [&](int agent) -> const ChebGcn& { return agent == 0 ? a : b; };
  QChooser chooser;
  std::vector<int> out;
  chooser.choose(t.turn, t.observations, 6, t.graph, network_of, 0.0, nullptr, out);
  ChebGcn::Workspace ws;
  ChebGcn::Vector qa;
  ChebGcn::Vector qb;
  a.q_values(t.graph, t.row(0), ws, qa, t.turn.valid);
  b.q_values(t.graph, t.row(1), ws, qb, t.turn.valid);
  std::vector<float> q(qa.data(), qa.data() + 4);
  q.insert(q.end(), qb.data(), qb.data() + 4);
  EXPECT_EQ(out, max_q_assignment(q, 2, 4, std::vector<int>{0, 2, 3}));
  // One row: its masked argmax.
  env::Turn one = t.turn;
  one.agents = {1};
  one.idle = {1};
  one.distinct = false;
  const std::vector<float> second(t.observations.begin() + 24, t.observations.end());
  chooser.choose(one, second, 6, t.graph, network_of, 0.0, nullptr, out);
  EXPECT_EQ(out, std::vector<int>{
                     masked_argmax(std::span<const float>(qb.data(), 4), one.valid).value()});
}

// With epsilon 1 every idle row explores: a uniformly random valid node no other row got.
TEST(QChooser, ExploringRowsTakeValidNodesNoOtherRowGot) {
  const TwoRows t;
  const ChebGcn net = territory_network("joint", 1);
  const auto network_of = [&](int) -> const ChebGcn& { return net; };
  QChooser chooser;
  std::set<int> seen;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    Rng rng(seed);
    std::vector<int> out;
    chooser.choose(t.turn, t.observations, 6, t.graph, network_of, 1.0, &rng, out);
    ASSERT_EQ(out.size(), 2u);
    EXPECT_NE(out[0], out[1]);
    for (int v : out) {
      EXPECT_EQ(t.turn.valid[static_cast<std::size_t>(v)], 1) << v;
      seen.insert(v);
    }
  }
  EXPECT_EQ(seen, (std::set<int>{0, 2, 3}));
}

// The magdqn planner is the environment's pieces behind plan::Planner: for each rule its
// episode equals the environment's under the same policy's greedy choices.
TEST(MagDqnPlanner, PlaysTheEnvironmentsEpisodeUnderEachRule) {
  for (const char* rule : {kSequentialDecision, kJointDecision, kTeamDecision}) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const map::GridMap m = plan::testutil::random_connected_map(36, 24, 0.25, seed);
      const seg::RegionGraph g = plan::testutil::tile_region_graph(m, 6);
      const Cell start = plan::testutil::random_free_cell(m, seed);
      const int agents = static_cast<int>(seed) + 1;
      SCOPED_TRACE(std::string(rule) + ", " + plan::testutil::describe(seed, m, start, agents));
      const ChebGcn net = territory_network(rule, seed);
      MagDqnPlanner planner(plan::PlannerConfig{}, net);
      plan::Problem p;
      p.map = &m;
      p.graph = &g;
      p.start = start;
      p.num_agents = agents;
      planner.reset(p);
      plan::PlannerController controller(planner);
      const sim::EpisodeResult expected =
          sim::run_episode(m, start, agents, controller, sim::SimConfig{});

      env::EnvConfig c;
      c.features = FeatureSet::kPaperTerritory;
      c.decision = env::parse_decision_rule(rule);
      env::Environment environment(c);
      Policy policy(net);
      const auto op = region_graph_operator(g);
      environment.reset({"random", &m, &g}, agents, start);
      std::vector<int> choices;
      while (!environment.done()) {
        policy.act(environment.turn(), environment.observations(), environment.feature_count(), *op,
                   choices);
        environment.step(choices);
      }
      const sim::EpisodeResult& got = environment.result();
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

}  // namespace
}  // namespace magex::learn
