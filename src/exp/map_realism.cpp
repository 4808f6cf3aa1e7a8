// SPDX-License-Identifier: MIT
#include "magex/exp/map_realism.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "magex/core/check.hpp"
#include "magex/core/error.hpp"
#include "magex/core/rng.hpp"
#include "magex/seg/evaluation.hpp"
#include "magex/seg/segmenter.hpp"
#include "magex/sim/lidar.hpp"

namespace magex::exp {
namespace {

// Mean chessboard distance from the free cells to the nearest obstacle (cells off the map count
// as obstacles), by a breadth-first search from every obstacle at once.
double mean_clearance(const map::GridMap& map) {
  const int w = map.width();
  const int h = map.height();
  constexpr int kUnset = std::numeric_limits<int>::max();
  std::vector<int> dist(map.size(), kUnset);
  std::deque<std::size_t> queue;
  for (std::size_t i = 0; i < map.size(); ++i) {
    const Cell c = map.cell(i);
    const bool border = c.x == 0 || c.y == 0 || c.x == w - 1 || c.y == h - 1;
    if (!map.is_free(i)) {
      dist[i] = 0;
      queue.push_back(i);
    } else if (border) {
      dist[i] = 1;  // next to the off-map obstacle
      queue.push_back(i);
    }
  }
  while (!queue.empty()) {
    const std::size_t i = queue.front();
    queue.pop_front();
    const Cell c = map.cell(i);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const Cell n{c.x + dx, c.y + dy};
        if (!map.in_bounds(n))
          continue;
        const std::size_t j = map.index(n);
        if (dist[j] == kUnset) {
          dist[j] = dist[i] + 1;
          queue.push_back(j);
        }
      }
    }
  }
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < map.size(); ++i) {
    if (map.is_free(i)) {
      sum += dist[i];
      ++n;
    }
  }
  return n > 0 ? sum / static_cast<double>(n) : 0.0;
}

// Mean over sampled free cells of visible free cells / free cells within range.
double mean_isovist(const map::GridMap& map, const std::vector<Cell>& free, int range, int samples,
                    std::uint64_t seed) {
  const sim::Lidar lidar(range);
  Rng rng(mix_seed(seed, {hash_string("magex.realism.isovist")}));
  const std::size_t k = std::min(free.size(), static_cast<std::size_t>(samples));
  const std::vector<std::size_t> picks = rng.sample_indices(free.size(), k);
  double sum = 0.0;
  for (const std::size_t pick : picks) {
    const Cell p = free[pick];
    std::size_t in_range = 0;
    for (int dy = -range; dy <= range; ++dy) {
      for (int dx = -range; dx <= range; ++dx) {
        if (dx * dx + dy * dy <= range * range && map.is_free(Cell{p.x + dx, p.y + dy})) {
          ++in_range;
        }
      }
    }
    std::size_t seen = 0;
    lidar.for_each_visible(map, p, [&seen](std::size_t) { ++seen; });
    sum += static_cast<double>(seen) / static_cast<double>(in_range);
  }
  return picks.empty() ? 0.0 : sum / static_cast<double>(picks.size());
}

}  // namespace

void RealismConfig::validate() const {
  segmentation.validate();
  if (sensor_range_cells < 1) {
    throw ConfigError("sensor_range_cells", std::to_string(sensor_range_cells), "must be >= 1");
  }
  if (isovist_samples < 1) {
    throw ConfigError("isovist_samples", std::to_string(isovist_samples), "must be >= 1");
  }
}

MapRealism measure_realism(const map::GridMap& map, const RealismConfig& config) {
  config.validate();
  const std::vector<Cell> free = map.free_cells();
  if (free.empty()) {
    throw PlanningError("map of " + std::to_string(map.width()) + " x " +
                        std::to_string(map.height()) +
                        " cells has no free cell, expected at least one");
  }
  MapRealism out;
  out.width_cells = map.width();
  out.height_cells = map.height();
  out.free_cells = free.size();
  out.free_share = static_cast<double>(free.size()) / static_cast<double>(map.size());
  const auto segmenter =
      seg::make_segmenter(config.segmentation.segmenter, config.segmentation.segmenter_config);
  const seg::Segmentation segmentation = segmenter->segment(map);
  out.segments = segmentation.num_segments();
  out.segments_per_1000_free = 1000.0 * out.segments / static_cast<double>(free.size());
  out.centre_visible_share =
      seg::segment_visibility(map, segmentation, config.sensor_range_cells).mean;
  out.isovist_share =
      mean_isovist(map, free, config.sensor_range_cells, config.isovist_samples, config.seed);
  out.clearance_cells = mean_clearance(map);
  return out;
}

double furniture_loss(const map::GridMap& empty, const map::GridMap& furnished) {
  MAGEX_CHECK_EQ(empty.size(), furnished.size());
  std::size_t free = 0;
  std::size_t lost = 0;
  for (std::size_t i = 0; i < empty.size(); ++i) {
    if (!empty.is_free(i))
      continue;
    ++free;
    if (!furnished.is_free(i))
      ++lost;
  }
  MAGEX_CHECK(free > 0);
  return static_cast<double>(lost) / static_cast<double>(free);
}

Quartiles quartiles(std::vector<double> values) {
  Quartiles q;
  if (values.empty())
    return q;
  std::sort(values.begin(), values.end());
  const auto at = [&values](double p) {
    const double pos = p * static_cast<double>(values.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(pos));
    const std::size_t hi = std::min(lo + 1, values.size() - 1);
    const double t = pos - static_cast<double>(lo);
    return values[lo] + t * (values[hi] - values[lo]);
  };
  q.p25 = at(0.25);
  q.median = at(0.5);
  q.p75 = at(0.75);
  return q;
}

}  // namespace magex::exp
