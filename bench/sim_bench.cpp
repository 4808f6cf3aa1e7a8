// SPDX-License-Identifier: MIT
// Benchmarks of the simulator's hot paths: lidar sensing, one distance field, the per-map context,
// and whole 10-agent episodes per planner on lab_f_scan and office_g (cropped, downsampled by 6)
// and lab_f_scan downsampled by 3, prepared as `magex eval` prepares them (region graph, map
// context with every centre's distance field), from eval's trial-0 start.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "magex/core/rng.hpp"
#include "magex/exp/episode_io.hpp"
#include "magex/exp/map_source.hpp"
#include "magex/exp/segmentation_settings.hpp"
#include "magex/exp/trial.hpp"
#include "magex/map/distance_field.hpp"
#include "magex/map/floorplan.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/map/map_io.hpp"
#include "magex/map/map_ops.hpp"
#include "magex/plan/planner.hpp"
#include "magex/sim/episode.hpp"
#include "magex/sim/lidar.hpp"
#include "magex/sim/map_context.hpp"
#include "magex/sim/nearest_controller.hpp"

namespace {

using magex::Cell;
using magex::map::GridMap;

// A side x side room with random clutter (seeded), its border a wall.
GridMap clutter_map(int side, double density, std::uint64_t seed) {
  magex::Rng rng(seed);
  GridMap m(side, side, magex::map::Occupancy::kFree);
  for (int y = 0; y < side; ++y) {
    for (int x = 0; x < side; ++x) {
      const bool border = x == 0 || y == 0 || x == side - 1 || y == side - 1;
      if (border || rng.bernoulli(density))
        m.set(Cell{x, y}, magex::map::Occupancy::kObstacle);
    }
  }
  return m;
}

// lab_f_scan cropped to its content and downsampled by 6 (the paper's map (a)), or empty when
// the shared dataset is absent.
const std::optional<GridMap>& lab_f_map() {
  static const std::optional<GridMap> map = []() -> std::optional<GridMap> {
    const std::filesystem::path path =
        std::filesystem::path(MAGEX_SHARED_DIR) / "maps/lab_f_scan.png";
    if (!std::filesystem::exists(path))
      return std::nullopt;
    magex::map::MapPrepareConfig prepare;
    prepare.crop = true;
    prepare.downsample = 6;
    return magex::map::prepare_map(magex::map::read_map(path), prepare, path.string());
  }();
  return map;
}

// The free cell nearest the map centre (row-major first among equals): a fixed start.
Cell central_free_cell(const GridMap& m) {
  Cell best{-1, -1};
  long best_d = -1;
  for (const Cell c : m.free_cells()) {
    const long dx = c.x - m.width() / 2;
    const long dy = c.y - m.height() / 2;
    const long d = dx * dx + dy * dy;
    if (best_d < 0 || d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

void BM_LidarSense(benchmark::State& state) {
  const int range = static_cast<int>(state.range(0));
  const GridMap m = clutter_map(200, 0.05, 1);
  const magex::sim::Lidar lidar(range);
  const std::vector<Cell> free = m.free_cells();
  std::size_t k = 0;
  std::int64_t rays = 0;
  std::size_t seen = 0;
  for (auto _ : state) {
    const Cell p = free[k];
    k = (k + 7919) % free.size();
    lidar.for_each_visible(m, p, [&](std::size_t index) { seen += index; });
    rays += static_cast<std::int64_t>(lidar.num_rays());
  }
  benchmark::DoNotOptimize(seen);
  state.counters["cells_per_s"] =
      benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LidarSense)->Arg(5)->Arg(10)->Arg(20);

void BM_DistanceField(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  const GridMap m = clutter_map(side, 0.15, 2);
  const Cell source = central_free_cell(m);
  const magex::map::MotionGrid motion(m);  // per map, as a context holds it
  for (auto _ : state) {
    const magex::map::DistanceField field(motion, source);
    benchmark::DoNotOptimize(field.distance(std::size_t{0}));
  }
  state.counters["cells_per_s"] =
      benchmark::Counter(static_cast<double>(m.size()) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DistanceField)->Arg(64)->Arg(150)->Arg(512)->Unit(benchmark::kMicrosecond);

void run_episode_bench(benchmark::State& state, const GridMap& m, int agents) {
  const Cell start = central_free_cell(m);
  magex::sim::SimConfig config;
  std::int64_t steps = 0;
  double makespan = 0.0;
  for (auto _ : state) {
    magex::sim::NearestUndetectedController controller;
    const magex::sim::EpisodeResult r =
        magex::sim::run_episode(m, start, agents, controller, config);
    steps += r.steps;
    makespan = r.makespan;
    benchmark::DoNotOptimize(r.trace.data());
  }
  state.counters["agent_steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["makespan"] = makespan;
  state.counters["cells"] = static_cast<double>(m.size());
  state.counters["width"] = m.width();
  state.counters["height"] = m.height();
  state.counters["free"] = static_cast<double>(m.count_free());
}

void BM_EpisodeLabF(benchmark::State& state) {
  const std::optional<GridMap>& m = lab_f_map();
  if (!m) {
    state.SkipWithError("shared map lab_f_scan.png not found");
    return;
  }
  run_episode_bench(state, *m, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_EpisodeLabF)->Arg(10)->Unit(benchmark::kMillisecond);

void BM_EpisodeFloorplan(benchmark::State& state) {
  // The same size as lab_f_scan / 6 when available, else the paper's 145 x 122.
  magex::map::FloorplanConfig fc;
  fc.width_cells = lab_f_map() ? lab_f_map()->width() : 145;
  fc.height_cells = lab_f_map() ? lab_f_map()->height() : 122;
  const GridMap m = magex::map::generate_floorplan(fc, 7);
  run_episode_bench(state, m, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_EpisodeFloorplan)->Arg(10)->Unit(benchmark::kMillisecond);

// The maps of the scale benchmarks, prepared once (outside the timed loops).
struct ScaleMap {
  const char* label;
  const char* file;
  int downsample;
};
constexpr ScaleMap kScaleMaps[] = {{"lab_f_scan/6", "lab_f_scan", 6},
                                   {"office_g/6", "office_g", 6},
                                   {"lab_f_scan/3", "lab_f_scan", 3}};

const magex::exp::PreparedMap* prepared_map(int which) {
  static std::mutex mutex;
  static std::map<int, std::unique_ptr<magex::exp::PreparedMap>> cache;
  std::lock_guard lock(mutex);
  if (auto it = cache.find(which); it != cache.end())
    return it->second.get();
  const std::filesystem::path path = std::filesystem::path(MAGEX_SHARED_DIR) / "maps" /
                                     (std::string(kScaleMaps[which].file) + ".png");
  if (!std::filesystem::exists(path))
    return nullptr;
  magex::exp::MapSource source;
  source.path = path;
  source.prepare.crop = true;
  source.prepare.downsample = kScaleMaps[which].downsample;
  auto pm = std::make_unique<magex::exp::PreparedMap>(
      magex::exp::prepare(source, magex::exp::SegmentationSettings{}, 10));
  return cache.emplace(which, std::move(pm)).first->second.get();
}

// Building a map's context from scratch: visible sets, components, motion grid (the per-map
// precomputation a first episode on a new map pays; region centres' fields not included).
void BM_MapContext(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  const magex::exp::PreparedMap* pm = prepared_map(which);
  if (pm == nullptr) {
    state.SkipWithError("shared map not found");
    return;
  }
  for (auto _ : state) {
    const magex::sim::MapContext context(pm->map, 10);
    benchmark::DoNotOptimize(&context);
  }
  state.SetLabel(kScaleMaps[which].label);
  state.counters["cells"] = static_cast<double>(pm->map.size());
  state.counters["free"] = static_cast<double>(pm->map.count_free());
  state.counters["context_MiB"] =
      static_cast<double>(magex::sim::MapContext(pm->map, 10).memory_bytes()) / (1 << 20);
}
BENCHMARK(BM_MapContext)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

// The region centres' distance fields (exp::prepare keeps them in the context's store).
void BM_CentreFields(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  const magex::exp::PreparedMap* pm = prepared_map(which);
  if (pm == nullptr) {
    state.SkipWithError("shared map not found");
    return;
  }
  std::vector<Cell> centres;
  for (const auto& node : pm->graph.nodes)
    centres.push_back(node.centre);
  for (auto _ : state) {
    const magex::map::DistanceStore store(pm->map);
    store.keep(centres);
    benchmark::DoNotOptimize(store.stored_bytes());
  }
  state.SetLabel(kScaleMaps[which].label);
  state.counters["fields"] = static_cast<double>(centres.size());
}
BENCHMARK(BM_CentreFields)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

// One 10-agent episode with a registered planner on a prepared map, from eval's trial-0 start
// (seed 0), as one trial of `magex eval` runs it (no trace).
void BM_Episode(benchmark::State& state, int which, const std::string& planner_name,
                const std::string& model) {
  const magex::exp::PreparedMap* pm = prepared_map(which);
  if (pm == nullptr) {
    state.SkipWithError("shared map not found");
    return;
  }
  constexpr int kAgents = 10;
  const Cell start = magex::exp::trial_start(pm->map, pm->name, 0, 0);
  magex::plan::PlannerConfig config;
  if (!model.empty())
    config.model_path = std::string(MAGEX_SOURCE_DIR) + "/" + model;
  magex::sim::SimConfig sim_config;
  sim_config.record_trace = false;
  magex::plan::Problem problem;
  problem.map = &pm->map;
  problem.graph = &pm->graph;
  problem.start = start;
  problem.num_agents = kAgents;
  problem.seed = magex::exp::trial_seed(pm->name, 0, 0);
  std::int64_t steps = 0;
  magex::sim::EpisodeResult r;
  for (auto _ : state) {
    auto planner = magex::exp::planner_registry().create(planner_name, config);
    planner->reset(problem);
    magex::plan::PlannerController controller(*planner);
    r = magex::sim::run_episode(pm->context, start, kAgents, controller, sim_config);
    steps += r.steps;
    benchmark::DoNotOptimize(r.makespan);
  }
  state.SetLabel(std::string(kScaleMaps[which].label) + ", " + std::to_string(pm->map.width()) +
                 "x" + std::to_string(pm->map.height()) + ", " +
                 std::to_string(pm->graph.num_nodes()) + " nodes");
  state.counters["agent_steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["decisions"] = static_cast<double>(r.decisions);
  state.counters["makespan"] = r.makespan;
  state.counters["coverage"] = r.coverage;
}

const bool kEpisodesRegistered = [] {
  const std::vector<std::string> classical = {"nearest", "frontier", "graph-frontier", "hungarian",
                                              "mtsp"};
  for (int which = 0; which < 3; ++which) {
    for (const std::string& name : classical) {
      benchmark::RegisterBenchmark(
          ("BM_Episode/" + std::string(kScaleMaps[which].label) + "/" + name).c_str(), BM_Episode,
          which, name, std::string())
          ->Unit(benchmark::kMillisecond);
    }
  }
  // The shipped learned model on the paper's map (office_g's magdqn episode is timed with
  // `magex eval`, docs/performance.md).
  benchmark::RegisterBenchmark("BM_Episode/lab_f_scan/6/magdqn", BM_Episode, 0,
                               std::string("magdqn"), std::string("models/magdqn.json"))
      ->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
