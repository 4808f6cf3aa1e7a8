// SPDX-License-Identifier: MIT
// The product model: `magdqn` without --model loads models/magdqn.json, and its decisions on a
// generated floor plan are those of an independent computation of its Q-values; `magex
// extend-model` writes the K = 1 half as the K = 2 network the fine-tuning recipe starts from.
#include "magex/learn/product_model.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <queue>
#include <set>
#include <string>
#include <vector>

#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "magex/exp/trial.hpp"
#include "magex/learn/model_file.hpp"
#include "magex/plan/node_tracker.hpp"
#include "magex/sim/simulation.hpp"
#include "test_support.hpp"

namespace magex {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const fs::path kSource(MAGEX_SOURCE_DIR);

using testing::distances_from;

// Q(s_i, v) of a one-unit K = 1 network with the paper+territory features and the distance
// prior, written out: -10 x4 + w relu(theta . x + b) + c, x = (one-hot, x4, x5), x4 and x5 this
// agent's and the nearest other agent's path distance in 10 mean edge lengths, capped at 5.
double sparse_q(const std::vector<double>& p, int one_hot, double mine, double theirs,
                double unit) {
  const auto scaled = [&](double d) {
    return std::isfinite(d) ? std::min(d / (10 * unit), 5.0) : 5.0;
  };
  const double x4 = scaled(mine);
  const double x5 = scaled(theirs);
  const double pre = p[static_cast<std::size_t>(one_hot)] + p[4] * x4 + p[5] * x5 + p[6];
  return -10.0 * x4 + p[7] * std::max(pre, 0.0) + p[8];
}

// Shows every step to a tracker of this test's before the planner sees it.
class Watch final : public sim::Controller {
 public:
  Watch(plan::NodeTracker& tracker, sim::Controller& planner)
      : tracker_(&tracker), planner_(&planner) {}
  void decide(const sim::World& world, std::span<const int> idle,
              std::vector<sim::Assignment>& out) override {
    tracker_->update(world);
    planner_->decide(world, idle, out);
  }
  bool should_replan(const sim::World& world, int agent) override {
    tracker_->update(world);
    return planner_->should_replan(world, agent);
  }

 private:
  plan::NodeTracker* tracker_;
  sim::Controller* planner_;
};

struct Floorplan {
  exp::PreparedMap prepared;
  Floorplan() {
    exp::MapSource m;
    m.floorplan_seed = 11;
    m.floorplan.width_cells = 80;
    m.floorplan.height_cells = 60;
    prepared = exp::prepare(m, exp::SegmentationSettings{}, 10);
  }
};

TEST(ProductModel, IsFoundInTheSourceTreeAndAMissingOneIsOneClearError) {
  const fs::path found = learn::product_model_path();
  EXPECT_EQ(fs::canonical(found), fs::canonical(kSource / "models" / "magdqn.json"));
  const std::vector<fs::path> nowhere = {"/nonexistent/a/magdqn.json",
                                         "/nonexistent/b/magdqn.json"};
  EXPECT_THAT([&] { learn::find_product_model(nowhere); },
              ::testing::ThrowsMessage<ConfigError>(
                  HasSubstr("the product model magdqn.json was not found (looked in: "
                            "/nonexistent/a/magdqn.json, /nonexistent/b/magdqn.json)")));
}

// `magex eval --planners magdqn` without --model is the same sweep as with the product model.
TEST(ProductModel, EvalWithoutAModelUsesTheProductModel) {
  const auto dir = testing::make_temp_dir("product");
  const std::string sweep =
      "eval --map-size 60x50 --map-seed 3 --planners magdqn --agents 1-3 --trials 2 -q "
      "--no-wall-time --out ";
  const auto plain = testing::run_cli(sweep + (dir / "default").string());
  ASSERT_EQ(plain.code, 0) << plain.output;
  const auto named = testing::run_cli(sweep + (dir / "named").string() + " --model " +
                                      (kSource / "models" / "magdqn.json").string());
  ASSERT_EQ(named.code, 0) << named.output;
  EXPECT_EQ(read_file(dir / "default" / "trials.csv"), read_file(dir / "named" / "trials.csv"));
}

// The product model on a generated 80 x 60 floor plan, three agents from one start: a sparse
// team (3 agents < 0.12 x the nodes), so the K = 1 half decides under the team rule. At the first
// event every agent stands at the start: the rows of the assignment are equal, and the three
// targets must be the centres of the three unexplored nodes of largest Q, computed here from the
// file's nine weights and an independent Dijkstra. At the next event each agent is in its own
// place: the team's new node per agent must be the assignment of largest summed Q, found here by
// trying every one.
TEST(ProductModel, DecidesAsItsQValuesComputedIndependently) {
  const Floorplan f;
  const map::GridMap& m = f.prepared.map;
  const seg::RegionGraph& g = f.prepared.graph;
  const int n = g.num_nodes();
  const int agents = 3;
  ASSERT_LT(agents, 0.12 * n) << "the sparse half must decide";
  const nlohmann::json model = nlohmann::json::parse(read_file(kSource / "models" / "magdqn.json"));
  ASSERT_EQ(model.at("format"), "magex-chebgcn-switch");
  const nlohmann::json& sparse = model.at("sparse");
  ASSERT_EQ(sparse.at("chebyshev_order"), 1);
  ASSERT_EQ(sparse.at("layer_widths"), nlohmann::json::array({1}));
  ASSERT_EQ(sparse.at("decision"), "team");
  const std::vector<double> p = sparse.at("parameters").get<std::vector<double>>();
  ASSERT_EQ(p.size(), 9u);
  double edges = 0.0;
  for (const seg::RegionEdge& e : g.edges)
    edges += e.distance;
  const double unit = std::max(g.edges.empty() ? 1.0 : edges / g.edges.size(), 1.0);

  const Cell start = g.nodes[0].centre;  // a free cell of a segment
  plan::PlannerConfig config;            // no --model: the product model
  const std::unique_ptr<plan::Planner> planner = exp::planner_registry().create("magdqn", config);
  plan::Problem problem;
  problem.map = &m;
  problem.graph = &g;
  problem.start = start;
  problem.num_agents = agents;
  planner->reset(problem);
  plan::PlannerController controller(*planner);
  sim::SimConfig sim_config;
  sim::Simulation sim(m, start, agents, sim_config);
  plan::NodeTracker tracker;  // which nodes count explored, as every graph planner reads it
  tracker.reset(m, g, plan::ExploredRule::kSegmentDetected, 1.0);
  Watch watch(tracker, controller);

  // Event 1.
  tracker.update(sim.world());
  const std::vector<double> from_start = distances_from(m, start);
  const int here = g.label(start);
  std::vector<std::pair<double, int>> ranked;
  for (int v = 0; v < n; ++v) {
    if (tracker.is_explored(v))
      continue;
    const double d = from_start[m.index(g.nodes[static_cast<std::size_t>(v)].centre)];
    const int one_hot = v == here ? 3 : 0;  // the others stand in `here` too: own node wins
    ranked.push_back({sparse_q(p, one_hot, d, d, unit), v});
  }
  ASSERT_GE(ranked.size(), 4u);
  std::sort(ranked.rbegin(), ranked.rend());
  ASSERT_GT(ranked[2].first - ranked[3].first, 1e-4) << "no near tie for the third place";
  std::set<Cell> expected;
  for (int k = 0; k < agents; ++k)
    expected.insert(
        g.nodes[static_cast<std::size_t>(ranked[static_cast<std::size_t>(k)].second)].centre);
  std::vector<sim::Assignment> out;
  watch.decide(sim.world(), sim.idle_agents(), out);
  std::set<Cell> got;
  for (const sim::Assignment& a : out)
    got.insert(a.target);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(got, expected);
  std::vector<int> target(agents, -1);
  for (const sim::Assignment& a : out)
    target[static_cast<std::size_t>(a.agent)] = tracker.node_at_centre(a.target);

  // Event 2: the simulator runs to the next decision (the planner sees every step).
  sim.step(out, &watch);
  ASSERT_FALSE(sim.done());
  const sim::World& w = sim.world();
  tracker.update(w);
  std::vector<std::vector<double>> dist;
  for (int i = 0; i < agents; ++i)
    dist.push_back(distances_from(m, w.agent(i).planning_cell()));
  std::vector<int> nodes;
  for (int v = 0; v < n; ++v) {
    if (!tracker.is_explored(v))
      nodes.push_back(v);
  }
  ASSERT_GE(nodes.size(), 3u);
  const auto q = [&](int i, int v) {
    const std::size_t c = m.index(g.nodes[static_cast<std::size_t>(v)].centre);
    double theirs = std::numeric_limits<double>::infinity();
    bool other_here = false;
    for (int j = 0; j < agents; ++j) {
      if (j == i)
        continue;
      theirs = std::min(theirs, dist[static_cast<std::size_t>(j)][c]);
      other_here = other_here || g.label(w.agent(j).position) == v;
    }
    const int one_hot = g.label(w.agent(i).position) == v ? 3 : other_here ? 2 : 0;
    return sparse_q(p, one_hot, dist[static_cast<std::size_t>(i)][c], theirs, unit);
  };
  // Every assignment of distinct nodes, by its summed Q. Agents that stand in one cell have
  // equal rows, so swapping their nodes ties: any of the best assignments is right.
  double best = -std::numeric_limits<double>::infinity();
  std::vector<std::pair<double, std::vector<int>>> sums;
  for (int a : nodes) {
    for (int b : nodes) {
      for (int c : nodes) {
        if (a == b || a == c || b == c)
          continue;
        sums.push_back({q(0, a) + q(1, b) + q(2, c), {a, b, c}});
        best = std::max(best, sums.back().first);
      }
    }
  }
  double runner_up = -std::numeric_limits<double>::infinity();
  for (const auto& [sum, which] : sums) {
    if (sum < best - 1e-9)
      runner_up = std::max(runner_up, sum);
  }
  ASSERT_GT(best - runner_up, 1e-4) << "no near tie below the best assignments";
  out.clear();
  watch.decide(w, sim.idle_agents(), out);
  for (const sim::Assignment& a : out)
    target[static_cast<std::size_t>(a.agent)] = tracker.node_at_centre(a.target);
  // A new node, or the node it keeps heading for: the team's nodes after the event.
  const double chosen = q(0, target[0]) + q(1, target[1]) + q(2, target[2]);
  EXPECT_NEAR(chosen, best, 1e-5) << target[0] << " " << target[1] << " " << target[2];
  EXPECT_EQ(std::set<int>(target.begin(), target.end()).size(), 3u);
}

// The fine-tuning recipe's K = 2 start: the K = 1 half written at K = 2 by `magex extend-model`
// holds the reference network of tests/data/extend_model (the shipped crowded half's start), whose
// JSON was written with a space after ',' and ':'.
TEST(ExtendModel, WritesTheFileTheFineTuningRecipeStartsFrom) {
  const fs::path data = kSource / "tests" / "data" / "extend_model";
  const auto dir = testing::make_temp_dir("extend");
  const auto o = testing::run_cli("extend-model --model " + (data / "k1.json").string() +
                                  " --chebyshev-order 2 --out " + (dir / "k2.json").string());
  ASSERT_EQ(o.code, 0) << o.output;
  std::string script = read_file(data / "k2_from_script.json");
  for (const std::string sep : {", ", ": "}) {
    for (std::size_t at; (at = script.find(sep)) != std::string::npos;)
      script.erase(at + 1, 1);
  }
  EXPECT_EQ(read_file(dir / "k2.json"), script + "\n");
  const learn::ChebGcn k2 = learn::load_model(dir / "k2.json");
  EXPECT_EQ(k2.config().chebyshev_order, 2);
  const auto bad = testing::run_cli("extend-model --model " + (data / "k1.json").string() +
                                    " --chebyshev-order 0 --out " + (dir / "k0.json").string());
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_THAT(bad.output,
              HasSubstr("error: option '--chebyshev-order' = 0: must be >= the model's K = 1"));
  EXPECT_FALSE(fs::exists(dir / "k0.json"));
}

}  // namespace
}  // namespace magex
