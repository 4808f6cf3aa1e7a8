// SPDX-License-Identifier: MIT
// The shipped frontier-target model, models/magdqn-frontier.json: its shape, and its first
// decisions on a generated floor plan under --graph-target frontier --explored-rule cells (the
// semantics its file records) against its own Q-values and
// an independent shortest-path search for the cells the chosen regions send the agents to.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <queue>
#include <set>
#include <string>
#include <vector>

#include "magex/env/environment.hpp"
#include "magex/exp/trial.hpp"
#include "magex/learn/magdqn_planner.hpp"
#include "magex/learn/model_file.hpp"
#include "magex/sim/simulation.hpp"
#include "test_support.hpp"

namespace magex {
namespace {

namespace fs = std::filesystem;

const fs::path kSource(MAGEX_SOURCE_DIR);

using testing::distances_from;

// Three agents at one start of a generated 80 x 60 floor plan. Their first observations are
// equal rows (the same cell, node and distances), so the team rule's max-Q assignment gives them
// the three valid regions of largest Q; under frontier targets each heads for its region's
// undetected cell nearest to the start (ties to the lowest row-major index).
TEST(FrontierModel, FirstDecisionsAreTheRegionsOfLargestQAndTheirNearestUndetectedCells) {
  const fs::path file = kSource / "models" / "magdqn-frontier.json";
  const learn::ChebGcn net = learn::load_model(file);
  ASSERT_EQ(net.config().feature_set, "paper+territory+frontier");
  ASSERT_GE(net.config().chebyshev_order, 2) << "decisions use more than one hop";
  ASSERT_TRUE(net.config().learned_prior) << "no hand-set term in Q";
  ASSERT_EQ(net.config().decision, "team");
  ASSERT_EQ(net.config().graph_target, "frontier") << "the file records what it was trained under";
  ASSERT_EQ(net.config().graph_redecide, "seen");
  ASSERT_EQ(net.config().explored_rule, "cells");

  exp::MapSource source;
  source.floorplan_seed = 11;
  source.floorplan.width_cells = 80;
  source.floorplan.height_cells = 60;
  const exp::PreparedMap prepared = exp::prepare(source, exp::SegmentationSettings{}, 10);
  const map::GridMap& m = prepared.map;
  const seg::RegionGraph& g = prepared.graph;
  const int n = g.num_nodes();
  const int agents = 3;
  const Cell start = g.nodes[0].centre;

  env::EnvConfig ec;
  ec.features = env::FeatureSet::kPaperTerritoryFrontier;
  ec.decision = env::DecisionRule::kTeam;
  ec.planner.graph_target = plan::GraphTarget::kFrontier;
  ec.planner.explored_rule = plan::ExploredRule::kCellsDetected;  // as the file records
  env::Environment environment(ec);
  environment.reset({"floorplan", &m, &g}, agents, start);
  ASSERT_FALSE(environment.done());
  const int width = environment.feature_count();
  ASSERT_EQ(width, net.config().input_features);
  for (int r = 1; r < agents; ++r) {
    const auto a = environment.observation(0);
    const auto b = environment.observation(r);
    ASSERT_TRUE(std::equal(a.begin(), a.end(), b.begin())) << "rows differ";
  }
  learn::ChebGcn::Matrix x(n, width);
  const auto row = environment.observation(0);
  for (int v = 0; v < n; ++v) {
    for (int f = 0; f < width; ++f)
      x(v, f) = row[static_cast<std::size_t>(v * width + f)];
  }
  const auto op = learn::region_graph_operator(g);
  learn::ChebGcn::Workspace ws;
  learn::ChebGcn::Vector q;
  net.q_values(*op, x, ws, q, environment.turn().valid);
  std::vector<std::pair<float, int>> ranked;
  for (int v = 0; v < n; ++v) {
    if (environment.turn().valid[static_cast<std::size_t>(v)] != 0)
      ranked.push_back({q(v), v});
  }
  ASSERT_GE(ranked.size(), 4u);
  std::sort(ranked.rbegin(), ranked.rend());
  ASSERT_GT(ranked[2].first - ranked[3].first, 1e-4f) << "no near tie for the third place";

  // Each chosen region's nearest undetected reachable cell, by this test's own search.
  const std::vector<double> d = distances_from(m, start);
  std::set<Cell> expected;
  for (int k = 0; k < agents; ++k) {
    const int v = ranked[static_cast<std::size_t>(k)].second;
    std::size_t best = m.size();
    for (std::size_t i = 0; i < m.size(); ++i) {
      if (g.labels[i] != v || !std::isfinite(d[i]) || environment.world().is_detected(i))
        continue;
      if (best == m.size() || d[i] < d[best])
        best = i;
    }
    ASSERT_LT(best, m.size()) << "region " << v << " holds no undetected cell";
    expected.insert(m.cell(best));
  }

  plan::PlannerConfig config;
  config.model_path = file.string();  // no graph target given: the planner takes the file's
  const std::unique_ptr<plan::Planner> planner = exp::planner_registry().create("magdqn", config);
  plan::Problem problem;
  problem.map = &m;
  problem.graph = &g;
  problem.start = start;
  problem.num_agents = agents;
  planner->reset(problem);
  plan::PlannerController controller(*planner);
  sim::Simulation sim(m, start, agents, sim::SimConfig{});
  std::vector<sim::Assignment> out;
  controller.decide(sim.world(), sim.idle_agents(), out);
  std::set<Cell> got;
  for (const sim::Assignment& a : out)
    got.insert(a.target);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(got, expected);
}

// trials.csv records the explored rule each planner acted under: the model file's for magdqn run
// without --explored-rule, the options' for a classical planner.
TEST(FrontierModel, ATrialRecordsTheExploredRuleTheModelFileActsUnder) {
  exp::MapSource source;
  source.floorplan_seed = 11;
  source.floorplan.width_cells = 60;
  source.floorplan.height_cells = 50;
  const exp::PreparedMap prepared = exp::prepare(source, exp::SegmentationSettings{}, 10);
  plan::PlannerConfig config;
  config.model_path = (kSource / "models" / "magdqn-frontier.json").string();
  ASSERT_FALSE(config.explored_rule_given);
  const Cell start = prepared.graph.nodes[0].centre;
  const exp::TrialOutcome learned =
      exp::run_trial(prepared, "magdqn", config, sim::SimConfig{}, start, 2, 7);
  EXPECT_EQ(learned.explored_rule, plan::ExploredRule::kCellsDetected);
  EXPECT_EQ(exp::make_trial_row("floorplan", "magdqn", 2, 0, 7, start, learned.episode,
                                learned.explored_rule)
                .explored_rule,
            "cells");
  const exp::TrialOutcome classical =
      exp::run_trial(prepared, "hungarian", config, sim::SimConfig{}, start, 2, 7);
  EXPECT_EQ(classical.explored_rule, config.explored_rule);
}

}  // namespace
}  // namespace magex
