// SPDX-License-Identifier: MIT
// Behaviour of each planner on small hand-drawn situations.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "magex/plan/frontier_planner.hpp"
#include "magex/plan/graph_frontier_planner.hpp"
#include "magex/plan/hungarian_planner.hpp"
#include "magex/plan/mtsp_planner.hpp"
#include "magex/plan/nearest_planner.hpp"
#include "magex/sim/lidar.hpp"
#include "magex/sim/nearest_controller.hpp"
#include "magex/sim/world.hpp"
#include "plan_test_util.hpp"

namespace magex::plan {
namespace {

// A 1 x 41 corridor; segments of one cell each so that every cell is a node.
const map::GridMap& corridor() {
  static const map::GridMap m = map::GridMap::from_ascii(std::string(41, '.') + "\n");
  return m;
}

std::vector<int> labels_by_column(const map::GridMap& m, std::vector<int> cut_x) {
  std::vector<int> labels(m.size(), -1);
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (!m.is_free(i))
      continue;
    int s = 0;
    while (s < static_cast<int>(cut_x.size()) &&
           m.cell(i).x >= cut_x[static_cast<std::size_t>(s)]) {
      ++s;
    }
    labels[i] = s;
  }
  return labels;
}

Problem problem_for(const map::GridMap& m, const seg::RegionGraph* g, Cell start, int agents) {
  Problem p;
  p.map = &m;
  p.graph = g;
  p.start = start;
  p.num_agents = agents;
  p.seed = 1;
  return p;
}

TEST(FrontierPlanner, DiscountSendsTheSecondAgentTheOtherWay) {
  const map::GridMap& m = corridor();
  const sim::Lidar lidar(3);
  sim::World world(m, lidar, Cell{20, 0}, 2);
  world.sense_from(Cell{20, 0});
  FrontierPlanner planner{PlannerConfig{}};
  planner.reset(problem_for(m, nullptr, Cell{20, 0}, 2));
  const std::vector<int> idle = {0, 1};
  const PlanResult r = planner.plan(world, idle);
  ASSERT_EQ(r.assignments.size(), 2u);
  // Frontiers (16, 0) and (24, 0) are equally far; agent 0 takes the first in row-major order,
  // and the discount around it sends agent 1 to the other.
  EXPECT_EQ(r.assignments[0].target, (Cell{16, 0}));
  EXPECT_EQ(r.assignments[1].target, (Cell{24, 0}));
}

TEST(FrontierPlanner, BusyAgentsTargetsAreDiscountedToo) {
  const map::GridMap& m = corridor();
  const sim::Lidar lidar(3);
  sim::World world(m, lidar, Cell{20, 0}, 2);
  world.sense_from(Cell{20, 0});
  world.mutable_agent(0).target = Cell{16, 0};
  FrontierPlanner planner{PlannerConfig{}};
  planner.reset(problem_for(m, nullptr, Cell{20, 0}, 2));
  const std::vector<int> idle = {1};
  const PlanResult r = planner.plan(world, idle);
  ASSERT_EQ(r.assignments.size(), 1u);
  EXPECT_EQ(r.assignments[0].target, (Cell{24, 0}));
}

TEST(FrontierPlanner, BetaTradesUtilityAgainstDistance) {
  // Frontiers at (6, 0) and (14, 0); a busy agent already targets (6, 0), so its utility is
  // discounted to 0. The idle agent at (7, 0) is near it: with beta = 0 it ignores the cost and
  // takes the far, undiscounted frontier; with a large beta the short walk wins.
  const map::GridMap& m = corridor();
  const sim::Lidar lidar(3);
  sim::World world(m, lidar, Cell{10, 0}, 2);
  world.sense_from(Cell{10, 0});  // frontiers (6, 0) and (14, 0)
  world.mutable_agent(0).target = Cell{6, 0};
  world.mutable_agent(1).position = Cell{7, 0};
  const std::vector<int> idle = {1};
  PlannerConfig c;
  c.frontier_beta = 0.0;
  FrontierPlanner free_planner(c);
  free_planner.reset(problem_for(m, nullptr, Cell{10, 0}, 2));
  EXPECT_EQ(free_planner.plan(world, idle).assignments.at(0).target, (Cell{14, 0}));
  c.frontier_beta = 10.0;
  FrontierPlanner costly(c);
  costly.reset(problem_for(m, nullptr, Cell{10, 0}, 2));
  EXPECT_EQ(costly.plan(world, idle).assignments.at(0).target, (Cell{6, 0}));
}

TEST(FrontierPlanner, ReplansWhenTheTargetIsDetected) {
  const map::GridMap& m = corridor();
  const sim::Lidar lidar(3);
  sim::World world(m, lidar, Cell{20, 0}, 1);
  world.sense_from(Cell{20, 0});
  FrontierPlanner planner{PlannerConfig{}};
  planner.reset(problem_for(m, nullptr, Cell{20, 0}, 1));
  world.mutable_agent(0).target = Cell{24, 0};
  EXPECT_FALSE(planner.on_agent_step(world, 0));
  world.sense_from(Cell{21, 0});
  EXPECT_TRUE(planner.on_agent_step(world, 0));
}

TEST(FrontierPlanner, PaperVariantDrivesOnToItsTarget) {
  const map::GridMap& m = corridor();
  const sim::Lidar lidar(3);
  sim::World world(m, lidar, Cell{20, 0}, 1);
  world.sense_from(Cell{20, 0});
  FrontierPlanner planner{PlannerConfig{}, FrontierPlanner::Variant::kPaper};
  EXPECT_EQ(planner.name(), "frontier-paper");
  planner.reset(problem_for(m, nullptr, Cell{20, 0}, 1));
  world.mutable_agent(0).target = Cell{24, 0};
  world.sense_from(Cell{21, 0});
  EXPECT_FALSE(planner.on_agent_step(world, 0));
}

TEST(FrontierPlanner, ReportsNoFrontierWhenAllIsDetected) {
  const map::GridMap m = map::GridMap::from_ascii("...\n");
  const sim::Lidar lidar(5);
  sim::World world(m, lidar, Cell{0, 0}, 1);
  world.sense_from(Cell{0, 0});
  FrontierPlanner planner{PlannerConfig{}};
  planner.reset(problem_for(m, nullptr, Cell{0, 0}, 1));
  const std::vector<int> idle = {0};
  const PlanResult r = planner.plan(world, idle);
  EXPECT_EQ(r.status, PlanStatus::kNoFrontier);
  EXPECT_TRUE(r.assignments.empty());
}

// Corridor nodes: [0, 10), [10, 20), [20, 30), [30, 41); centres near 4/5, 14/15, 24/25, 35.
struct CorridorGraph {
  CorridorGraph()
      : graph(testutil::graph_from_labels(corridor(), labels_by_column(corridor(), {10, 20, 30}))) {
  }
  seg::RegionGraph graph;
};

TEST(GraphFrontierPlanner, EachAgentTakesTheNearestUntakenNode) {
  const map::GridMap& m = corridor();
  const CorridorGraph cg;
  const sim::Lidar lidar(1);
  sim::World world(m, lidar, Cell{16, 0}, 2);
  world.sense_from(Cell{16, 0});
  GraphFrontierPlanner planner{PlannerConfig{}};
  planner.reset(problem_for(m, &cg.graph, Cell{16, 0}, 2));
  const std::vector<int> idle = {0, 1};
  const PlanResult r = planner.plan(world, idle);
  ASSERT_EQ(r.assignments.size(), 2u);
  EXPECT_EQ(r.assignments[0].target, cg.graph.nodes[1].centre);
  // Node 1 is taken; nodes 0 and 2 are then the nearest, 2 is nearer from 16.
  EXPECT_EQ(r.assignments[1].target, cg.graph.nodes[2].centre);
}

TEST(GraphFrontierPlanner, ExtraAgentsWaitAndJoinTheCleanUp) {
  const map::GridMap& m = corridor();
  const CorridorGraph cg;
  const sim::Lidar lidar(1);
  sim::World world(m, lidar, Cell{16, 0}, 6);
  world.sense_from(Cell{16, 0});
  GraphFrontierPlanner planner{PlannerConfig{}};
  planner.reset(problem_for(m, &cg.graph, Cell{16, 0}, 6));
  const std::vector<int> idle = {0, 1, 2, 3, 4, 5};
  const PlanResult r = planner.plan(world, idle);
  EXPECT_EQ(r.assignments.size(), 4u);  // four nodes, two agents wait
  EXPECT_EQ(r.status, PlanStatus::kOk);
}

TEST(GraphPlanner, ReplansWhenTheTargetNodeBecomesExplored) {
  const map::GridMap& m = corridor();
  const CorridorGraph cg;
  const sim::Lidar lidar(1);
  sim::World world(m, lidar, Cell{16, 0}, 2);
  world.sense_from(Cell{16, 0});
  PlannerConfig c;
  c.explored_rule = ExploredRule::kCentreVisited;
  GraphFrontierPlanner planner(c);
  planner.reset(problem_for(m, &cg.graph, Cell{16, 0}, 2));
  const std::vector<int> idle = {0, 1};
  (void)planner.plan(world, idle);
  const Cell node2 = cg.graph.nodes[2].centre;
  world.mutable_agent(0).target = node2;
  EXPECT_FALSE(planner.on_agent_step(world, 0));
  world.mutable_agent(1).position = node2;  // the other agent passes the centre
  EXPECT_TRUE(planner.on_agent_step(world, 0));
}

TEST(GraphPlanner, CleanUpTargetsUndetectedCellsOnceEveryNodeIsExplored) {
  const map::GridMap& m = corridor();
  const CorridorGraph cg;
  const sim::Lidar lidar(1);
  sim::World world(m, lidar, Cell{16, 0}, 1);
  world.sense_from(Cell{16, 0});
  PlannerConfig c;
  c.explored_rule = ExploredRule::kSegmentDetected;
  c.explored_fraction = 0.01;  // one detected cell explores a segment
  for (const Cell p : {Cell{5, 0}, Cell{25, 0}, Cell{35, 0}})
    world.sense_from(p);
  HungarianPlanner planner(c);
  planner.reset(problem_for(m, &cg.graph, Cell{16, 0}, 1));
  const std::vector<int> idle = {0};
  const PlanResult r = planner.plan(world, idle);
  EXPECT_TRUE(planner.tracker().all_explored());
  ASSERT_EQ(r.assignments.size(), 1u);
  // The built-in rule's choice: the nearest undetected cell.
  std::vector<sim::Assignment> expected;
  sim::NearestUndetectedController reference;
  reference.decide(world, idle, expected);
  EXPECT_EQ(r.assignments[0].target, expected.at(0).target);
  EXPECT_FALSE(world.is_detected(r.assignments[0].target));
  world.mutable_agent(0).target = r.assignments[0].target;
  EXPECT_FALSE(planner.on_agent_step(world, 0));
  world.sense_from(r.assignments[0].target);
  EXPECT_TRUE(planner.on_agent_step(world, 0));
}

TEST(GraphPlanner, ReportsNoFrontierWhenNothingIsLeft) {
  const map::GridMap m = map::GridMap::from_ascii("....\n");
  const seg::RegionGraph g = testutil::tile_region_graph(m, 2);
  const sim::Lidar lidar(5);
  sim::World world(m, lidar, Cell{0, 0}, 1);
  world.sense_from(Cell{0, 0});
  HungarianPlanner planner{PlannerConfig{}};  // segment rule, everything detected
  planner.reset(problem_for(m, &g, Cell{0, 0}, 1));
  const std::vector<int> idle = {0};
  EXPECT_EQ(planner.plan(world, idle).status, PlanStatus::kNoFrontier);
}

TEST(HungarianPlanner, MinimisesTotalDistanceWhereGreedyDoesNot) {
  // Nodes with centres at x = 4/5 and x = 14/15 (two segments); agent 0 at 9 is about equally
  // far from both and greedy gives it node 0, leaving agent 1 (at 0) the far node.
  const map::GridMap m = map::GridMap::from_ascii(std::string(20, '.') + "\n");
  const seg::RegionGraph g = testutil::graph_from_labels(m, labels_by_column(m, {10}));
  const Cell c0 = g.nodes[0].centre;
  const Cell c1 = g.nodes[1].centre;
  const sim::Lidar lidar(0);
  sim::World world(m, lidar, Cell{0, 0}, 2);
  world.mutable_agent(0).position = Cell{(c0.x + c1.x) / 2, 0};
  world.mutable_agent(1).position = Cell{0, 0};
  ASSERT_LE(std::abs(world.agent(0).position.x - c0.x), std::abs(world.agent(0).position.x - c1.x));
  const std::vector<int> idle = {0, 1};
  PlannerConfig c;
  c.explored_rule = ExploredRule::kCentreVisited;
  GraphFrontierPlanner greedy(c);
  greedy.reset(problem_for(m, &g, Cell{0, 0}, 2));
  HungarianPlanner optimal(c);
  optimal.reset(problem_for(m, &g, Cell{0, 0}, 2));
  const PlanResult rg = greedy.plan(world, idle);
  const PlanResult ro = optimal.plan(world, idle);
  ASSERT_EQ(rg.assignments.size(), 2u);
  ASSERT_EQ(ro.assignments.size(), 2u);
  EXPECT_EQ(rg.assignments[0].target, c0);
  EXPECT_EQ(ro.assignments[0].target, c1);  // agent 0 goes on, agent 1 takes the near node
  EXPECT_EQ(ro.assignments[1].target, c0);
}

TEST(HungarianPlanner, MoreAgentsThanNodesSendsTheNearestOnes) {
  const map::GridMap m = map::GridMap::from_ascii(std::string(20, '.') + "\n");
  const seg::RegionGraph g = testutil::graph_from_labels(m, labels_by_column(m, {10}));
  const sim::Lidar lidar(0);
  sim::World world(m, lidar, Cell{0, 0}, 4);
  world.mutable_agent(0).position = Cell{0, 0};
  world.mutable_agent(1).position = Cell{19, 0};
  world.mutable_agent(2).position = Cell{8, 0};  // centres are (4, 0) and (14, 0)
  world.mutable_agent(3).position = Cell{1, 0};
  PlannerConfig c;
  c.explored_rule = ExploredRule::kCentreVisited;
  HungarianPlanner planner(c);
  planner.reset(problem_for(m, &g, Cell{0, 0}, 4));
  const std::vector<int> idle = {0, 1, 2, 3};
  const PlanResult r = planner.plan(world, idle);
  ASSERT_EQ(r.assignments.size(), 2u);
  EXPECT_EQ(r.assignments[0].agent, 1);
  EXPECT_EQ(r.assignments[0].target, g.nodes[1].centre);
  EXPECT_EQ(r.assignments[1].agent, 3);
  EXPECT_EQ(r.assignments[1].target, g.nodes[0].centre);
}

TEST(HungarianPlanner, ReassignAllRetargetsBusyAgents) {
  // Agent 0 is busy heading for node 1 (x = 14), about to enter x = 13; agent 1 becomes idle at
  // x = 15. Re-solving for both sends agent 1 to node 1 and agent 0 back to node 0 (9 + 1 = 10
  // instead of 1 + 11 = 12); without reassignment agent 1 takes node 0 and agent 0 keeps going.
  const map::GridMap m = map::GridMap::from_ascii(std::string(20, '.') + "\n");
  const seg::RegionGraph g = testutil::graph_from_labels(m, labels_by_column(m, {10}));
  ASSERT_EQ(g.nodes[0].centre, (Cell{4, 0}));
  ASSERT_EQ(g.nodes[1].centre, (Cell{14, 0}));
  const sim::Lidar lidar(0);
  sim::World world(m, lidar, Cell{0, 0}, 2);
  sim::AgentState& busy = world.mutable_agent(0);
  busy.position = Cell{12, 0};
  busy.target = Cell{14, 0};
  busy.path = {Cell{13, 0}, Cell{14, 0}};
  busy.path_next = 0;
  world.mutable_agent(1).position = Cell{15, 0};
  const std::vector<int> idle = {1};
  PlannerConfig c;
  c.explored_rule = ExploredRule::kCentreVisited;
  c.hungarian_reassign_all = false;
  HungarianPlanner plain(c);
  plain.reset(problem_for(m, &g, Cell{0, 0}, 2));
  const PlanResult rp = plain.plan(world, idle);
  ASSERT_EQ(rp.assignments.size(), 1u);
  EXPECT_EQ(rp.assignments[0].agent, 1);
  EXPECT_EQ(rp.assignments[0].target, (Cell{4, 0}));
  c.hungarian_reassign_all = true;
  HungarianPlanner all(c);
  all.reset(problem_for(m, &g, Cell{0, 0}, 2));
  const PlanResult ra = all.plan(world, idle);
  ASSERT_EQ(ra.assignments.size(), 2u);
  EXPECT_EQ(ra.assignments[0].agent, 0);
  EXPECT_EQ(ra.assignments[0].target, (Cell{4, 0}));
  EXPECT_EQ(ra.assignments[1].agent, 1);
  EXPECT_EQ(ra.assignments[1].target, (Cell{14, 0}));
}

TEST(MtspPlanner, SplitsTheCorridorBetweenTwoAgents) {
  const map::GridMap& m = corridor();
  const seg::RegionGraph g =
      testutil::graph_from_labels(m, labels_by_column(m, {5, 10, 15, 20, 25, 30, 35}));
  const sim::Lidar lidar(1);
  sim::World world(m, lidar, Cell{20, 0}, 2);
  world.sense_from(Cell{20, 0});
  PlannerConfig c;
  c.explored_rule = ExploredRule::kCentreVisited;
  MtspPlanner planner(c);
  planner.reset(problem_for(m, &g, Cell{20, 0}, 2));
  const std::vector<int> idle = {0, 1};
  const PlanResult r = planner.plan(world, idle);
  ASSERT_EQ(r.assignments.size(), 2u);
  // One agent goes left, the other right.
  const int d0 = r.assignments[0].target.x - 20;
  const int d1 = r.assignments[1].target.x - 20;
  EXPECT_LT(d0 * d1, 0);
  const Routes& routes = planner.last_routes();
  EXPECT_EQ(routes.routes[0].size() + routes.routes[1].size(),
            static_cast<std::size_t>(planner.tracker().num_unexplored()));
}

TEST(MtspPlanner, IdleAgentWithAnEmptyRouteWaits) {
  // One unexplored node right next to agent 0; agent 1 far away gains nothing from it.
  const map::GridMap m = map::GridMap::from_ascii(std::string(20, '.') + "\n");
  const seg::RegionGraph g = testutil::graph_from_labels(m, labels_by_column(m, {10}));
  const sim::Lidar lidar(0);
  sim::World world(m, lidar, Cell{0, 0}, 2);
  world.mutable_agent(0).position = g.nodes[0].centre;  // visits node 0
  world.mutable_agent(1).position = Cell{0, 0};
  PlannerConfig c;
  c.explored_rule = ExploredRule::kCentreVisited;
  MtspPlanner planner(c);
  planner.reset(problem_for(m, &g, Cell{0, 0}, 2));
  const std::vector<int> idle = {0, 1};
  const PlanResult r = planner.plan(world, idle);
  ASSERT_EQ(r.assignments.size(), 1u);
  EXPECT_EQ(r.assignments[0].agent, 0);
  EXPECT_EQ(r.assignments[0].target, g.nodes[1].centre);
}

TEST(NearestPlanner, MatchesTheSimulatorsBuiltInController) {
  const map::GridMap m = testutil::random_connected_map(25, 18, 0.25, 4);
  const Cell start = testutil::random_free_cell(m, 4);
  sim::SimConfig sc;
  sc.sensor_range_cells = 4;
  sim::NearestUndetectedController reference;
  const sim::EpisodeResult a = sim::run_episode(m, start, 3, reference, sc);
  const sim::EpisodeResult b =
      testutil::run_trial("nearest", PlannerConfig{}, m, nullptr, start, 3, 0, sc);
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (std::size_t k = 0; k < a.trace.size(); ++k)
    EXPECT_EQ(a.trace[k].cell, b.trace[k].cell);
  EXPECT_EQ(a.makespan, b.makespan);
}

}  // namespace
}  // namespace magex::plan
