// SPDX-License-Identifier: MIT
// The min-max routing heuristics as the library implemented them before their incremental
// bookkeeping (a full scan of every insertion position, the makespan recomputed over all routes
// for every candidate), kept verbatim so that tests can check the library's routes and costs bit
// for bit against them on random instances.
#pragma once

#include <algorithm>
#include <limits>
#include <utility>
#include <vector>

#include "magex/core/check.hpp"
#include "magex/core/rng.hpp"
#include "magex/plan/min_max_routing.hpp"

namespace magex::plan::reference {

// Relative tolerance for "strictly better", so rounding noise never counts as an improvement
// (and the search cannot cycle between equal solutions).
inline constexpr double kEpsilon = 1e-9;

inline void summarise(Routes& r) {
  r.makespan = 0.0;
  r.total = 0.0;
  for (double c : r.cost) {
    r.makespan = std::max(r.makespan, c);
    r.total += c;
  }
}

inline bool better(double makespan, double total, const Routes& than) {
  const double tol_m = kEpsilon * std::max(1.0, than.makespan);
  if (makespan < than.makespan - tol_m)
    return true;
  if (makespan > than.makespan + tol_m)
    return false;
  return total < than.total - kEpsilon * std::max(1.0, than.total);
}

// Length added by inserting `node` before position `pos` of the agent's route.
inline double insertion_delta(const RoutingProblem& p, int agent, const std::vector<int>& route,
                              std::size_t pos, int node) {
  const double in = pos == 0 ? p.from_agent(agent, node) : p.between(route[pos - 1], node);
  if (pos == route.size())
    return in;
  const int next = route[pos];
  const double old = pos == 0 ? p.from_agent(agent, next) : p.between(route[pos - 1], next);
  return in + p.between(node, next) - old;
}

// The makespan the routes would have if agent `changed` alone had cost `new_cost`.
inline double makespan_with(const Routes& r, int changed, double new_cost) {
  double m = new_cost;
  for (std::size_t a = 0; a < r.cost.size(); ++a) {
    if (static_cast<int>(a) != changed)
      m = std::max(m, r.cost[a]);
  }
  return m;
}

inline double makespan_with(const Routes& r, int a1, double c1, int a2, double c2) {
  double m = std::max(c1, c2);
  for (std::size_t a = 0; a < r.cost.size(); ++a) {
    if (static_cast<int>(a) != a1 && static_cast<int>(a) != a2)
      m = std::max(m, r.cost[a]);
  }
  return m;
}

// route_cost is the library's (unchanged): plan::route_cost.

inline Routes construct_routes(const RoutingProblem& problem) {
  const int m = problem.num_agents;
  const int n = problem.num_nodes;
  MAGEX_CHECK(m >= 1 || n == 0);
  Routes r;
  r.routes.assign(static_cast<std::size_t>(m), {});
  r.cost.assign(problem.start_cost.begin(), problem.start_cost.end());
  summarise(r);
  std::vector<char> routed(static_cast<std::size_t>(n), 0);
  for (int step = 0; step < n; ++step) {
    // For each unrouted node its cheapest insertion; take the node whose cheapest is dearest.
    int pick = -1;
    int pick_agent = -1;
    std::size_t pick_pos = 0;
    double pick_key = -1.0;
    double pick_delta = 0.0;
    for (int v = 0; v < n; ++v) {
      if (routed[static_cast<std::size_t>(v)])
        continue;
      double best_key = std::numeric_limits<double>::infinity();
      double best_delta = std::numeric_limits<double>::infinity();
      int best_agent = -1;
      std::size_t best_pos = 0;
      for (int a = 0; a < m; ++a) {
        const std::vector<int>& route = r.routes[static_cast<std::size_t>(a)];
        for (std::size_t pos = 0; pos <= route.size(); ++pos) {
          const double delta = insertion_delta(problem, a, route, pos, v);
          const double key = std::max(r.makespan, r.cost[static_cast<std::size_t>(a)] + delta);
          if (key < best_key || (key == best_key && delta < best_delta)) {
            best_key = key;
            best_delta = delta;
            best_agent = a;
            best_pos = pos;
          }
        }
      }
      if (best_key > pick_key || (best_key == pick_key && best_delta > pick_delta)) {
        pick_key = best_key;
        pick_delta = best_delta;
        pick = v;
        pick_agent = best_agent;
        pick_pos = best_pos;
      }
    }
    MAGEX_CHECK(pick >= 0);
    std::vector<int>& route = r.routes[static_cast<std::size_t>(pick_agent)];
    route.insert(route.begin() + static_cast<std::ptrdiff_t>(pick_pos), pick);
    r.cost[static_cast<std::size_t>(pick_agent)] += pick_delta;
    routed[static_cast<std::size_t>(pick)] = 1;
    summarise(r);
  }
  // Recompute from scratch so that costs carry no accumulated rounding.
  for (int a = 0; a < m; ++a) {
    r.cost[static_cast<std::size_t>(a)] =
        route_cost(problem, a, r.routes[static_cast<std::size_t>(a)]);
  }
  summarise(r);
  return r;
}

inline Routes improve_routes(const RoutingProblem& problem, Routes r, int move_budget, Rng& rng) {
  const int m = problem.num_agents;
  if (m == 0 || problem.num_nodes == 0)
    return r;
  std::vector<int> scratch_a;
  std::vector<int> scratch_b;
  // Two different routes, drawn uniformly (a first, then b among the others).
  const auto two_routes = [&] {
    const auto a = static_cast<int>(rng.uniform_index(static_cast<std::uint64_t>(m)));
    auto b = static_cast<int>(rng.uniform_index(static_cast<std::uint64_t>(m - 1)));
    if (b >= a)
      ++b;
    return std::pair<int, int>{a, b};
  };
  // Routes a and b become scratch_a and scratch_b when that improves (makespan, total).
  const auto accept_pair_if_better = [&](int a, int b) {
    const double cost_a = route_cost(problem, a, scratch_a);
    const double cost_b = route_cost(problem, b, scratch_b);
    const double makespan = makespan_with(r, a, cost_a, b, cost_b);
    const double total = r.total - r.cost[static_cast<std::size_t>(a)] -
                         r.cost[static_cast<std::size_t>(b)] + cost_a + cost_b;
    if (better(makespan, total, r)) {
      r.routes[static_cast<std::size_t>(a)] = std::move(scratch_a);
      r.routes[static_cast<std::size_t>(b)] = std::move(scratch_b);
      r.cost[static_cast<std::size_t>(a)] = cost_a;
      r.cost[static_cast<std::size_t>(b)] = cost_b;
      summarise(r);
    }
  };
  // Iterated local search: after `patience` attempts without improvement the search restarts
  // from the best routes with two random relocations (a kick), so it can leave local optima that
  // no single move escapes; the best routes seen are returned.
  Routes best = r;
  const int patience = std::max(50, 10 * problem.num_nodes);
  int since_improvement = 0;
  double last_makespan = r.makespan;
  double last_total = r.total;
  for (int it = 0; it < move_budget; ++it) {
    if (r.makespan != last_makespan || r.total != last_total) {
      last_makespan = r.makespan;
      last_total = r.total;
      since_improvement = 0;
      if (better(r.makespan, r.total, best))
        best = r;
    } else if (++since_improvement > patience) {
      since_improvement = 0;
      r = best;
      for (int kick = 0; kick < 2; ++kick) {
        const auto a = static_cast<int>(rng.uniform_index(static_cast<std::uint64_t>(m)));
        std::vector<int>& ra = r.routes[static_cast<std::size_t>(a)];
        if (ra.empty())
          continue;
        const std::size_t i = rng.uniform_index(ra.size());
        const int node = ra[i];
        ra.erase(ra.begin() + static_cast<std::ptrdiff_t>(i));
        const auto b = static_cast<int>(rng.uniform_index(static_cast<std::uint64_t>(m)));
        std::vector<int>& rb = r.routes[static_cast<std::size_t>(b)];
        rb.insert(rb.begin() + static_cast<std::ptrdiff_t>(rng.uniform_index(rb.size() + 1)), node);
      }
      for (int k = 0; k < m; ++k) {
        r.cost[static_cast<std::size_t>(k)] =
            route_cost(problem, k, r.routes[static_cast<std::size_t>(k)]);
      }
      summarise(r);
      last_makespan = r.makespan;
      last_total = r.total;
    }
    const std::uint64_t move = rng.uniform_index(4);
    if (move == 0) {
      // Relocate: a random node to its best position over every route (its own included).
      const auto a = static_cast<int>(rng.uniform_index(static_cast<std::uint64_t>(m)));
      const std::vector<int>& ra = r.routes[static_cast<std::size_t>(a)];
      if (ra.empty())
        continue;
      const std::size_t i = rng.uniform_index(ra.size());
      const int node = ra[i];
      scratch_a = ra;
      scratch_a.erase(scratch_a.begin() + static_cast<std::ptrdiff_t>(i));
      const double cost_a = route_cost(problem, a, scratch_a);
      int best_b = -1;
      std::size_t best_pos = 0;
      double best_makespan = 0.0;
      double best_total = 0.0;
      for (int b = 0; b < m; ++b) {
        const std::vector<int>& base = a == b ? scratch_a : r.routes[static_cast<std::size_t>(b)];
        const double base_cost = a == b ? cost_a : r.cost[static_cast<std::size_t>(b)];
        for (std::size_t pos = 0; pos <= base.size(); ++pos) {
          const double cost_b = base_cost + insertion_delta(problem, b, base, pos, node);
          double makespan = 0.0;
          double total = 0.0;
          if (a == b) {
            makespan = makespan_with(r, a, cost_b);
            total = r.total - r.cost[static_cast<std::size_t>(a)] + cost_b;
          } else {
            makespan = makespan_with(r, a, cost_a, b, cost_b);
            total = r.total - r.cost[static_cast<std::size_t>(a)] -
                    r.cost[static_cast<std::size_t>(b)] + cost_a + cost_b;
          }
          if (best_b < 0 || makespan < best_makespan ||
              (makespan == best_makespan && total < best_total)) {
            best_b = b;
            best_pos = pos;
            best_makespan = makespan;
            best_total = total;
          }
        }
      }
      if (!better(best_makespan, best_total, r))
        continue;
      if (best_b == a) {
        scratch_a.insert(scratch_a.begin() + static_cast<std::ptrdiff_t>(best_pos), node);
        r.routes[static_cast<std::size_t>(a)] = scratch_a;
      } else {
        std::vector<int>& rb = r.routes[static_cast<std::size_t>(best_b)];
        rb.insert(rb.begin() + static_cast<std::ptrdiff_t>(best_pos), node);
        r.routes[static_cast<std::size_t>(a)] = scratch_a;
        r.cost[static_cast<std::size_t>(best_b)] = route_cost(problem, best_b, rb);
      }
      r.cost[static_cast<std::size_t>(a)] =
          route_cost(problem, a, r.routes[static_cast<std::size_t>(a)]);
      summarise(r);
    } else if (move == 1) {
      // Exchange: swap two nodes of two different routes.
      if (m < 2)
        continue;
      const auto [a, b] = two_routes();
      const std::vector<int>& ra = r.routes[static_cast<std::size_t>(a)];
      const std::vector<int>& rb = r.routes[static_cast<std::size_t>(b)];
      if (ra.empty() || rb.empty())
        continue;
      const std::size_t i = rng.uniform_index(ra.size());
      const std::size_t j = rng.uniform_index(rb.size());
      scratch_a = ra;
      scratch_b = rb;
      std::swap(scratch_a[i], scratch_b[j]);
      accept_pair_if_better(a, b);
    } else if (move == 3) {
      // 2-opt* between two routes: swap their tails (a[i..] with b[j..]).
      if (m < 2)
        continue;
      const auto [a, b] = two_routes();
      const std::vector<int>& ra = r.routes[static_cast<std::size_t>(a)];
      const std::vector<int>& rb = r.routes[static_cast<std::size_t>(b)];
      if (ra.empty() && rb.empty())
        continue;
      const std::size_t i = rng.uniform_index(ra.size() + 1);
      const std::size_t j = rng.uniform_index(rb.size() + 1);
      if (i == ra.size() && j == rb.size())
        continue;
      scratch_a.assign(ra.begin(), ra.begin() + static_cast<std::ptrdiff_t>(i));
      scratch_a.insert(scratch_a.end(), rb.begin() + static_cast<std::ptrdiff_t>(j), rb.end());
      scratch_b.assign(rb.begin(), rb.begin() + static_cast<std::ptrdiff_t>(j));
      scratch_b.insert(scratch_b.end(), ra.begin() + static_cast<std::ptrdiff_t>(i), ra.end());
      accept_pair_if_better(a, b);
    } else {
      // 2-opt on an open path: reverse route[i..j]; with j the last node this re-orders the tail.
      const auto a = static_cast<int>(rng.uniform_index(static_cast<std::uint64_t>(m)));
      const std::vector<int>& ra = r.routes[static_cast<std::size_t>(a)];
      if (ra.size() < 2)
        continue;
      std::size_t i = rng.uniform_index(ra.size());
      std::size_t j = rng.uniform_index(ra.size() - 1);
      if (j >= i)
        ++j;
      if (i > j)
        std::swap(i, j);
      scratch_a = ra;
      std::reverse(scratch_a.begin() + static_cast<std::ptrdiff_t>(i),
                   scratch_a.begin() + static_cast<std::ptrdiff_t>(j) + 1);
      const double cost_a = route_cost(problem, a, scratch_a);
      const double makespan = makespan_with(r, a, cost_a);
      const double total = r.total - r.cost[static_cast<std::size_t>(a)] + cost_a;
      if (better(makespan, total, r)) {
        r.routes[static_cast<std::size_t>(a)] = std::move(scratch_a);
        r.cost[static_cast<std::size_t>(a)] = cost_a;
        summarise(r);
      }
    }
  }
  return better(r.makespan, r.total, best) ? r : best;
}

inline Routes solve_min_max_routes(const RoutingProblem& problem, int move_budget,
                                   std::uint64_t seed) {
  Rng rng(seed);
  return reference::improve_routes(problem, reference::construct_routes(problem), move_budget, rng);
}

}  // namespace magex::plan::reference
