// SPDX-License-Identifier: MIT
// Benchmarks of the simulator's hot paths: lidar sensing, one distance field, whole episodes.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "magex/core/rng.hpp"
#include "magex/map/distance_field.hpp"
#include "magex/map/floorplan.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/map/map_io.hpp"
#include "magex/map/map_ops.hpp"
#include "magex/sim/episode.hpp"
#include "magex/sim/lidar.hpp"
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
  for (auto _ : state) {
    const magex::map::DistanceField field(m, source);
    benchmark::DoNotOptimize(field.distances().data());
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

}  // namespace

BENCHMARK_MAIN();
