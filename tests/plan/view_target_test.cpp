// SPDX-License-Identifier: MIT
// The view target semantics (GraphTarget::kView, ViewGain) and the cells explored rule
// (ExploredRule::kCellsDetected), against brute-force counts on seeded maps.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "magex/core/error.hpp"
#include "magex/map/distance_field.hpp"
#include "magex/plan/graph_planner.hpp"
#include "magex/plan/hungarian_planner.hpp"
#include "magex/plan/view_gain.hpp"
#include "magex/sim/lidar.hpp"
#include "magex/sim/simulation.hpp"
#include "magex/sim/world.hpp"
#include "plan_test_util.hpp"

namespace magex::plan {
namespace {

// The number of undetected cells visible from reachable cell c, counted afresh.
int brute_gain(const sim::World& world, std::size_t c) {
  if (!world.is_reachable(c))
    return 0;
  int g = 0;
  world.context().for_each_visible(c, [&](std::size_t u) { g += world.is_detected(u) ? 0 : 1; });
  return g;
}

// The reachable cell of `node` with gain > 0 maximising gain / (1 + d), counted afresh; the
// score of that cell (0 when none).
double brute_best_score(const sim::World& world, const seg::RegionGraph& g,
                        const map::DistanceField& field, int node) {
  double best = 0.0;
  for (std::size_t c = 0; c < world.map().size(); ++c) {
    if (g.labels[c] != node || !world.is_reachable(c))
      continue;
    const int gain = brute_gain(world, c);
    const double d = field.distance(c);
    if (gain > 0 && d < map::kUnreachable)
      best = std::max(best, gain / (1.0 + d));
  }
  return best;
}

TEST(ViewGain, FollowsTheDetectionsLikeAFreshCount) {
  int compared = 0;
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    const map::GridMap m = testutil::random_connected_map(24, 18, 0.2, seed);
    const seg::RegionGraph g = testutil::tile_region_graph(m, 6);
    const sim::Lidar lidar(4);
    const Cell start = testutil::random_free_cell(m, seed);
    sim::World world(m, lidar, start, 1);
    ViewGain view;
    view.reset(g);
    view.update(world);  // nothing detected yet
    for (int k = 0; k < 8; ++k) {
      const Cell at = k == 0 ? start : testutil::random_free_cell(m, seed * 31 + k);
      if (!world.is_reachable(m.index(at)))
        continue;
      world.sense_from(at);
      view.update(world);
      for (std::size_t c = 0; c < m.size(); ++c) {
        ASSERT_EQ(view.gain(c), brute_gain(world, c)) << "seed " << seed << " cell " << c;
        ++compared;
      }
      // The chosen cell of every node has the best score of its node.
      const map::DistanceField field(m, at);
      std::vector<int> nodes;
      for (int n = 0; n < g.num_nodes(); ++n)
        nodes.push_back(n);
      std::vector<UndetectedCells::Nearest> out;
      view.best(field, nodes, out);
      for (int n : nodes) {
        const double want = brute_best_score(world, g, field, n);
        const UndetectedCells::Nearest& b = out[static_cast<std::size_t>(n)];
        if (want == 0.0) {
          EXPECT_EQ(b.cell, UndetectedCells::kNone);
          continue;
        }
        ASSERT_NE(b.cell, UndetectedCells::kNone);
        EXPECT_EQ(g.labels[b.cell], n);
        EXPECT_EQ(b.distance, field.distance(b.cell));
        EXPECT_DOUBLE_EQ(brute_gain(world, b.cell) / (1.0 + b.distance), want);
      }
    }
  }
  EXPECT_GT(compared, 10000);
}

TEST(ViewGain, PrefersTheCellThatSeesMorePerStep) {
  // A 1 x 21 corridor, one node, lidar 3, the agent at 0 has seen 0..3. Cell c >= 4 sees
  // c-3..c+3, of which 4..c+3 are undetected: gain c at distance c up to c = 7 (7/8), then 7 at
  // distance c (7/9 at 8): the target is 7, not the nearest undetected cell 4 (4/5).
  const map::GridMap m = map::GridMap::from_ascii(std::string(21, '.') + "\n");
  std::vector<int> labels(m.size(), 0);
  const seg::RegionGraph g = testutil::graph_from_labels(m, labels);
  const sim::Lidar lidar(3);
  sim::World world(m, lidar, Cell{0, 0}, 1);
  world.sense_from(Cell{0, 0});
  ViewGain view;
  view.reset(g);
  view.update(world);
  EXPECT_EQ(view.gain(m.index(Cell{0, 0})), 0);
  EXPECT_EQ(view.gain(m.index(Cell{4, 0})), 4);
  EXPECT_EQ(view.gain(m.index(Cell{7, 0})), 7);
  EXPECT_EQ(view.gain(m.index(Cell{8, 0})), 7);
  const map::DistanceField field(m, Cell{0, 0});
  std::vector<UndetectedCells::Nearest> out;
  const std::vector<int> nodes = {0};
  view.best(field, nodes, out);
  EXPECT_EQ(out[0].cell, m.index(Cell{7, 0}));
  EXPECT_EQ(out[0].distance, 7.0);
}

TEST(ExploredRule, CellsIgnoresCentreVisitsAndNeedsUndetectedTargets) {
  EXPECT_EQ(parse_explored_rule("cells"), ExploredRule::kCellsDetected);
  EXPECT_EQ(to_string(ExploredRule::kCellsDetected), "cells");
  EXPECT_EQ(parse_graph_target("view"), GraphTarget::kView);
  EXPECT_EQ(to_string(GraphTarget::kView), "view");
  const map::GridMap m = testutil::random_connected_map(20, 14, 0.2, 3);
  const seg::RegionGraph g = testutil::tile_region_graph(m, 5);
  PlannerConfig config;
  config.explored_rule = ExploredRule::kCellsDetected;
  const std::string want =
      "option 'explored_rule' = 'cells': needs --graph-target frontier or view";
  try {
    config.validate();
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), want);
  }
  EXPECT_THROW(PlannerRegistry::instance().create("hungarian", config), ConfigError);
  // A planner built without the registry refuses it at reset.
  HungarianPlanner p(config);
  Problem problem;
  problem.map = &m;
  problem.graph = &g;
  problem.start = testutil::random_free_cell(m, 3);
  problem.num_agents = 2;
  try {
    p.reset(problem);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), want);
  }
  config.graph_target = GraphTarget::kFrontier;
  EXPECT_NO_THROW(config.validate());
}

// Checks every decision under view targets: the target is a reachable cell of an unexplored
// node that still sees undetected cells, with the best score of its node.
class ViewChecker final : public sim::Controller {
 public:
  ViewChecker(GraphPlanner& planner, const seg::RegionGraph& g)
      : planner_(planner), inner_(planner), graph_(g) {}
  void decide(const sim::World& world, std::span<const int> idle,
              std::vector<sim::Assignment>& out) override {
    const std::size_t before = out.size();
    inner_.decide(world, idle, out);
    if (planner_.targetable_nodes().empty())
      return;  // clean-up: the simulator's rule
    for (std::size_t k = before; k < out.size(); ++k) {
      const sim::Assignment& a = out[k];
      const std::size_t index = world.map().index(a.target);
      ASSERT_TRUE(world.is_reachable(index));
      const int node = graph_.labels[index];
      ASSERT_GE(node, 0);
      EXPECT_FALSE(planner_.tracker().is_explored(node));
      EXPECT_GT(brute_gain(world, index), 0);
      const map::DistanceField field(world.map(), world.agent(a.agent).planning_cell());
      EXPECT_DOUBLE_EQ(brute_gain(world, index) / (1.0 + field.distance(index)),
                       brute_best_score(world, graph_, field, node));
      ++checked_;
    }
  }
  bool should_replan(const sim::World& world, int agent) override {
    return inner_.should_replan(world, agent);
  }
  int checked() const { return checked_; }

 private:
  GraphPlanner& planner_;
  PlannerController inner_;
  const seg::RegionGraph& graph_;
  int checked_ = 0;
};

TEST(GraphTarget, ViewTargetsAreTheBestViewCellOfTheirNode) {
  int checked = 0;
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    const map::GridMap m = testutil::random_connected_map(20, 14, 0.2, seed + 10);
    const seg::RegionGraph g = testutil::tile_region_graph(m, 5);
    const Cell start = testutil::random_free_cell(m, seed);
    for (const ExploredRule rule : {ExploredRule::kSegmentDetected, ExploredRule::kCellsDetected}) {
      for (const GraphRedecide redecide : {GraphRedecide::kSeen, GraphRedecide::kExplored}) {
        for (const std::string name : {"graph-frontier", "hungarian", "mtsp"}) {
          for (int agents : {1, 3}) {
            SCOPED_TRACE(name + " " + to_string(rule) + " " + to_string(redecide) + " " +
                         testutil::describe(seed, m, start, agents));
            PlannerConfig config;
            config.graph_target = GraphTarget::kView;
            config.graph_redecide = redecide;
            config.explored_rule = rule;
            std::unique_ptr<Planner> p = PlannerRegistry::instance().create(name, config);
            auto* graph_planner = dynamic_cast<GraphPlanner*>(p.get());
            ASSERT_NE(graph_planner, nullptr);
            Problem problem;
            problem.map = &m;
            problem.graph = &g;
            problem.start = start;
            problem.num_agents = agents;
            problem.seed = seed;
            p->reset(problem);
            ViewChecker controller(*graph_planner, g);
            sim::SimConfig sc;
            sc.sensor_range_cells = 3;
            const sim::EpisodeResult r = sim::run_episode(m, start, agents, controller, sc);
            EXPECT_EQ(r.status, sim::EpisodeStatus::kCovered);
            checked += controller.checked();
          }
        }
      }
    }
  }
  EXPECT_GT(checked, 300);
}

TEST(GraphTarget, CellsRuleLeavesNoUndetectedCellToTheCleanUp) {
  // Under the cells rule a node stays targetable while it holds an undetected cell, so with one
  // agent graph-frontier under frontier targets heads for the nearest undetected cell of the
  // whole map (as the grid frontier planner does with one agent) and never reaches the clean-up
  // while some labelled cell is undetected; under the segment rule a visited centre drops its
  // node's remaining cells.
  for (std::uint64_t seed = 0; seed < 8; ++seed) {
    const map::GridMap m = testutil::random_connected_map(24, 16, 0.25, seed + 20);
    const seg::RegionGraph g = testutil::tile_region_graph(m, 6);
    const Cell start = testutil::random_free_cell(m, seed);
    SCOPED_TRACE(testutil::describe(seed, m, start, 1));
    PlannerConfig config;
    config.graph_target = GraphTarget::kFrontier;
    config.explored_rule = ExploredRule::kCellsDetected;
    std::unique_ptr<Planner> p = PlannerRegistry::instance().create("graph-frontier", config);
    auto* graph_planner = dynamic_cast<GraphPlanner*>(p.get());
    Problem problem;
    problem.map = &m;
    problem.graph = &g;
    problem.start = start;
    problem.num_agents = 1;
    p->reset(problem);
    sim::SimConfig sc;
    sc.sensor_range_cells = 3;
    sim::Simulation s(m, start, 1, sc);
    PlannerController controller(*p);
    std::vector<sim::Assignment> out;
    int decisions = 0;
    while (!s.done()) {
      out.clear();
      const bool deciding = !s.idle_agents().empty();
      controller.decide(s.world(), s.idle_agents(), out);
      const sim::World& w = s.world();
      bool labelled_left = false;
      for (std::size_t i = 0; i < m.size(); ++i)
        labelled_left |= g.labels[i] >= 0 && w.is_reachable(i) && !w.is_detected(i);
      if (deciding) {
        EXPECT_EQ(graph_planner->targetable_nodes().empty(), !labelled_left);
      }
      for (const sim::Assignment& a : out) {
        const map::DistanceField field(m, w.agent(a.agent).planning_cell());
        double nearest = map::kUnreachable;
        for (std::size_t i = 0; i < m.size(); ++i) {
          if (w.is_reachable(i) && !w.is_detected(i))
            nearest = std::min(nearest, field.distance(i));
        }
        EXPECT_EQ(field.distance(m.index(a.target)), nearest);
        ++decisions;
      }
      s.step(out, &controller);
    }
    EXPECT_GT(decisions, 0);
  }
}

}  // namespace
}  // namespace magex::plan
