// SPDX-License-Identifier: MIT
// The rollout planner (Bertsekas, Tsitsiklis and Wu 1997): a hand-computed corridor where the
// base's greedy choice is worse, the never-worse property of the fortified rollout, and the
// candidates' values against independent full episodes.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "magex/core/error.hpp"
#include "magex/map/floorplan.hpp"
#include "magex/plan/graph_frontier_planner.hpp"
#include "magex/plan/rollout_planner.hpp"
#include "magex/sim/simulation.hpp"
#include "plan_test_util.hpp"

namespace magex::plan {
namespace {

// A 1 x 31 corridor in six nodes: A = [0, 5] (centre 2: the mean 2.5 ties 2 and 3, the first
// wins), B = [6, 10] (8), C = [11, 15] (13), D = [16, 20] (18), E = [21, 25] (23), F = [26, 30]
// (28). One agent starts at 8 with a lidar of range 2.
struct Corridor {
  map::GridMap map = map::GridMap::from_ascii(std::string(31, '.') + "\n");
  seg::RegionGraph graph;
  Corridor() {
    std::vector<int> labels(map.size(), -1);
    for (std::size_t i = 0; i < map.size(); ++i)
      labels[i] = map.cell(i).x <= 5 ? 0 : (map.cell(i).x - 1) / 5;
    graph = testutil::graph_from_labels(map, labels);
  }
};

Problem problem_for(const map::GridMap& m, const seg::RegionGraph& g, Cell start, int agents,
                    const sim::SimConfig& sc, std::uint64_t seed = 1) {
  Problem p;
  p.map = &m;
  p.graph = &g;
  p.start = start;
  p.num_agents = agents;
  p.seed = seed;
  p.sim = sc;
  return p;
}

sim::EpisodeResult finish(sim::Simulation& s, Planner& planner) {
  PlannerController controller(planner);
  std::vector<sim::Assignment> out;
  while (!s.done()) {
    out.clear();
    controller.decide(s.world(), s.idle_agents(), out);
    s.step(out, &controller);
  }
  return s.take_result();
}

TEST(Rollout, CorridorTakesTheFarSideFirstWhereGreedyDoesNot) {
  // By hand. The start (8) sees 6..10, so B counts explored. Greedy graph-frontier takes the
  // nearest unexplored centre: C at 13 (5 cells) before A at 2 (6). It then walks on to D, E, F
  // (each explored on arrival at its centre: from 18 it sees 16..20, and so on), reaching 28
  // after 20 cells, where 26..30 are seen; then back to A's centre 2 (26 cells), where 0 is
  // seen and the episode ends: 46. Left first instead: to 2 (6 cells; 0..4 seen there, 5 from
  // 3), then the base walks right to 28 (26 cells): 32, which is optimal (some cell <= 2 and
  // some cell >= 28 must be entered: min(6 + 26, 20 + 26)). With one candidate beyond the
  // base's, the rollout's first event tries C (the base's) and A (the next best): 46 against 32.
  const Corridor c;
  ASSERT_EQ(c.graph.nodes[0].centre, (Cell{2, 0}));
  ASSERT_EQ(c.graph.nodes[2].centre, (Cell{13, 0}));
  sim::SimConfig sc;
  sc.sensor_range_cells = 2;
  const Cell start{8, 0};
  PlannerConfig config;
  config.rollout_base = "graph-frontier";
  config.rollout_candidates = 1;

  const sim::EpisodeResult base =
      testutil::run_trial("graph-frontier", config, c.map, &c.graph, start, 1, 1, sc);
  EXPECT_DOUBLE_EQ(base.mean_distance, 46.0);

  sim::Simulation s(c.map, start, 1, sc);
  GraphFrontierPlanner greedy(config);
  greedy.reset(problem_for(c.map, c.graph, start, 1, sc));
  const std::vector<CandidateValue> values =
      evaluate_candidates(s, greedy, RolloutOptions{1, false, 0.0});
  ASSERT_EQ(values.size(), 2u);
  EXPECT_EQ(values[0].agent, -1);
  EXPECT_EQ(values[0].assignments[0].target, (Cell{13, 0}));
  EXPECT_DOUBLE_EQ(values[0].cost, 46.0);
  EXPECT_EQ(values[1].agent, 0);
  EXPECT_EQ(values[1].node, 0);
  EXPECT_EQ(values[1].assignments[0].target, (Cell{2, 0}));
  EXPECT_DOUBLE_EQ(values[1].cost, 32.0);
  EXPECT_DOUBLE_EQ(values[1].remaining, 32.0);  // nothing walked yet

  const sim::EpisodeResult rollout =
      testutil::run_trial("rollout", config, c.map, &c.graph, start, 1, 1, sc);
  EXPECT_DOUBLE_EQ(rollout.mean_distance, 32.0);
  ASSERT_FALSE(rollout.decision_log.empty());
  EXPECT_EQ(rollout.decision_log.front().target, (Cell{2, 0}));
}

TEST(Rollout, NeverWorseThanItsBase) {
  int better = 0;
  int trials = 0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const map::GridMap m = testutil::random_connected_map(16, 11, 0.2, seed + 300);
    const seg::RegionGraph g = testutil::tile_region_graph(m, 4);
    const Cell start = testutil::random_free_cell(m, seed);
    sim::SimConfig sc;
    sc.sensor_range_cells = 2 + static_cast<int>(seed % 3);
    const int agents = 1 + static_cast<int>(seed % 4);
    for (const std::string base : {"graph-frontier", "hungarian", "mtsp"}) {
      for (const GraphTarget target : {GraphTarget::kCentre, GraphTarget::kFrontier}) {
        if (base == "mtsp" && seed % 2 == 1)
          continue;  // the slowest base, on half the maps
        PlannerConfig config;
        config.graph_target = target;
        config.rollout_base = base;
        config.mtsp_iterations = 200;
        config.rollout_stop = seed % 3 == 0;
        SCOPED_TRACE(base + " " + to_string(target) + " " +
                     testutil::describe(seed, m, start, agents));
        const sim::EpisodeResult b =
            testutil::run_trial(base, config, m, &g, start, agents, seed, sc);
        const sim::EpisodeResult r =
            testutil::run_trial("rollout", config, m, &g, start, agents, seed, sc);
        EXPECT_EQ(r.status, sim::EpisodeStatus::kCovered);
        EXPECT_LE(r.mean_distance, b.mean_distance);
        better += r.mean_distance < b.mean_distance ? 1 : 0;
        ++trials;
      }
    }
  }
  EXPECT_GT(better, trials / 4);  // and it does improve, often
}

TEST(Rollout, NeverWorseOnGeneratedFloorPlansWithAMakespanWeight) {
  for (std::uint64_t seed = 0; seed < 2; ++seed) {
    map::FloorplanConfig fc;
    fc.width_cells = 40;
    fc.height_cells = 40;
    const map::GridMap m = map::generate_floorplan(fc, seed);
    const seg::RegionGraph g = testutil::tile_region_graph(m, 8);
    const Cell start = testutil::random_free_cell(m, seed + 5);
    sim::SimConfig sc;
    sc.sensor_range_cells = 6;
    for (int agents : {1, 3}) {
      PlannerConfig config;
      config.graph_target = GraphTarget::kFrontier;
      config.rollout_makespan_weight = 0.5;
      const sim::EpisodeResult b =
          testutil::run_trial("hungarian", config, m, &g, start, agents, seed, sc);
      const sim::EpisodeResult r =
          testutil::run_trial("rollout", config, m, &g, start, agents, seed, sc);
      EXPECT_LE(r.mean_distance + 0.5 * r.makespan, b.mean_distance + 0.5 * b.makespan)
          << testutil::describe(seed, m, start, agents);
    }
  }
}

TEST(Rollout, CandidateValuesEqualIndependentFullEpisodes) {
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    const map::GridMap m = testutil::random_connected_map(18, 12, 0.15, seed + 500);
    const seg::RegionGraph g = testutil::tile_region_graph(m, 4);
    const Cell start = testutil::random_free_cell(m, seed);
    sim::SimConfig sc;
    sc.sensor_range_cells = 3;
    const int agents = 2;
    PlannerConfig config;
    config.graph_target = seed % 2 == 0 ? GraphTarget::kFrontier : GraphTarget::kCentre;
    const RolloutOptions options{2, true, 0.0};
    const int events = static_cast<int>(seed % 3) * 2;  // evaluate at event 0, 2 or 4
    // Run the base for `events` events, then evaluate.
    const auto advance = [&](sim::Simulation& s, Planner& p, int n) {
      PlannerController controller(p);
      std::vector<sim::Assignment> out;
      for (int k = 0; k < n && !s.done(); ++k) {
        out.clear();
        controller.decide(s.world(), s.idle_agents(), out);
        s.step(out, &controller);
      }
    };
    sim::Simulation s(m, start, agents, sc);
    std::unique_ptr<Planner> base = PlannerRegistry::instance().create("hungarian", config);
    base->reset(problem_for(m, g, start, agents, sc, seed));
    advance(s, *base, events);
    ASSERT_FALSE(s.done());
    const std::vector<CandidateValue> values =
        evaluate_candidates(s, dynamic_cast<const GraphPlanner&>(*base), options);
    ASSERT_GE(values.size(), 2u);
    for (const CandidateValue& v : values) {
      SCOPED_TRACE("agent " + std::to_string(v.agent) + " node " + std::to_string(v.node));
      // The same episode from scratch: a fresh simulation and base, the same events, then this
      // candidate's choice forced on the base, then the base to the end.
      sim::Simulation fresh(m, start, agents, sc);
      std::unique_ptr<Planner> p = PlannerRegistry::instance().create("hungarian", config);
      p->reset(problem_for(m, g, start, agents, sc, seed));
      advance(fresh, *p, events);
      auto& graph_planner = dynamic_cast<GraphPlanner&>(*p);
      PlannerController controller(*p);
      const PlanResult first =
          v.agent < 0
              ? graph_planner.plan(fresh.world(), fresh.idle_agents())
              : graph_planner.plan_with(fresh.world(), fresh.idle_agents(), v.agent, v.node);
      ASSERT_EQ(first.assignments.size(), v.assignments.size());
      fresh.step(first.assignments, &controller);
      const sim::EpisodeResult r = finish(fresh, *p);
      EXPECT_EQ(r.mean_distance, v.mean_distance);
      EXPECT_EQ(r.makespan, v.makespan);
      EXPECT_EQ(r.mean_distance, v.cost);
    }
  }
}

TEST(Rollout, RefusesABaseThatIsNotAGraphPlanner) {
  PlannerConfig config;
  config.rollout_base = "frontier";
  const Corridor c;
  std::unique_ptr<Planner> p = PlannerRegistry::instance().create("rollout", config);
  try {
    p->reset(problem_for(c.map, c.graph, Cell{8, 0}, 1, sim::SimConfig{}));
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "option 'rollout_base' = 'frontier': must be a graph planner (graph-frontier, "
              "hungarian or mtsp)");
  }
  config.rollout_base = "rollout";
  EXPECT_THROW(config.validate(), ConfigError);
  config.rollout_base = "hungarian";
  config.rollout_candidates = -1;
  EXPECT_THROW(config.validate(), ConfigError);
}

}  // namespace
}  // namespace magex::plan
