// SPDX-License-Identifier: MIT
// Map module throughput: reading a shared map, min-pool downsampling, floor-plan generation.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <optional>
#include <string>

#include "magex/map/floorplan.hpp"
#include "magex/map/image.hpp"
#include "magex/map/map_io.hpp"
#include "magex/map/map_ops.hpp"

namespace {

namespace fs = std::filesystem;
using magex::map::GridMap;

/// The shared lab_f_scan.png (the paper's map (a)), or empty when the dataset is absent.
std::optional<fs::path> lab_f_path() {
  const fs::path path = fs::path(MAGEX_SHARED_DIR) / "maps" / "lab_f_scan.png";
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    return std::nullopt;
  return path;
}

void BM_ReadLabFScan(benchmark::State& state) {
  const auto path = lab_f_path();
  if (!path) {
    state.SkipWithError("shared map lab_f_scan.png not found (../shared/maps)");
    return;
  }
  std::size_t pixels = 0;
  for (auto _ : state) {
    const GridMap map = magex::map::read_map(*path);
    pixels = map.size();
    benchmark::DoNotOptimize(map.count_free());
  }
  state.counters["pixels/s"] =
      benchmark::Counter(static_cast<double>(pixels) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ReadLabFScan)->Unit(benchmark::kMillisecond);

void BM_DownsampleLabFScan(benchmark::State& state) {
  const auto path = lab_f_path();
  if (!path) {
    state.SkipWithError("shared map lab_f_scan.png not found (../shared/maps)");
    return;
  }
  const GridMap map = magex::map::read_map(*path);
  const int factor = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const GridMap down = magex::map::downsample_min_pool(map, factor);
    benchmark::DoNotOptimize(down.count_free());
  }
  state.counters["pixels/s"] =
      benchmark::Counter(static_cast<double>(map.size()) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DownsampleLabFScan)->Arg(6)->Unit(benchmark::kMillisecond);

void BM_GenerateFloorplan(benchmark::State& state) {
  magex::map::FloorplanConfig config;
  config.width_cells = static_cast<int>(state.range(0));
  config.height_cells = static_cast<int>(state.range(0));
  std::uint64_t seed = 0;
  for (auto _ : state) {
    const GridMap map = magex::map::generate_floorplan(config, seed++ % 16);
    benchmark::DoNotOptimize(map.count_free());
  }
  state.counters["cells/s"] =
      benchmark::Counter(static_cast<double>(config.width_cells) * config.height_cells *
                             static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
}
BENCHMARK(BM_GenerateFloorplan)->Arg(64)->Arg(150)->Arg(400)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
