// SPDX-License-Identifier: MIT
// Shared helpers for the sim tests: seeded random maps, brute-force references written
// independently of the library (plain BFS and Bellman-Ford), and a checker that recomputes an
// episode's results from its trace under the FORMATS.md rules.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <deque>
#include <limits>
#include <string>
#include <vector>

#include "magex/core/cell.hpp"
#include "magex/core/rng.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/sim/episode.hpp"
#include "magex/sim/lidar.hpp"

namespace magex::sim::testutil {

inline constexpr double kSqrt2 = 1.41421356237309504880;
inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// A width x height map whose cells are obstacles with probability `density`, border included.
inline map::GridMap random_map(int width, int height, double density, std::uint64_t seed) {
  Rng rng(seed);
  map::GridMap m(width, height, map::Occupancy::kFree);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      if (rng.bernoulli(density))
        m.set(Cell{x, y}, map::Occupancy::kObstacle);
    }
  }
  return m;
}

/// True when a step from a to b is legal under the motion rule (8-connected, both cells free, a
/// diagonal needs both side cells free).
inline bool is_legal_step(const map::GridMap& m, Cell a, Cell b) {
  const int dx = b.x - a.x;
  const int dy = b.y - a.y;
  if (std::abs(dx) > 1 || std::abs(dy) > 1 || (dx == 0 && dy == 0))
    return false;
  if (!m.is_free(a) || !m.is_free(b))
    return false;
  if (dx != 0 && dy != 0)
    return m.is_free(Cell{a.x + dx, a.y}) && m.is_free(Cell{a.x, a.y + dy});
  return true;
}

inline double step_cost(Cell a, Cell b) {
  return (a.x != b.x && a.y != b.y) ? kSqrt2 : 1.0;
}

/// Cells reachable from `start` under the motion rule, by plain BFS (1 = reachable).
inline std::vector<std::uint8_t> reachable_bfs(const map::GridMap& m, Cell start) {
  std::vector<std::uint8_t> seen(m.size(), 0);
  if (!m.is_free(start))
    return seen;
  std::deque<Cell> queue{start};
  seen[m.index(start)] = 1;
  while (!queue.empty()) {
    const Cell c = queue.front();
    queue.pop_front();
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const Cell n{c.x + dx, c.y + dy};
        if (!is_legal_step(m, c, n) || seen[m.index(n)])
          continue;
        seen[m.index(n)] = 1;
        queue.push_back(n);
      }
    }
  }
  return seen;
}

/// The map with every free cell outside the start's component turned into an obstacle.
inline map::GridMap keep_reachable(const map::GridMap& m, Cell start) {
  const std::vector<std::uint8_t> seen = reachable_bfs(m, start);
  map::GridMap out = m;
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (!seen[i])
      out.set(i, map::Occupancy::kObstacle);
  }
  return out;
}

/// Shortest path lengths by Bellman-Ford relaxation to a fixed point (slow, obviously correct).
inline std::vector<double> bellman_ford(const map::GridMap& m, Cell source) {
  std::vector<double> d(m.size(), kInf);
  d[m.index(source)] = 0.0;
  for (bool changed = true; changed;) {
    changed = false;
    for (int y = 0; y < m.height(); ++y) {
      for (int x = 0; x < m.width(); ++x) {
        const Cell c{x, y};
        if (d[m.index(c)] == kInf)
          continue;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const Cell n{x + dx, y + dy};
            if (!is_legal_step(m, c, n))
              continue;
            const double nd = d[m.index(c)] + step_cost(c, n);
            if (nd < d[m.index(n)] - 1e-12) {
              d[m.index(n)] = nd;
              changed = true;
            }
          }
        }
      }
    }
  }
  return d;
}

/// A free cell of `m` picked by the seed (precondition: at least one free cell).
inline Cell random_free_cell(const map::GridMap& m, std::uint64_t seed) {
  const std::vector<Cell> free = m.free_cells();
  Rng rng(seed);
  return free[rng.uniform_index(free.size())];
}

inline std::string describe(const map::GridMap& m, std::uint64_t seed) {
  return "seed " + std::to_string(seed) + ", map:\n" + m.to_ascii();
}

/// Recomputes an episode from its trace and decision log under the FORMATS.md rules and checks
/// the result: the trace (first entry at t = 0 at the start, legal steps, free cells, times in
/// order and at least one step apart), the distances (trace steps plus at most one partial step
/// begun at the agent's last entry or a later decision), the detection times (brute-force
/// `is_visible` from every trace cell), coverage, steps, mean and makespan. Returns the number of
/// agents that ended part-way through a step, so tests can show that case was exercised.
inline int check_episode(const map::GridMap& m, Cell start, int num_agents, const SimConfig& config,
                         const EpisodeResult& r) {
  constexpr double kEps = 1e-9;
  const auto n = static_cast<std::size_t>(num_agents);
  std::vector<std::vector<TraceEntry>> per_agent(n);
  double last_t = 0.0;
  for (const TraceEntry& e : r.trace) {
    EXPECT_GE(e.agent, 0);
    EXPECT_LT(e.agent, num_agents);
    EXPECT_GE(e.t, last_t) << "trace not in time order";
    EXPECT_LE(e.t, r.end_time + kEps);
    EXPECT_TRUE(m.is_free(e.cell)) << "trace cell (" << e.cell.x << ", " << e.cell.y << ")";
    last_t = e.t;
    per_agent[static_cast<std::size_t>(e.agent)].push_back(e);
  }
  EXPECT_EQ(static_cast<std::int64_t>(r.trace.size()), r.steps + num_agents);
  EXPECT_EQ(static_cast<std::int64_t>(r.decision_log.size()), r.decisions);
  if (config.max_decisions > 0) {
    EXPECT_LE(r.decisions, config.max_decisions);
  }
  if (config.max_steps > 0) {
    EXPECT_LE(r.steps, config.max_steps);
  }

  int partial_steps = 0;
  EXPECT_EQ(r.agent_distance.size(), n);
  double sum = 0.0;
  double largest = 0.0;
  for (std::size_t i = 0; i < n && i < r.agent_distance.size(); ++i) {
    const std::vector<TraceEntry>& es = per_agent[i];
    if (es.empty()) {
      ADD_FAILURE() << "agent " << i << " has no trace";
      continue;
    }
    EXPECT_EQ(es.front().t, 0.0);
    EXPECT_EQ(es.front().cell, start);
    double walked = 0.0;
    for (std::size_t k = 1; k < es.size(); ++k) {
      EXPECT_TRUE(is_legal_step(m, es[k - 1].cell, es[k].cell))
          << "agent " << i << " step " << k << " from (" << es[k - 1].cell.x << ", "
          << es[k - 1].cell.y << ") to (" << es[k].cell.x << ", " << es[k].cell.y << ")";
      const double cost = step_cost(es[k - 1].cell, es[k].cell);
      EXPECT_GE(es[k].t - es[k - 1].t, cost - kEps) << "agent " << i << " moved too fast";
      walked += cost;
    }
    const double d = r.agent_distance[i];
    const double extra = d - walked;
    EXPECT_GE(extra, -kEps) << "agent " << i;
    EXPECT_LT(extra, kSqrt2) << "agent " << i;
    if (extra > kEps) {
      // A partial step begun at the last entry or at a later decision for this agent.
      bool explained = std::abs(extra - (r.end_time - es.back().t)) < kEps;
      for (const DecisionRecord& rec : r.decision_log) {
        if (rec.agent == static_cast<int>(i) && rec.t >= es.back().t &&
            std::abs(extra - (r.end_time - rec.t)) < kEps) {
          explained = true;
        }
      }
      EXPECT_TRUE(explained) << "agent " << i << " partial step " << extra;
      ++partial_steps;
    }
    sum += d;
    largest = std::max(largest, d);
  }
  EXPECT_NEAR(r.mean_distance, sum / static_cast<double>(n), kEps);
  EXPECT_DOUBLE_EQ(r.makespan, largest);

  // Detection times from the trace with the reference visibility rule.
  const std::vector<std::uint8_t> reach = reachable_bfs(m, start);
  std::vector<double> expected(m.size(), kInf);
  const int range = config.sensor_range_cells;
  for (const TraceEntry& e : r.trace) {
    for (int y = std::max(0, e.cell.y - range); y <= std::min(m.height() - 1, e.cell.y + range);
         ++y) {
      for (int x = std::max(0, e.cell.x - range); x <= std::min(m.width() - 1, e.cell.x + range);
           ++x) {
        const Cell c{x, y};
        const std::size_t idx = m.index(c);
        if (reach[idx] && expected[idx] == kInf && is_visible(m, e.cell, c, range)) {
          expected[idx] = e.t;
        }
      }
    }
  }
  EXPECT_EQ(r.first_detected.size(), m.size());
  std::size_t reachable = 0;
  std::size_t detected = 0;
  std::size_t detected_before_end = 0;
  for (std::size_t i = 0; i < m.size() && i < r.first_detected.size(); ++i) {
    EXPECT_EQ(r.first_detected[i], expected[i])
        << "cell (" << m.cell(i).x << ", " << m.cell(i).y << ")";
    if (!reach[i])
      continue;
    ++reachable;
    if (expected[i] <= r.end_time)
      ++detected;
    if (expected[i] < r.end_time)
      ++detected_before_end;
  }
  const double coverage =
      reachable == 0 ? 1.0 : static_cast<double>(detected) / static_cast<double>(reachable);
  EXPECT_DOUBLE_EQ(r.coverage, coverage);
  if (r.status == EpisodeStatus::kCovered) {
    EXPECT_GE(r.coverage, config.coverage_target);
    // Ended at the first moment the target was reached.
    if (r.end_time > 0.0) {
      EXPECT_LT(static_cast<double>(detected_before_end) / static_cast<double>(reachable),
                config.coverage_target);
    }
  } else {
    EXPECT_LT(r.coverage, config.coverage_target);
  }
  return partial_steps;
}

}  // namespace magex::sim::testutil
