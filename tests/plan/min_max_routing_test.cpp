// SPDX-License-Identifier: MIT
#include "magex/plan/min_max_routing.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "magex/core/error.hpp"
#include "magex/core/rng.hpp"
#include "magex/map/distance_field.hpp"
#include "reference_min_max_routing.hpp"

namespace magex::plan {
namespace {

// Agents and nodes at random points of the plane; Euclidean distances (a metric, as on a map).
RoutingProblem random_problem(int agents, int nodes, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<double> ax, ay, nx, ny;
  for (int a = 0; a < agents; ++a) {
    ax.push_back(rng.uniform(0, 100));
    ay.push_back(rng.uniform(0, 100));
  }
  for (int v = 0; v < nodes; ++v) {
    nx.push_back(rng.uniform(0, 100));
    ny.push_back(rng.uniform(0, 100));
  }
  RoutingProblem p;
  p.num_agents = agents;
  p.num_nodes = nodes;
  for (int a = 0; a < agents; ++a)
    p.start_cost.push_back(rng.uniform(0, 20));
  for (int a = 0; a < agents; ++a) {
    for (int v = 0; v < nodes; ++v) {
      p.agent_to_node.push_back(std::hypot(ax[a] - nx[v], ay[a] - ny[v]));
    }
  }
  for (int u = 0; u < nodes; ++u) {
    for (int v = 0; v < nodes; ++v)
      p.node_to_node.push_back(std::hypot(nx[u] - nx[v], ny[u] - ny[v]));
  }
  return p;
}

void expect_valid(const RoutingProblem& p, const Routes& r) {
  ASSERT_EQ(r.routes.size(), static_cast<std::size_t>(p.num_agents));
  std::vector<int> seen(static_cast<std::size_t>(p.num_nodes), 0);
  double makespan = 0.0;
  double total = 0.0;
  for (int a = 0; a < p.num_agents; ++a) {
    for (int v : r.routes[static_cast<std::size_t>(a)]) {
      ASSERT_GE(v, 0);
      ASSERT_LT(v, p.num_nodes);
      ++seen[static_cast<std::size_t>(v)];
    }
    const double c = route_cost(p, a, r.routes[static_cast<std::size_t>(a)]);
    EXPECT_NEAR(r.cost[static_cast<std::size_t>(a)], c, 1e-6);
    makespan = std::max(makespan, c);
    total += c;
  }
  for (int v = 0; v < p.num_nodes; ++v)
    EXPECT_EQ(seen[static_cast<std::size_t>(v)], 1) << v;
  EXPECT_NEAR(r.makespan, makespan, 1e-6);
  EXPECT_NEAR(r.total, total, 1e-6);
}

// The optimal makespan by enumerating every ordered split of the nodes among the agents.
double brute_force_makespan(const RoutingProblem& p) {
  std::vector<int> perm(static_cast<std::size_t>(p.num_nodes));
  for (int v = 0; v < p.num_nodes; ++v)
    perm[static_cast<std::size_t>(v)] = v;
  double best = std::numeric_limits<double>::infinity();
  do {
    // Cut the permutation into num_agents consecutive pieces: each cut point in [0, n].
    std::vector<int> cuts(static_cast<std::size_t>(p.num_agents - 1), 0);
    std::function<void(int, int)> go = [&](int k, int from) {
      if (k == p.num_agents - 1) {
        double m = 0.0;
        int begin = 0;
        for (int a = 0; a < p.num_agents; ++a) {
          const int end = a + 1 < p.num_agents ? cuts[static_cast<std::size_t>(a)] : p.num_nodes;
          m = std::max(m, route_cost(p, a,
                                     std::span<const int>(perm.data() + begin,
                                                          static_cast<std::size_t>(end - begin))));
          begin = end;
        }
        best = std::min(best, m);
        return;
      }
      for (int c = from; c <= p.num_nodes; ++c) {
        cuts[static_cast<std::size_t>(k)] = c;
        go(k + 1, c);
      }
    };
    go(0, 0);
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

TEST(MinMaxRouting, RouteCostWalksFromTheStart) {
  RoutingProblem p;
  p.num_agents = 1;
  p.num_nodes = 2;
  p.start_cost = {3.0};
  p.agent_to_node = {1.0, 5.0};
  p.node_to_node = {0.0, 2.0, 2.0, 0.0};
  const std::vector<int> forward = {0, 1};
  const std::vector<int> backward = {1, 0};
  EXPECT_DOUBLE_EQ(route_cost(p, 0, forward), 6.0);
  EXPECT_DOUBLE_EQ(route_cost(p, 0, backward), 10.0);
  EXPECT_DOUBLE_EQ(route_cost(p, 0, {}), 3.0);
}

TEST(MinMaxRouting, ConstructionAndSearchGiveValidRoutes) {
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    const int agents = 1 + static_cast<int>(seed % 5);
    const int nodes = static_cast<int>(seed % 17);
    const RoutingProblem p = random_problem(agents, nodes, seed);
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Routes built = construct_routes(p);
    expect_valid(p, built);
    Rng rng(seed);
    const Routes improved = improve_routes(p, built, 500, rng);
    expect_valid(p, improved);
    EXPECT_LE(improved.makespan, built.makespan + 1e-9);
  }
}

TEST(MinMaxRouting, LocalSearchImprovesSomeConstructions) {
  int improved_count = 0;
  for (std::uint64_t seed = 100; seed < 130; ++seed) {
    const RoutingProblem p = random_problem(3, 14, seed);
    const Routes built = construct_routes(p);
    const Routes solved = solve_min_max_routes(p, 2000, seed);
    if (solved.makespan < built.makespan - 1e-9 || solved.total < built.total - 1e-9) {
      ++improved_count;
    }
  }
  EXPECT_GT(improved_count, 0);
}

TEST(MinMaxRouting, FindsTheOptimumOnSmallInstances) {
  int optimal = 0;
  int cases = 0;
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    const int agents = 1 + static_cast<int>(seed % 2);
    const int nodes = 2 + static_cast<int>(seed % 4);
    const RoutingProblem p = random_problem(agents, nodes, 1000 + seed);
    const double best = brute_force_makespan(p);
    const Routes r = solve_min_max_routes(p, 2000, seed);
    EXPECT_GE(r.makespan, best - 1e-9) << "seed " << seed;  // the brute force is optimal
    EXPECT_LE(r.makespan, 1.05 * best + 1e-9) << "seed " << seed;
    ++cases;
    if (r.makespan <= best + 1e-9)
      ++optimal;
  }
  EXPECT_EQ(optimal, cases);
}

TEST(MinMaxRouting, SplitsTwoClustersBetweenTwoAgents) {
  // Agents at 0 on a line; nodes at -10, -11, -12 and +10, +11, +12: one agent each way.
  const std::vector<double> pos = {-10, -11, -12, 10, 11, 12};
  RoutingProblem p;
  p.num_agents = 2;
  p.num_nodes = 6;
  p.start_cost = {0.0, 0.0};
  for (int a = 0; a < 2; ++a) {
    for (double x : pos)
      p.agent_to_node.push_back(std::abs(x));
  }
  for (double x : pos) {
    for (double y : pos)
      p.node_to_node.push_back(std::abs(x - y));
  }
  const Routes r = solve_min_max_routes(p, 2000, 7);
  EXPECT_DOUBLE_EQ(r.makespan, 12.0);
  EXPECT_EQ(r.routes[0].size(), 3u);
  EXPECT_EQ(r.routes[1].size(), 3u);
}

TEST(MinMaxRouting, ExtendRoutesKeepsTheGivenRoutesAndInsertsTheRest) {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const RoutingProblem p = random_problem(3, 8, seed);
    const std::vector<std::vector<int>> given = {{2, 0}, {5}, {}};
    const Routes r = extend_routes(p, given);
    expect_valid(p, r);
    // The given nodes stay on their agents, in their order.
    for (std::size_t a = 0; a < given.size(); ++a) {
      std::vector<int> kept;
      for (int v : r.routes[a]) {
        if (v == 0 || v == 2 || v == 5)
          kept.push_back(v);
      }
      EXPECT_EQ(kept, given[a]) << "seed " << seed << " agent " << a;
    }
    // The first node left out (1) goes where (makespan, added length) is least: brute force.
    std::vector<std::vector<int>> one = given;
    double best_key = std::numeric_limits<double>::infinity();
    double best_delta = 0.0;
    std::vector<std::vector<int>> best;
    for (std::size_t a = 0; a < one.size(); ++a) {
      for (std::size_t pos = 0; pos <= one[a].size(); ++pos) {
        std::vector<std::vector<int>> trial = one;
        trial[a].insert(trial[a].begin() + static_cast<std::ptrdiff_t>(pos), 1);
        double makespan = 0.0;
        for (std::size_t b = 0; b < trial.size(); ++b)
          makespan = std::max(makespan, route_cost(p, static_cast<int>(b), trial[b]));
        const double delta = route_cost(p, static_cast<int>(a), trial[a]) -
                             route_cost(p, static_cast<int>(a), one[a]);
        if (makespan < best_key - 1e-9 ||
            (std::abs(makespan - best_key) <= 1e-9 && delta < best_delta - 1e-9)) {
          best_key = makespan;
          best_delta = delta;
          best = trial;
        }
      }
    }
    // The later insertions do not move node 1 relative to 0, 2 and 5: compare restricted routes.
    for (std::size_t a = 0; a < given.size(); ++a) {
      std::vector<int> restricted;
      for (int v : r.routes[a]) {
        if (v == 0 || v == 1 || v == 2 || v == 5)
          restricted.push_back(v);
      }
      EXPECT_EQ(restricted, best[a]) << "seed " << seed << " agent " << a;
    }
  }
  // Routes that already hold every node come back unchanged, with their costs.
  const RoutingProblem p = random_problem(2, 3, 5);
  const Routes full = extend_routes(p, {{2}, {0, 1}});
  EXPECT_EQ(full.routes, (std::vector<std::vector<int>>{{2}, {0, 1}}));
  EXPECT_DOUBLE_EQ(full.cost[1], route_cost(p, 1, std::vector<int>{0, 1}));
  EXPECT_THROW(extend_routes(p, {{2}, {2}}), PlanningError);
  EXPECT_THROW(extend_routes(p, {{3}, {}}), PlanningError);
  EXPECT_THROW(extend_routes(p, {{0}}), PlanningError);
}

TEST(MinMaxRouting, IsDeterministicForASeed) {
  const RoutingProblem p = random_problem(4, 25, 99);
  const Routes a = solve_min_max_routes(p, 1000, 5);
  const Routes b = solve_min_max_routes(p, 1000, 5);
  EXPECT_EQ(a.routes, b.routes);
  EXPECT_EQ(a.makespan, b.makespan);
}

TEST(MinMaxRouting, CommittedStartCostCounts) {
  // Agent 0 is busy for 100 more: the only node goes to agent 1 although it is farther.
  RoutingProblem p;
  p.num_agents = 2;
  p.num_nodes = 1;
  p.start_cost = {100.0, 0.0};
  p.agent_to_node = {1.0, 20.0};
  p.node_to_node = {0.0};
  const Routes r = solve_min_max_routes(p, 100, 1);
  EXPECT_TRUE(r.routes[0].empty());
  EXPECT_EQ(r.routes[1], (std::vector<int>{0}));
  EXPECT_DOUBLE_EQ(r.makespan, 100.0);
}

// Agents and nodes on a small integer grid with octile distances: many exactly equal costs, so
// every tie-breaking rule of the heuristics is exercised.
RoutingProblem tied_problem(int agents, int nodes, std::uint64_t seed) {
  Rng rng(seed);
  const auto point = [&] {
    return Cell{static_cast<int>(rng.uniform_int(0, 6)), static_cast<int>(rng.uniform_int(0, 6))};
  };
  std::vector<Cell> a(static_cast<std::size_t>(agents));
  std::vector<Cell> v(static_cast<std::size_t>(nodes));
  for (Cell& c : a)
    c = point();
  for (Cell& c : v)
    c = point();
  const auto octile = [](Cell p, Cell q) {
    const int dx = std::abs(p.x - q.x);
    const int dy = std::abs(p.y - q.y);
    return map::StepCount{std::max(dx, dy) - std::min(dx, dy), std::min(dx, dy)}.value();
  };
  RoutingProblem p;
  p.num_agents = agents;
  p.num_nodes = nodes;
  for (int k = 0; k < agents; ++k)
    p.start_cost.push_back(rng.bernoulli(0.5) ? 0.0 : static_cast<double>(rng.uniform_int(1, 5)));
  for (const Cell& x : a) {
    for (const Cell& y : v)
      p.agent_to_node.push_back(octile(x, y));
  }
  for (const Cell& x : v) {
    for (const Cell& y : v)
      p.node_to_node.push_back(octile(x, y));
  }
  return p;
}

void expect_identical(const Routes& got, const Routes& want, const std::string& what) {
  ASSERT_EQ(got.routes, want.routes) << what;
  ASSERT_EQ(got.cost, want.cost) << what;  // bit for bit
  ASSERT_EQ(got.makespan, want.makespan) << what;
  ASSERT_EQ(got.total, want.total) << what;
}

// The incremental bookkeeping (cached best insertions, the three largest costs) makes exactly the
// choices of the full scans it replaces.
TEST(MinMaxRouting, EqualsTheReferenceHeuristicsBitForBit) {
  for (std::uint64_t seed = 0; seed < 80; ++seed) {
    Rng rng(seed);
    const int agents = static_cast<int>(rng.uniform_int(1, 10));
    const int nodes = static_cast<int>(rng.uniform_int(0, 40));
    const RoutingProblem p =
        seed % 2 == 0 ? random_problem(agents, nodes, seed) : tied_problem(agents, nodes, seed);
    const std::string what = "seed " + std::to_string(seed) + ", " + std::to_string(agents) +
                             " agents, " + std::to_string(nodes) + " nodes";
    const Routes start = construct_routes(p);
    expect_identical(start, reference::construct_routes(p), what + ", construction");
    Rng ra(seed + 1);
    Rng rb(seed + 1);
    expect_identical(improve_routes(p, start, 600, ra),
                     reference::improve_routes(p, start, 600, rb), what + ", local search");
    EXPECT_EQ(ra.next_u64(), rb.next_u64()) << what << ": the same draws";
    expect_identical(solve_min_max_routes(p, 300, seed),
                     reference::solve_min_max_routes(p, 300, seed), what + ", solve");
  }
}

}  // namespace
}  // namespace magex::plan
