// SPDX-License-Identifier: MIT
#include "magex/seg/art_segmenter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "magex/core/bresenham.hpp"
#include "magex/core/error.hpp"
#include "magex/core/rng.hpp"
#include "seg/detail/assign.hpp"
#include "seg/detail/grid_search.hpp"

namespace magex::seg {

namespace {

struct Cluster {
  Point centroid;
  int count = 0;
  Cell founder;  // the first member's cell (a dot: always free)
};

Cell round_cell(Point p) {
  return {static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))};
}

double squared(Point a, Point b) { return (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y); }

void absorb(Cluster& c, Point p) {
  // Equation (1): the running mean.
  const double n = c.count;
  c.centroid = {(n * c.centroid.x + p.x) / (n + 1.0), (n * c.centroid.y + p.y) / (n + 1.0)};
  ++c.count;
}

// Lines that cross an obstacle or a door cell are obstructed (Cri2).
bool line_is_clear(const map::GridMap& map, const DoorMap& doors, Cell a, Cell b) {
  return walk_bresenham_line(a, b, [&](Cell c) { return map.is_free(c) && !doors.is_door(c); });
}

// The index of the nearest cluster within `radius` that `accept` admits, or -1.
template <typename Accept>
int nearest_match(const std::vector<Cluster>& clusters, Point p, double radius,
                  std::vector<std::pair<double, int>>& scratch, Accept&& accept) {
  scratch.clear();
  const double r2 = radius * radius;
  for (std::size_t j = 0; j < clusters.size(); ++j) {
    const double d2 = squared(clusters[j].centroid, p);
    if (d2 <= r2) scratch.emplace_back(d2, static_cast<int>(j));
  }
  std::sort(scratch.begin(), scratch.end());
  for (const auto& [d2, j] : scratch) {
    if (accept(j)) return j;
  }
  return -1;
}

}  // namespace

ArtSegmenter::ArtSegmenter(const SegmenterConfig& config) : config_(config) { config_.validate(); }

ArtLayers ArtSegmenter::cluster(const map::GridMap& map) const {
  const std::vector<Cell> free = map.free_cells();
  if (free.empty()) {
    throw PlanningError("segmenter 'art': the map (" + std::to_string(map.width()) + " x " +
                        std::to_string(map.height()) +
                        " cells) has no free cell; at least one is needed for a segment");
  }
  ArtLayers layers;
  layers.doors = detect_doors(map, config_.door);

  Rng rng(config_.seed);
  const auto wanted = static_cast<std::size_t>(
      std::lround(config_.sampling_density * static_cast<double>(free.size())));
  const std::size_t n = std::clamp<std::size_t>(wanted, 1, free.size());
  std::vector<std::size_t> picked = rng.sample_indices(free.size(), n);
  // sample_indices returns increasing indices; ART depends on the order of presentation.
  rng.shuffle(picked);
  layers.dots.reserve(n);
  for (std::size_t k : picked) layers.dots.push_back(free[k]);

  const double lower_radius = (1.0 - config_.lower_vigilance) * config_.vigilance_scale_cells;
  const double upper_radius = (1.0 - config_.upper_vigilance) * config_.vigilance_scale_cells;
  std::vector<std::pair<double, int>> scratch;

  std::vector<Cluster> lower;
  for (const Cell dot : layers.dots) {
    const Point p{static_cast<double>(dot.x), static_cast<double>(dot.y)};
    const int j = nearest_match(lower, p, lower_radius, scratch, [&](int k) {
      return !config_.lower_needs_line_of_sight ||
             line_is_clear(map, layers.doors, dot, round_cell(lower[static_cast<std::size_t>(k)].centroid));
    });
    if (j >= 0) {
      absorb(lower[static_cast<std::size_t>(j)], p);
    } else {
      lower.push_back({p, 1, dot});
    }
  }

  std::vector<Cluster> upper;
  layers.lower_to_upper.reserve(lower.size());
  for (const Cluster& l : lower) {
    const Cell from = round_cell(l.centroid);
    const int j = nearest_match(upper, l.centroid, upper_radius, scratch, [&](int k) {
      return line_is_clear(map, layers.doors, from, round_cell(upper[static_cast<std::size_t>(k)].centroid));
    });
    if (j >= 0) {
      absorb(upper[static_cast<std::size_t>(j)], l.centroid);
      layers.lower_to_upper.push_back(j);
    } else {
      layers.lower_to_upper.push_back(static_cast<int>(upper.size()));
      upper.push_back({l.centroid, 1, l.founder});
    }
  }
  for (const Cluster& l : lower) {
    layers.lower_centroids.push_back(l.centroid);
    layers.lower_founders.push_back(l.founder);
  }
  for (const Cluster& u : upper) layers.upper_centroids.push_back(u.centroid);
  return layers;
}

Segmentation ArtSegmenter::segment(const map::GridMap& map) const {
  const ArtLayers layers = cluster(map);
  // Seed of an upper cluster: its centroid's cell when free and not a door, else the member
  // lower centroid's cell (its founding dot when that cell is a wall) nearest to the centroid,
  // preferring cells that are not doors. Every upper cluster gets a free seed.
  const std::size_t m = layers.upper_centroids.size();
  std::vector<Cell> seed(m, Cell{-1, -1});
  std::vector<double> seed_d2(m, std::numeric_limits<double>::infinity());
  std::vector<bool> seed_is_door(m, true);
  for (std::size_t u = 0; u < m; ++u) {
    const Cell c = round_cell(layers.upper_centroids[u]);
    if (map.is_free(c) && !layers.doors.is_door(c)) {
      seed[u] = c;
      seed_d2[u] = -1.0;
      seed_is_door[u] = false;
    }
  }
  for (std::size_t l = 0; l < layers.lower_centroids.size(); ++l) {
    const std::size_t u = static_cast<std::size_t>(layers.lower_to_upper[l]);
    if (seed_d2[u] < 0.0) continue;
    Cell c = round_cell(layers.lower_centroids[l]);
    if (!map.is_free(c)) c = layers.lower_founders[l];
    const bool door = layers.doors.is_door(c);
    const Point p{static_cast<double>(c.x), static_cast<double>(c.y)};
    const double d2 = squared(p, layers.upper_centroids[u]);
    if ((seed_is_door[u] && !door) || (door == seed_is_door[u] && d2 < seed_d2[u])) {
      seed[u] = c;
      seed_d2[u] = d2;
      seed_is_door[u] = door;
    }
  }
  std::vector<detail::Source> sources;
  for (std::size_t u = 0; u < m; ++u) sources.push_back({map.index(seed[u]), static_cast<int>(u)});
  Segmentation out = detail::assign_segments(
      map, std::move(sources), layers.upper_centroids,
      config_.assign_respects_doors ? std::span<const std::uint8_t>(layers.doors.mask)
                                    : std::span<const std::uint8_t>(),
      config_.centre_at_segment_mean);
  detail::resplit_by_visibility(map, out, config_.resplit_min_visible_fraction,
                                config_.sensor_range_cells);
  return out;
}

}  // namespace magex::seg
