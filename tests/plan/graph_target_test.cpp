// SPDX-License-Identifier: MIT
// The frontier target semantics of the graph planners (GraphTarget::kFrontier) and their
// re-decide rules, on hand-drawn corridors and seeded maps.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "magex/core/error.hpp"
#include "magex/map/distance_field.hpp"
#include "magex/map/floorplan.hpp"
#include "magex/plan/graph_frontier_planner.hpp"
#include "magex/plan/hungarian_planner.hpp"
#include "magex/plan/node_tracker.hpp"
#include "magex/sim/lidar.hpp"
#include "magex/sim/simulation.hpp"
#include "magex/sim/world.hpp"
#include "plan_test_util.hpp"

namespace magex::plan {
namespace {

// A 1 x 41 corridor cut at x = 13 and x = 28: node 0 = [0, 12] (centre 6), node 1 = [13, 27]
// (centre 20), node 2 = [28, 40] (centre 34).
struct Corridor {
  map::GridMap map = map::GridMap::from_ascii(std::string(41, '.') + "\n");
  seg::RegionGraph graph;
  Corridor() {
    std::vector<int> labels(map.size(), -1);
    for (std::size_t i = 0; i < map.size(); ++i) {
      const int x = map.cell(i).x;
      labels[i] = x < 13 ? 0 : (x < 28 ? 1 : 2);
    }
    graph = testutil::graph_from_labels(map, labels);
  }
};

Problem problem_for(const Corridor& c, Cell start, int agents) {
  Problem p;
  p.map = &c.map;
  p.graph = &c.graph;
  p.start = start;
  p.num_agents = agents;
  return p;
}

PlannerConfig frontier_config(GraphRedecide redecide = GraphRedecide::kSeen) {
  PlannerConfig c;
  c.graph_target = GraphTarget::kFrontier;
  c.graph_redecide = redecide;
  return c;
}

TEST(GraphTarget, ParsesAndNamesItsValues) {
  EXPECT_EQ(parse_graph_target("centre"), GraphTarget::kCentre);
  EXPECT_EQ(parse_graph_target("frontier"), GraphTarget::kFrontier);
  EXPECT_EQ(to_string(GraphTarget::kFrontier), "frontier");
  EXPECT_EQ(parse_graph_redecide("seen"), GraphRedecide::kSeen);
  EXPECT_EQ(parse_graph_redecide("explored"), GraphRedecide::kExplored);
  EXPECT_EQ(to_string(GraphRedecide::kExplored), "explored");
  try {
    parse_graph_target("door");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "option 'graph_target' = 'door': expected 'centre', 'frontier' or 'view'");
  }
  EXPECT_THROW(parse_graph_redecide("never"), ConfigError);
  EXPECT_EQ(PlannerConfig{}.graph_target, GraphTarget::kCentre);  // the paper's, by default
}

TEST(GraphTarget, GraphFrontierHeadsForTheNearestUndetectedCellOfTheNearestNode) {
  // Start at 17 with range 3: 14..20 are seen. Nearest undetected cells: node 0 -> 12 (5),
  // node 1 -> 13 and 21 (4 each; the tie goes to the first in row-major order, 13), node 2 -> 28
  // (11). Centre targets: centres 6 (11), 20 (3), 34 (17), so node 1's centre.
  const Corridor c;
  const sim::Lidar lidar(3);
  sim::World world(c.map, lidar, Cell{17, 0}, 1);
  world.sense_from(Cell{17, 0});
  const std::vector<int> idle = {0};
  GraphFrontierPlanner frontier(frontier_config());
  frontier.reset(problem_for(c, Cell{17, 0}, 1));
  PlanResult r = frontier.plan(world, idle);
  ASSERT_EQ(r.assignments.size(), 1u);
  EXPECT_EQ(r.assignments[0].target, (Cell{13, 0}));
  EXPECT_EQ(frontier.ranked_nodes(world, 0), (std::vector<int>{1, 0, 2}));

  GraphFrontierPlanner centre{PlannerConfig{}};
  centre.reset(problem_for(c, Cell{17, 0}, 1));
  r = centre.plan(world, idle);
  ASSERT_EQ(r.assignments.size(), 1u);
  EXPECT_EQ(r.assignments[0].target, (Cell{20, 0}));
}

TEST(GraphTarget, HungarianCostsAreDistancesToTheNearestUndetectedCells) {
  // Two agents at 17: node costs 5 (node 0), 4 (node 1), 11 (node 2) for both; the least total
  // takes nodes 1 and 0 (9 < 15 < 16): targets 13 and 12. Centre targets: costs 11, 3, 17, so
  // nodes 1 and 0 again (14 < 20 < 28) but their centres 20 and 6.
  const Corridor c;
  const sim::Lidar lidar(3);
  sim::World world(c.map, lidar, Cell{17, 0}, 2);
  world.sense_from(Cell{17, 0});
  const std::vector<int> idle = {0, 1};
  HungarianPlanner frontier(frontier_config());
  frontier.reset(problem_for(c, Cell{17, 0}, 2));
  PlanResult r = frontier.plan(world, idle);
  std::set<int> xs;
  for (const sim::Assignment& a : r.assignments)
    xs.insert(a.target.x);
  EXPECT_EQ(xs, (std::set<int>{12, 13}));

  HungarianPlanner centre{PlannerConfig{}};
  centre.reset(problem_for(c, Cell{17, 0}, 2));
  r = centre.plan(world, idle);
  xs.clear();
  for (const sim::Assignment& a : r.assignments)
    xs.insert(a.target.x);
  EXPECT_EQ(xs, (std::set<int>{6, 20}));
}

// A controller that checks every decision of a graph planner under frontier targets: each
// target is an undetected reachable cell of a node that is unexplored; with one agent and
// graph-frontier it is as near as the nearest undetected labelled cell; under kExplored an agent
// whose node still holds undetected cells and is unexplored stays on it.
class CheckingController final : public sim::Controller {
 public:
  CheckingController(GraphPlanner& planner, const map::GridMap& m, const seg::RegionGraph& g,
                     const PlannerConfig& config, bool nearest_check)
      : planner_(planner),
        inner_(planner),
        map_(m),
        graph_(g),
        config_(config),
        nearest_check_(nearest_check) {}
  void decide(const sim::World& world, std::span<const int> idle,
              std::vector<sim::Assignment>& out) override {
    const std::size_t before = out.size();
    inner_.decide(world, idle, out);
    const NodeTracker& tracker_ = planner_.tracker();  // as the planner saw this event
    const bool cleanup = planner_.targetable_nodes().empty();
    if (last_.size() != static_cast<std::size_t>(world.num_agents()))
      last_.assign(static_cast<std::size_t>(world.num_agents()), -1);
    for (std::size_t k = before; k < out.size(); ++k) {
      const sim::Assignment& a = out[k];
      const std::size_t index = map_.index(a.target);
      ASSERT_FALSE(world.is_detected(index)) << "target already seen";
      ASSERT_TRUE(world.is_reachable(index));
      const int node = graph_.labels[index];
      if (cleanup)
        continue;  // the simulator's rule, tested elsewhere
      ++checked_;
      ASSERT_GE(node, 0);
      EXPECT_FALSE(tracker_.is_explored(node));
      const int previous = last_[static_cast<std::size_t>(a.agent)];
      if (config_.graph_redecide == GraphRedecide::kExplored && previous >= 0 && previous != node &&
          !tracker_.is_explored(previous) && has_undetected(world, previous) &&
          std::find(idle.begin(), idle.end(), a.agent) != idle.end()) {
        ADD_FAILURE() << "agent " << a.agent << " left node " << previous << " for " << node;
      }
      last_[static_cast<std::size_t>(a.agent)] = node;
      if (nearest_check_) {
        const map::DistanceField field(map_, world.agent(a.agent).planning_cell());
        double nearest = map::kUnreachable;
        for (std::size_t i = 0; i < map_.size(); ++i) {
          const int s = graph_.labels[i];
          if (s >= 0 && !tracker_.is_explored(s) && world.is_reachable(i) && !world.is_detected(i))
            nearest = std::min(nearest, field.distance(i));
        }
        EXPECT_EQ(field.distance(index), nearest);
      }
    }
  }
  bool should_replan(const sim::World& world, int agent) override {
    return inner_.should_replan(world, agent);
  }
  int checked() const { return checked_; }

 private:
  bool has_undetected(const sim::World& world, int node) const {
    for (std::size_t i = 0; i < map_.size(); ++i) {
      if (graph_.labels[i] == node && world.is_reachable(i) && !world.is_detected(i))
        return true;
    }
    return false;
  }
  GraphPlanner& planner_;
  PlannerController inner_;
  const map::GridMap& map_;
  const seg::RegionGraph& graph_;
  PlannerConfig config_;
  bool nearest_check_;
  std::vector<int> last_;
  int checked_ = 0;
};

TEST(GraphTarget, EveryDecisionTargetsAnUndetectedCellOfAnUnexploredNode) {
  int checked = 0;
  for (std::uint64_t seed = 0; seed < 12; ++seed) {
    const map::GridMap m = testutil::random_connected_map(20, 14, 0.2, seed);
    const seg::RegionGraph g = testutil::tile_region_graph(m, 5);
    const Cell start = testutil::random_free_cell(m, seed);
    for (const GraphRedecide redecide : {GraphRedecide::kSeen, GraphRedecide::kExplored}) {
      for (const std::string name : {"graph-frontier", "hungarian", "mtsp"}) {
        for (int agents : {1, 3}) {
          SCOPED_TRACE(name + " " + to_string(redecide) + " " +
                       testutil::describe(seed, m, start, agents));
          const PlannerConfig config = frontier_config(redecide);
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
          // One agent, graph-frontier, seen: the nearest node's nearest cell is the nearest cell.
          const bool nearest =
              agents == 1 && name == "graph-frontier" && redecide == GraphRedecide::kSeen;
          CheckingController controller(*graph_planner, m, g, config, nearest);
          sim::SimConfig sc;
          sc.sensor_range_cells = 3;
          const sim::EpisodeResult r = sim::run_episode(m, start, agents, controller, sc);
          EXPECT_EQ(r.status, sim::EpisodeStatus::kCovered);
          checked += controller.checked();
        }
      }
    }
  }
  EXPECT_GT(checked, 500);
}

TEST(GraphTarget, FrontierTargetsWalkLessThanCentresOnFloorPlans) {
  // Not a law, but the reason for the semantics: looking into regions instead of walking to
  // their centres. Over these seeded floor plans the total must come out lower.
  double centre = 0.0;
  double frontier = 0.0;
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    map::FloorplanConfig fc;
    fc.width_cells = 60;
    fc.height_cells = 50;
    const map::GridMap m = map::generate_floorplan(fc, seed);
    const seg::RegionGraph g = testutil::tile_region_graph(m, 10);
    const Cell start = testutil::random_free_cell(m, seed + 7);
    for (int agents : {1, 4}) {
      centre += testutil::run_trial("hungarian", PlannerConfig{}, m, &g, start, agents, seed)
                    .mean_distance;
      frontier += testutil::run_trial("hungarian", frontier_config(), m, &g, start, agents, seed)
                      .mean_distance;
    }
  }
  EXPECT_LT(frontier, centre);
}

TEST(GraphTarget, WarmStartedMtspWalksLessUnderFrontierTargets) {
  // Re-solved from scratch at every seen cell, balanced min-max routes swap parts of the
  // building between agents and send them back and forth (docs/planners.md, mtsp); started from
  // the previous routes they keep a partition. Over these seeded floor plans the team total
  // must come out lower (off, the option changes nothing and the totals are equal).
  PlannerConfig cold = frontier_config();
  cold.explored_rule = ExploredRule::kCellsDetected;
  cold.mtsp_iterations = 200;
  PlannerConfig warm = cold;
  warm.mtsp_warm_start = true;
  double cold_total = 0.0;
  double warm_total = 0.0;
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    map::FloorplanConfig fc;
    fc.width_cells = 60;
    fc.height_cells = 50;
    const map::GridMap m = map::generate_floorplan(fc, seed);
    const seg::RegionGraph g = testutil::tile_region_graph(m, 10);
    const Cell start = testutil::random_free_cell(m, seed + 7);
    for (int agents : {2, 3}) {
      const sim::EpisodeResult c = testutil::run_trial("mtsp", cold, m, &g, start, agents, seed);
      const sim::EpisodeResult w = testutil::run_trial("mtsp", warm, m, &g, start, agents, seed);
      EXPECT_DOUBLE_EQ(w.coverage, c.coverage);
      cold_total += c.mean_distance;
      warm_total += w.mean_distance;
    }
  }
  EXPECT_LT(warm_total, 0.95 * cold_total);
}

TEST(GraphTarget, ClonesContinueLikeTheOriginal) {
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    const map::GridMap m = testutil::random_connected_map(22, 16, 0.15, seed + 40);
    const seg::RegionGraph g = testutil::tile_region_graph(m, 5);
    const Cell start = testutil::random_free_cell(m, seed);
    for (const GraphRedecide redecide : {GraphRedecide::kSeen, GraphRedecide::kExplored}) {
      const PlannerConfig config = frontier_config(redecide);
      std::unique_ptr<Planner> p = PlannerRegistry::instance().create("hungarian", config);
      Problem problem;
      problem.map = &m;
      problem.graph = &g;
      problem.start = start;
      problem.num_agents = 3;
      p->reset(problem);
      sim::SimConfig sc;
      sc.sensor_range_cells = 3;
      sim::Simulation s(m, start, 3, sc);
      PlannerController controller(*p);
      std::vector<sim::Assignment> out;
      for (int k = 0; k < 5 && !s.done(); ++k) {
        out.clear();
        controller.decide(s.world(), s.idle_agents(), out);
        s.step(out, &controller);
      }
      ASSERT_FALSE(s.done());
      sim::Simulation copy = s;
      std::unique_ptr<Planner> q = p->clone();
      PlannerController copy_controller(*q);
      const auto finish = [&](sim::Simulation& sim, PlannerController& c) {
        while (!sim.done()) {
          out.clear();
          c.decide(sim.world(), sim.idle_agents(), out);
          sim.step(out, &c);
        }
        return sim.take_result();
      };
      const sim::EpisodeResult a = finish(s, controller);
      const sim::EpisodeResult b = finish(copy, copy_controller);
      EXPECT_EQ(a.agent_distance, b.agent_distance);
      EXPECT_EQ(a.decisions, b.decisions);
    }
  }
}

}  // namespace
}  // namespace magex::plan
