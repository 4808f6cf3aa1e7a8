// SPDX-License-Identifier: MIT
// Helpers for the plan tests (and the plan benchmark): seeded random connected maps, a tiny
// hand-rolled segmentation (tiles split into connected pieces) that yields a valid RegionGraph
// without the seg module, and a trial runner.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "magex/core/cell.hpp"
#include "magex/core/rng.hpp"
#include "magex/map/distance_field.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/map/map_ops.hpp"
#include "magex/plan/planner.hpp"
#include "magex/seg/region_graph.hpp"
#include "magex/sim/episode.hpp"

namespace magex::plan::testutil {

/// A width x height map with an obstacle border and interior obstacles with probability
/// `density`, reduced to its largest motion-connected free component.
inline map::GridMap random_connected_map(int width, int height, double density,
                                         std::uint64_t seed) {
  Rng rng(seed);
  map::GridMap m(width, height, map::Occupancy::kObstacle);
  for (int y = 1; y + 1 < height; ++y) {
    for (int x = 1; x + 1 < width; ++x) {
      if (!rng.bernoulli(density))
        m.set(Cell{x, y}, map::Occupancy::kFree);
    }
  }
  return map::keep_largest_component(m);
}

/// A region graph built from given labels (per row-major cell, -1 for none): each segment's
/// centre is its free cell nearest to the segment's mean (ties: first in row-major order), the
/// centre distances are path distances, and segments touching 4-adjacently get an edge.
inline seg::RegionGraph graph_from_labels(const map::GridMap& m, const std::vector<int>& labels) {
  seg::RegionGraph g;
  g.width = m.width();
  g.height = m.height();
  g.labels = labels;
  int n = 0;
  for (int s : labels)
    n = std::max(n, s + 1);
  std::vector<double> sx(static_cast<std::size_t>(n), 0.0);
  std::vector<double> sy(static_cast<std::size_t>(n), 0.0);
  std::vector<int> count(static_cast<std::size_t>(n), 0);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] < 0)
      continue;
    const Cell c = m.cell(i);
    const auto s = static_cast<std::size_t>(labels[i]);
    sx[s] += c.x;
    sy[s] += c.y;
    ++count[s];
  }
  g.nodes.resize(static_cast<std::size_t>(n));
  std::vector<double> best(static_cast<std::size_t>(n), 1e300);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] < 0)
      continue;
    const auto s = static_cast<std::size_t>(labels[i]);
    const Cell c = m.cell(i);
    const double mx = sx[s] / count[s];
    const double my = sy[s] / count[s];
    const double d = (c.x - mx) * (c.x - mx) + (c.y - my) * (c.y - my);
    if (d < best[s]) {
      best[s] = d;
      g.nodes[s].centre = c;
    }
  }
  for (int s = 0; s < n; ++s) {
    g.nodes[static_cast<std::size_t>(s)].id = s;
    g.nodes[static_cast<std::size_t>(s)].cells = count[static_cast<std::size_t>(s)];
  }
  g.centre_distance.assign(static_cast<std::size_t>(n) * static_cast<std::size_t>(n),
                           map::kUnreachable);
  for (int s = 0; s < n; ++s) {
    const map::DistanceField f(m, g.nodes[static_cast<std::size_t>(s)].centre);
    for (int t = 0; t < n; ++t) {
      g.centre_distance[static_cast<std::size_t>(s) * static_cast<std::size_t>(n) +
                        static_cast<std::size_t>(t)] =
          f.distance(g.nodes[static_cast<std::size_t>(t)].centre);
    }
  }
  std::vector<char> linked(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), 0);
  for (int y = 0; y < m.height(); ++y) {
    for (int x = 0; x < m.width(); ++x) {
      const int a = labels[m.index(Cell{x, y})];
      if (a < 0)
        continue;
      for (const Cell nb : {Cell{x + 1, y}, Cell{x, y + 1}}) {
        if (!m.in_bounds(nb))
          continue;
        const int b = labels[m.index(nb)];
        if (b < 0 || b == a)
          continue;
        const int lo = std::min(a, b);
        const int hi = std::max(a, b);
        char& done = linked[static_cast<std::size_t>(lo) * static_cast<std::size_t>(n) +
                            static_cast<std::size_t>(hi)];
        if (done)
          continue;
        done = 1;
        g.edges.push_back({lo, hi, g.distance(lo, hi), 1.0});
      }
    }
  }
  return g;
}

/// Segments the free cells into tile x tile squares, each split into its 4-connected pieces.
inline seg::RegionGraph tile_region_graph(const map::GridMap& m, int tile) {
  std::vector<int> labels(m.size(), -1);
  int next = 0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (!m.is_free(i) || labels[i] >= 0)
      continue;
    const Cell seed = m.cell(i);
    const int tx = seed.x / tile;
    const int ty = seed.y / tile;
    std::deque<Cell> queue{seed};
    labels[i] = next;
    while (!queue.empty()) {
      const Cell c = queue.front();
      queue.pop_front();
      for (const Cell nb :
           {Cell{c.x + 1, c.y}, Cell{c.x - 1, c.y}, Cell{c.x, c.y + 1}, Cell{c.x, c.y - 1}}) {
        if (!m.is_free(nb) || nb.x / tile != tx || nb.y / tile != ty)
          continue;
        int& l = labels[m.index(nb)];
        if (l >= 0)
          continue;
        l = next;
        queue.push_back(nb);
      }
    }
    ++next;
  }
  return graph_from_labels(m, labels);
}

/// A free cell of the map chosen by the seed.
inline Cell random_free_cell(const map::GridMap& m, std::uint64_t seed) {
  const std::vector<Cell> cells = m.free_cells();
  Rng rng(seed);
  return cells[rng.uniform_index(cells.size())];
}

/// Runs one trial of a registered planner.
inline sim::EpisodeResult run_trial(const std::string& planner_name, const PlannerConfig& config,
                                    const map::GridMap& m, const seg::RegionGraph* graph,
                                    Cell start, int agents, std::uint64_t seed,
                                    const sim::SimConfig& sim_config = {}) {
  std::unique_ptr<Planner> planner = PlannerRegistry::instance().create(planner_name, config);
  Problem problem;
  problem.map = &m;
  problem.graph = graph;
  problem.start = start;
  problem.num_agents = agents;
  problem.seed = seed;
  problem.sim = sim_config;
  planner->reset(problem);
  PlannerController controller(*planner);
  return sim::run_episode(m, start, agents, controller, sim_config);
}

/// "seed S, start (x, y), N agents" plus the map as ASCII, for failure messages.
inline std::string describe(std::uint64_t seed, const map::GridMap& m, Cell start, int agents) {
  std::ostringstream os;
  os << "seed " << seed << ", start (" << start.x << ", " << start.y << "), " << agents
     << " agents, map:\n"
     << m.to_ascii();
  return os.str();
}

}  // namespace magex::plan::testutil
