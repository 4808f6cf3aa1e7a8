// SPDX-License-Identifier: MIT
// Segmentation plus region graph on the paper's maps (lab_f_scan, lab_b_scan, lab_intel: cropped
// to content, downsampled by 6, about 0.3 m per cell), office_g (downsampled by 6, uncropped and
// cropped: 303 x 364 cells, 274 segments) and lab_f_scan downsampled by 3 (286 x 240 cells).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <string>

#include "magex/map/map_io.hpp"
#include "magex/map/map_ops.hpp"
#include "magex/seg/region_graph_builder.hpp"
#include "magex/seg/segmenter.hpp"

namespace {

struct BenchMap {
  const char* name;
  bool crop;
  int downsample;
  const char* label;
};
constexpr BenchMap kMaps[] = {
    {"lab_f_scan", true, 6, "lab_f_scan"},       {"lab_b_scan", true, 6, "lab_b_scan"},
    {"lab_intel", true, 6, "lab_intel"},         {"office_g", false, 6, "office_g"},
    {"office_g", true, 6, "office_g/6 cropped"}, {"lab_f_scan", true, 3, "lab_f_scan/3"}};

// Working maps are read once, outside the timed loops.
const magex::map::GridMap* working_map(int which) {
  static std::map<int, magex::map::GridMap> cache;
  auto it = cache.find(which);
  if (it != cache.end()) return &it->second;
  const auto path = std::filesystem::path(MAGEX_SHARED_DIR) / "maps" /
                    (std::string(kMaps[which].name) + ".png");
  if (!std::filesystem::exists(path)) return nullptr;
  magex::map::MapPrepareConfig prepare;
  prepare.downsample = kMaps[which].downsample;
  prepare.crop = kMaps[which].crop;
  auto map = magex::map::prepare_map(magex::map::read_map(path), prepare, path.string());
  return &cache.emplace(which, std::move(map)).first->second;
}

void run(benchmark::State& state, const std::string& segmenter_name, bool with_graph) {
  const int which = static_cast<int>(state.range(0));
  state.SetLabel(kMaps[which].label);
  const magex::map::GridMap* map = working_map(which);
  if (map == nullptr) {
    state.SkipWithError("shared maps not found");
    return;
  }
  const auto segmenter = magex::seg::make_segmenter(segmenter_name, {});
  int segments = 0;
  for (auto _ : state) {
    const magex::seg::Segmentation s = segmenter->segment(*map);
    segments = s.num_segments();
    if (with_graph) {
      const magex::seg::RegionGraph g = magex::seg::build_region_graph(*map, s);
      benchmark::DoNotOptimize(g.edges.data());
    }
    benchmark::DoNotOptimize(s.labels.data());
  }
  state.counters["segments"] = segments;
  state.counters["free_cells"] = static_cast<double>(map->count_free());
  state.counters["cells/s"] = benchmark::Counter(static_cast<double>(map->size()),
                                                 benchmark::Counter::kIsIterationInvariantRate);
}

void BM_ArtSegmentAndGraph(benchmark::State& state) { run(state, "art", true); }
void BM_ArtSegmentOnly(benchmark::State& state) { run(state, "art", false); }
void BM_DistanceSegmentAndGraph(benchmark::State& state) { run(state, "distance", true); }

BENCHMARK(BM_ArtSegmentAndGraph)->DenseRange(0, 5)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ArtSegmentOnly)->DenseRange(0, 5)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DistanceSegmentAndGraph)->DenseRange(0, 5)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
