// SPDX-License-Identifier: MIT
// Plan module: one planner decision for each planner at 10 agents, warm (the map's context keeps
// the fields earlier decisions computed) and cold (a new context), on lab_f_scan (143 x 120 cells)
// and office_g (303 x 364), both cropped and min-pooled by 6 (generated floor plans of those
// sizes without the shared dataset); the Hungarian solver on 10 x 60 matrices; and the makespan
// lower bound on lab_f_scan. MAG-DQN decides with the committed model and with the hand-set
// frontier probe (tests/data/models/), so the frontier features' distance fields are measured too.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "magex/core/rng.hpp"
#include "magex/exp/trial.hpp"
#include "magex/map/floorplan.hpp"
#include "magex/map/map_io.hpp"
#include "magex/map/map_ops.hpp"
#include "magex/plan/hungarian.hpp"
#include "magex/plan/lower_bound.hpp"
#include "magex/plan/planner.hpp"
#include "magex/seg/region_graph_builder.hpp"
#include "magex/seg/segmenter.hpp"
#include "magex/sim/episode.hpp"
#include "magex/sim/lidar.hpp"
#include "magex/sim/map_context.hpp"
#include "magex/sim/simulation.hpp"
#include "magex/sim/world.hpp"

namespace {

namespace fs = std::filesystem;
using namespace magex;  // NOLINT(google-build-using-namespace): a benchmark translation unit

constexpr int kAgents = 10;
constexpr int kRangeCells = 10;

// The working map, its region graph (the "art" segmenter, Algorithm 1) and a fixed situation:
// agents spread over seeded free cells, each having sensed there, all idle.
struct Fixture {
  std::string map_name;
  map::GridMap map;
  seg::RegionGraph graph;
  Cell start;
  std::vector<Cell> positions;

  // which = 0: lab_f_scan/6 (or a generated floor plan of its size without the dataset);
  // which = 1: office_g/6 (both cropped).
  explicit Fixture(int which) {
    const fs::path png =
        fs::path(MAGEX_SHARED_DIR) / "maps" / (which == 0 ? "lab_f_scan.png" : "office_g.png");
    std::error_code ec;
    if (fs::is_regular_file(png, ec)) {
      map::MapPrepareConfig prep;
      prep.downsample = 6;
      prep.crop = true;
      map = map::prepare_map(map::read_map(png), prep, png.string());
      map_name = which == 0 ? "lab_f_scan/6" : "office_g/6";
    } else {
      map::FloorplanConfig fc;
      fc.width_cells = which == 0 ? 145 : 300;
      fc.height_cells = which == 0 ? 120 : 360;
      map = map::generate_floorplan(fc, 1);
      map_name =
          "floorplan" + std::to_string(fc.width_cells) + "x" + std::to_string(fc.height_cells);
    }
    const auto segmenter = seg::make_segmenter("art", seg::SegmenterConfig{});
    graph = seg::build_region_graph(map, segmenter->segment(map));
    const std::vector<Cell> free = map.free_cells();
    Rng rng(7);
    start = free[rng.uniform_index(free.size())];
    for (int i = 0; i < kAgents; ++i)
      positions.push_back(free[rng.uniform_index(free.size())]);
  }

  std::unique_ptr<sim::World> make_world(std::shared_ptr<const sim::MapContext> context) const {
    auto world = std::make_unique<sim::World>(std::move(context), start, kAgents);
    world->sense_from(start);
    for (int i = 0; i < kAgents; ++i) {
      world->mutable_agent(i).position = positions[static_cast<std::size_t>(i)];
      world->sense_from(positions[static_cast<std::size_t>(i)]);
    }
    return world;
  }
};

const Fixture& fixture(int which = 0) {
  static const Fixture lab_f(0);
  if (which == 0)
    return lab_f;
  static const Fixture office_g(1);
  return office_g;
}

// One decision for 10 idle agents from a fresh World, as at a decision event; building the World
// and resetting the planner are not timed. Warm: the World shares the map's context, whose
// distance store keeps the fields earlier decisions computed (region centres, the agents' cells),
// as in a sweep or a training run on the map. Cold: every decision starts from a new context, so
// it computes every field it reads (a first decision on a new map; the context's own build is not
// timed: BM_MapContext in sim_bench).
void BM_PlanDecision(benchmark::State& state, const std::string& name,
                     const plan::PlannerConfig& config, int which, bool cold) {
  const Fixture& f = fixture(which);
  const auto warm_context = std::make_shared<const sim::MapContext>(f.map, kRangeCells);
  std::vector<int> idle;
  for (int i = 0; i < kAgents; ++i)
    idle.push_back(i);
  plan::Problem problem;
  problem.map = &f.map;
  problem.graph = &f.graph;
  problem.start = f.start;
  problem.num_agents = kAgents;
  problem.seed = 3;
  if (!cold) {
    // One untimed decision first: the fields it computes are what "warm" means (without it, a
    // map whose decisions are slow runs few iterations and the first, cold, one dominates).
    auto world = f.make_world(warm_context);
    auto planner = plan::PlannerRegistry::instance().create(name, config);
    planner->reset(problem);
    benchmark::DoNotOptimize(planner->plan(*world, idle).assignments.data());
  }
  for (auto _ : state) {
    state.PauseTiming();
    auto world = f.make_world(cold ? std::make_shared<const sim::MapContext>(f.map, kRangeCells)
                                   : warm_context);
    auto planner = plan::PlannerRegistry::instance().create(name, config);
    planner->reset(problem);
    state.ResumeTiming();
    plan::PlanResult result = planner->plan(*world, idle);
    benchmark::DoNotOptimize(result.assignments.data());
  }
  state.SetLabel(f.map_name + ", " + std::to_string(f.map.width()) + "x" +
                 std::to_string(f.map.height()) + ", " + std::to_string(f.graph.num_nodes()) +
                 " nodes");
  state.counters["decisions/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_Hungarian(benchmark::State& state) {
  const int rows = static_cast<int>(state.range(0));
  const int cols = static_cast<int>(state.range(1));
  Rng rng(11);
  std::vector<std::vector<double>> matrices(16);
  for (auto& m : matrices) {
    for (int k = 0; k < rows * cols; ++k)
      m.push_back(rng.uniform(0.0, 200.0));
  }
  std::size_t k = 0;
  for (auto _ : state) {
    const plan::AssignmentSolution s =
        plan::solve_assignment(matrices[k++ % matrices.size()], rows, cols);
    benchmark::DoNotOptimize(s.total_cost);
  }
  state.counters["solves/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Hungarian)->Args({10, 60})->Args({60, 10})->Args({10, 10});

void BM_MakespanLowerBound(benchmark::State& state) {
  const Fixture& f = fixture();
  const sim::MapContext context(f.map, kRangeCells);
  for (auto _ : state)
    benchmark::DoNotOptimize(plan::makespan_lower_bound(context, f.start));
  state.counters["cells/s"] = benchmark::Counter(
      static_cast<double>(f.map.count_free()) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
  state.SetLabel(f.map_name);
}
BENCHMARK(BM_MakespanLowerBound)->Unit(benchmark::kMillisecond);

// The rollout planner's decision time: the first state.range(1) decision events of an episode on
// lab_f_scan/6 from the fixture's start with state.range(0) agents, rollout over hungarian with
// frontier targets (2 candidates per deciding agent), every event timed; the counters give the
// median and the largest per event, the events, and the mean distance walked by then. (Early
// events are the dearest: their rollouts are the longest.)
class TimedController final : public sim::Controller {
 public:
  explicit TimedController(plan::Planner& planner) : inner_(planner) {}
  void decide(const sim::World& world, std::span<const int> idle,
              std::vector<sim::Assignment>& out) override {
    const auto t0 = std::chrono::steady_clock::now();
    inner_.decide(world, idle, out);
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  bool should_replan(const sim::World& world, int agent) override {
    return inner_.should_replan(world, agent);
  }
  std::vector<double> ms;

 private:
  plan::PlannerController inner_;
};

void BM_RolloutEpisode(benchmark::State& state) {
  const Fixture& f = fixture();
  const int agents = static_cast<int>(state.range(0));
  const int events = static_cast<int>(state.range(1));
  const auto context = std::make_shared<const sim::MapContext>(f.map, kRangeCells);
  std::vector<Cell> centres;
  for (const auto& node : f.graph.nodes)
    centres.push_back(node.centre);
  context->distances()->keep(centres);
  sim::SimConfig sc;
  sc.record_trace = false;
  std::vector<double> ms;
  double mean = 0.0;
  for (auto _ : state) {
    plan::PlannerConfig config;
    config.graph_target = plan::GraphTarget::kFrontier;
    config.rollout_base = "hungarian";
    auto planner = plan::PlannerRegistry::instance().create("rollout", config);
    plan::Problem problem;
    problem.map = &context->map();
    problem.graph = &f.graph;
    problem.start = f.start;
    problem.num_agents = agents;
    problem.seed = 3;
    problem.sim = sc;
    problem.context = context;
    planner->reset(problem);
    TimedController controller(*planner);
    sim::Simulation simulation(context, f.start, agents, sc);
    std::vector<sim::Assignment> out;
    for (int event = 0; event < events && !simulation.done(); ++event) {
      out.clear();
      controller.decide(simulation.world(), simulation.idle_agents(), out);
      simulation.step(out, &controller);
    }
    mean = simulation.take_result().mean_distance;
    ms = controller.ms;
  }
  std::sort(ms.begin(), ms.end());
  state.counters["median_ms"] = ms.empty() ? 0.0 : ms[ms.size() / 2];
  state.counters["max_ms"] = ms.empty() ? 0.0 : ms.back();
  state.counters["events"] = static_cast<double>(ms.size());
  state.counters["mean_distance"] = mean;
  state.SetLabel(f.map_name);
}
BENCHMARK(BM_RolloutEpisode)
    ->Args({1, 12})
    ->Args({4, 12})
    ->Args({10, 12})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

const bool kRegistered = [] {
  // MAG-DQN under the team rule: the committed model (paper+territory: the centre fields
  // Hungarian's costs use) and the hand-set frontier probe (paper+territory+frontier: one more
  // distance field per agent and event), so the cost of the frontier columns is measured.
  std::vector<std::pair<std::string, plan::PlannerConfig>> planners;
  for (const std::string& name : exp::planner_registry().names()) {
    if (name != "magdqn" && name != "rollout")  // rollout: BM_RolloutEpisode
      planners.push_back({name, plan::PlannerConfig{}});
  }
  // The graph planners under frontier targets (one field per agent instead of the centres').
  for (const std::string name : {"graph-frontier", "hungarian", "mtsp"}) {
    plan::PlannerConfig config;
    config.graph_target = plan::GraphTarget::kFrontier;
    planners.push_back({name + "@frontier", config});
  }
  for (const auto& [label, model] :
       {std::pair<std::string, std::string>{"magdqn", "models/magdqn.json"},
        {"magdqn-frontier", "tests/data/models/frontier_territory_team.json"}}) {
    plan::PlannerConfig config;
    config.model_path = std::string(MAGEX_SOURCE_DIR) + "/" + model;
    planners.push_back({label, config});
  }
  {
    // The learned model for frontier targets, acting under them.
    plan::PlannerConfig config;
    config.model_path = std::string(MAGEX_SOURCE_DIR) + "/models/magdqn-frontier.json";
    config.graph_target = plan::GraphTarget::kFrontier;
    planners.push_back({"magdqn@frontier", config});
  }
  for (int which = 0; which < 2; ++which) {
    for (const bool cold : {false, true}) {
      for (const auto& [label, config] : planners) {
        const std::string name =
            label.rfind("magdqn", 0) == 0 ? "magdqn" : label.substr(0, label.find('@'));
        const std::string bench = std::string("BM_PlanDecision/") +
                                  (which == 0 ? "lab_f_scan" : "office_g") +
                                  (cold ? "/cold/" : "/warm/") + label;
        auto* b =
            benchmark::RegisterBenchmark(bench.c_str(), BM_PlanDecision, name, config, which, cold);
        b->Unit(benchmark::kMillisecond);
        if (cold)
          b->Iterations(5);  // each builds a context outside the timing
      }
    }
  }
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
