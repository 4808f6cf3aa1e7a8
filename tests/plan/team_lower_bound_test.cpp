// SPDX-License-Identifier: MIT
// The team-aware makespan lower bound against exhaustive optimal plans on tiny maps, and against
// every planner's makespan.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <queue>
#include <string>
#include <vector>

#include "magex/core/error.hpp"
#include "magex/plan/lower_bound.hpp"
#include "magex/sim/map_context.hpp"
#include "plan_test_util.hpp"

namespace magex::plan {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kSqrt2 = 1.41421356237309504880;

// The optimal makespan of `agents` agents from `start` by exhaustive search (maps of at most 14
// free cells): per agent, the shortest walk that ends with detected set m (Dijkstra over
// (cell, detected set), sensing at the start and every entered cell, diagonal steps need both
// side cells free); F(m) the least walk detecting a superset of m; the team's optimum splits the
// free cells between the agents: G_1 = F, G_n(m) = min over m1 subset of m of
// max(F(m1), G_{n-1}(m \ m1)).
double optimal_makespan(const map::GridMap& m, Cell start, int agents, int range) {
  const sim::MapContext context(m, range);
  std::vector<std::size_t> cells;
  std::vector<int> bit(m.size(), -1);
  const map::DistanceField reach(m, start);
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (reach.reachable(i)) {
      bit[i] = static_cast<int>(cells.size());
      cells.push_back(i);
    }
  }
  const int n = static_cast<int>(cells.size());
  EXPECT_LE(n, 14);
  const std::uint32_t all = (1u << n) - 1;
  const auto seen_from = [&](std::size_t p) {
    std::uint32_t s = 0;
    context.for_each_visible(p, [&](std::size_t c) {
      if (bit[c] >= 0)
        s |= 1u << bit[c];
    });
    return s;
  };
  std::vector<std::uint32_t> sees(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k)
    sees[static_cast<std::size_t>(k)] = seen_from(cells[static_cast<std::size_t>(k)]);
  const std::size_t masks = std::size_t{1} << n;
  std::vector<double> best(static_cast<std::size_t>(n) * masks, kInf);
  using Item = std::pair<double, std::uint64_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  const int s0 = bit[m.index(start)];
  const std::uint32_t m0 = sees[static_cast<std::size_t>(s0)];
  best[static_cast<std::size_t>(s0) * masks + m0] = 0.0;
  queue.emplace(0.0, static_cast<std::uint64_t>(s0) * masks + m0);
  std::vector<double> walk(masks, kInf);
  while (!queue.empty()) {
    const auto [d, state] = queue.top();
    queue.pop();
    if (d > best[state])
      continue;
    const int k = static_cast<int>(state / masks);
    const auto mask = static_cast<std::uint32_t>(state % masks);
    walk[mask] = std::min(walk[mask], d);
    const Cell c = m.cell(cells[static_cast<std::size_t>(k)]);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0)
          continue;
        const Cell q{c.x + dx, c.y + dy};
        if (!m.is_free(q))
          continue;
        if (dx != 0 && dy != 0 &&
            (!m.is_free(Cell{c.x + dx, c.y}) || !m.is_free(Cell{c.x, c.y + dy})))
          continue;
        const int kq = bit[m.index(q)];
        const std::uint32_t nm = mask | sees[static_cast<std::size_t>(kq)];
        const double nd = d + (dx != 0 && dy != 0 ? kSqrt2 : 1.0);
        const std::uint64_t ns = static_cast<std::uint64_t>(kq) * masks + nm;
        if (nd < best[ns]) {
          best[ns] = nd;
          queue.emplace(nd, ns);
        }
      }
    }
  }
  // F(m): least walk detecting a superset of m.
  std::vector<double> f = walk;
  for (int b = 0; b < n; ++b) {
    for (std::uint32_t mask = 0; mask <= all; ++mask) {
      if ((mask & (1u << b)) == 0)
        f[mask] = std::min(f[mask], f[mask | (1u << b)]);
    }
  }
  std::vector<double> g = f;
  for (int a = 2; a <= agents; ++a) {
    std::vector<double> next(masks, kInf);
    for (std::uint32_t mask = 0; mask <= all; ++mask) {
      for (std::uint32_t sub = mask;; sub = (sub - 1) & mask) {
        next[mask] = std::min(next[mask], std::max(f[sub], g[mask & ~sub]));
        if (sub == 0)
          break;
      }
    }
    g = std::move(next);
  }
  return g[all];
}

struct Case {
  std::string ascii;
  Cell start;
  int range;
};

const std::vector<Case>& cases() {
  static const std::vector<Case> c = {
      {"..............\n", {0, 0}, 2},   {"..............\n", {5, 0}, 2},
      {"..............\n", {6, 0}, 1},   {"....#..\n.......\n", {0, 0}, 1},
      {"...#..\n......\n", {2, 1}, 2},   {"..#.\n....\n.#..\n", {0, 0}, 1},
      {"....\n.##.\n....\n", {0, 1}, 1}, {"...\n.#.\n...\n..#\n", {1, 0}, 1},
  };
  return c;
}

TEST(TeamLowerBound, NeverAboveTheExhaustiveOptimum) {
  int strictly_better = 0;
  for (const Case& c : cases()) {
    const map::GridMap m = map::GridMap::from_ascii(c.ascii);
    const sim::MapContext context(m, c.range);
    for (int agents = 1; agents <= 3; ++agents) {
      SCOPED_TRACE(c.ascii + std::to_string(agents) + " agents, range " + std::to_string(c.range));
      const double optimum = optimal_makespan(m, c.start, agents, c.range);
      const TeamBound b = team_makespan_lower_bound(context, c.start, agents);
      EXPECT_LE(b.bound, optimum + 1e-9);
      EXPECT_GE(b.bound, b.single);
      if (b.bound > b.single + 1e-9)
        ++strictly_better;
    }
  }
  // It does know the team: tighter than the any-team bound in 4 of these 24 cases (measured).
  EXPECT_GE(strictly_better, 4);
}

TEST(TeamLowerBound, OneAgentInACorridorFromTheMiddle) {
  // 1 x 14, range 2, start 5: cell 0 is seen from 2 (3 cells away), cell 13 from 11 (6 away).
  // Any walk sees both, so it is at least 3 + 9 = 12 (the nearer end first) = the optimum; the
  // any-team bound is 6.
  const map::GridMap m = map::GridMap::from_ascii("..............\n");
  const sim::MapContext context(m, 2);
  const TeamBound b = team_makespan_lower_bound(context, Cell{5, 0}, 1);
  EXPECT_DOUBLE_EQ(b.single, 6.0);
  EXPECT_DOUBLE_EQ(b.bound, 12.0);
  EXPECT_DOUBLE_EQ(optimal_makespan(m, Cell{5, 0}, 1, 2), 12.0);
  // Two agents: one each way, 6; the bound cannot exceed it.
  EXPECT_LE(team_makespan_lower_bound(context, Cell{5, 0}, 2).bound, 6.0 + 1e-9);
}

TEST(TeamLowerBound, EveryPlannerMakespanIsAtLeastTheBound) {
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const map::GridMap m = testutil::random_connected_map(14, 10, 0.2, seed + 900);
    const seg::RegionGraph g = testutil::tile_region_graph(m, 4);
    const Cell start = testutil::random_free_cell(m, seed);
    sim::SimConfig sc;
    sc.sensor_range_cells = 2 + static_cast<int>(seed % 3);
    const sim::MapContext context(m, sc.sensor_range_cells);
    for (int agents : {1, 2, 4}) {
      const TeamBound b = team_makespan_lower_bound(context, start, agents);
      for (const std::string name :
           {"frontier", "graph-frontier", "hungarian", "mtsp", "nearest"}) {
        const sim::EpisodeResult r =
            testutil::run_trial(name, PlannerConfig{}, m, &g, start, agents, seed, sc);
        EXPECT_LE(b.bound, r.makespan + 1e-9)
            << name << " " << testutil::describe(seed, m, start, agents);
      }
    }
  }
}

TEST(TeamLowerBound, BelowFullCoverageOnlyTheAnyTeamBoundHolds) {
  const map::GridMap m = map::GridMap::from_ascii("..............\n");
  const sim::MapContext context(m, 2);
  const TeamBound b = team_makespan_lower_bound(context, Cell{5, 0}, 1, 0.9);
  EXPECT_EQ(b.bound, b.single);
  EXPECT_EQ(b.best_k, 0);
  EXPECT_THROW(team_makespan_lower_bound(context, Cell{5, 0}, 0), ConfigError);
}

}  // namespace
}  // namespace magex::plan
