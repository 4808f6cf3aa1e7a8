// SPDX-License-Identifier: MIT
#include "magex/plan/min_max_routing.hpp"

#include <algorithm>
#include <limits>
#include <string>
#include <utility>

#include "magex/core/check.hpp"
#include "magex/core/error.hpp"

namespace magex::plan {
namespace {

// Relative tolerance for "strictly better", so rounding noise never counts as an improvement
// (and the search cannot cycle between equal solutions).
constexpr double kEpsilon = 1e-9;

void summarise(Routes& r) {
  r.makespan = 0.0;
  r.total = 0.0;
  for (double c : r.cost) {
    r.makespan = std::max(r.makespan, c);
    r.total += c;
  }
}

bool better(double makespan, double total, const Routes& than) {
  const double tol_m = kEpsilon * std::max(1.0, than.makespan);
  if (makespan < than.makespan - tol_m)
    return true;
  if (makespan > than.makespan + tol_m)
    return false;
  return total < than.total - kEpsilon * std::max(1.0, than.total);
}

// Calls visit(pos, delta) for every position 0..route.size() in order, delta the length added by
// inserting `node` before position `pos` of the agent's route: the same sums as insertion_delta,
// without a test per position.
template <typename Visit>
void for_each_insertion(const RoutingProblem& p, int agent, const std::vector<int>& route, int node,
                        Visit&& visit) {
  const std::size_t len = route.size();
  if (len == 0) {
    visit(std::size_t{0}, p.from_agent(agent, node));
    return;
  }
  visit(std::size_t{0},
        p.from_agent(agent, node) + p.between(node, route[0]) - p.from_agent(agent, route[0]));
  for (std::size_t pos = 1; pos < len; ++pos) {
    const int prev = route[pos - 1];
    const int next = route[pos];
    visit(pos, p.between(prev, node) + p.between(node, next) - p.between(prev, next));
  }
  visit(len, p.between(route[len - 1], node));
}

// The three largest route costs (with their agents) of a set of routes, so that the makespan
// with one or two routes changed is found in O(1). max is exact, so this equals the maximum taken
// over the other routes one by one.
struct Largest {
  double cost[3];
  int agent[3];
  explicit Largest(const Routes& r) {
    for (int k = 0; k < 3; ++k) {
      cost[k] = -std::numeric_limits<double>::infinity();
      agent[k] = -1;
    }
    for (std::size_t a = 0; a < r.cost.size(); ++a) {
      const double c = r.cost[a];
      int at = 3;
      while (at > 0 && !(c <= cost[at - 1]))
        --at;
      if (at == 3)
        continue;
      for (int k = 2; k > at; --k) {
        cost[k] = cost[k - 1];
        agent[k] = agent[k - 1];
      }
      cost[at] = c;
      agent[at] = static_cast<int>(a);
    }
  }
  // The largest cost among the agents other than a1 and a2 (-infinity when there is none).
  double other_than(int a1, int a2) const {
    for (int k = 0; k < 3; ++k) {
      if (agent[k] != a1 && agent[k] != a2)
        return cost[k];
    }
    return -std::numeric_limits<double>::infinity();
  }
};

// The makespan the routes would have if agent `changed` alone had cost `new_cost`.
double makespan_with(const Largest& l, int changed, double new_cost) {
  return std::max(new_cost, l.other_than(changed, changed));
}

double makespan_with(const Largest& l, int a1, double c1, int a2, double c2) {
  return std::max(std::max(c1, c2), l.other_than(a1, a2));
}

}  // namespace

double route_cost(const RoutingProblem& problem, int agent, std::span<const int> route) {
  double cost = problem.start_cost[static_cast<std::size_t>(agent)];
  for (std::size_t k = 0; k < route.size(); ++k) {
    cost += k == 0 ? problem.from_agent(agent, route[0]) : problem.between(route[k - 1], route[k]);
  }
  return cost;
}

// The greedy insertion below picks, for every unrouted node, the first (agent, position) pair
// minimising (key, delta) lexicographically, key = max(makespan, cost[agent] + delta). Within one
// agent's route the key only grows with delta, so that agent's best position is its first of
// least delta whatever the makespan: it is cached per (node, agent) and recomputed only for the
// route that changed. The pick is then the same comparison over the agents' cached bests, in
// agent order, so every choice is the one the full scan over all positions makes.
Routes construct_routes(const RoutingProblem& problem) {
  const int m = problem.num_agents;
  const int n = problem.num_nodes;
  MAGEX_CHECK(m >= 1 || n == 0);
  Routes r;
  r.routes.assign(static_cast<std::size_t>(m), {});
  r.cost.assign(problem.start_cost.begin(), problem.start_cost.end());
  summarise(r);
  std::vector<char> routed(static_cast<std::size_t>(n), 0);
  const auto um = static_cast<std::size_t>(m);
  std::vector<double> best_delta(static_cast<std::size_t>(n) * um);
  std::vector<std::size_t> best_pos(static_cast<std::size_t>(n) * um);
  const auto refresh = [&](int v, int a) {
    const std::vector<int>& route = r.routes[static_cast<std::size_t>(a)];
    double least = std::numeric_limits<double>::infinity();
    std::size_t at = 0;
    for_each_insertion(problem, a, route, v, [&](std::size_t pos, double delta) {
      const bool less = delta < least;  // the first least position
      least = less ? delta : least;
      at = less ? pos : at;
    });
    const std::size_t k = static_cast<std::size_t>(v) * um + static_cast<std::size_t>(a);
    best_delta[k] = least;
    best_pos[k] = at;
  };
  for (int v = 0; v < n; ++v) {
    for (int a = 0; a < m; ++a)
      refresh(v, a);
  }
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
      double best_d = std::numeric_limits<double>::infinity();
      int best_agent = -1;
      const std::size_t row = static_cast<std::size_t>(v) * um;
      for (int a = 0; a < m; ++a) {
        const double delta = best_delta[row + static_cast<std::size_t>(a)];
        const double key = std::max(r.makespan, r.cost[static_cast<std::size_t>(a)] + delta);
        // Evaluated without short-circuit branches: the outcome is data-dependent.
        const bool take = (key < best_key) | ((key == best_key) & (delta < best_d));
        best_key = take ? key : best_key;
        best_d = take ? delta : best_d;
        best_agent = take ? a : best_agent;
      }
      if (best_key > pick_key || (best_key == pick_key && best_d > pick_delta)) {
        pick_key = best_key;
        pick_delta = best_d;
        pick = v;
        pick_agent = best_agent;
        pick_pos = best_pos[row + static_cast<std::size_t>(best_agent)];
      }
    }
    MAGEX_CHECK(pick >= 0);
    std::vector<int>& route = r.routes[static_cast<std::size_t>(pick_agent)];
    route.insert(route.begin() + static_cast<std::ptrdiff_t>(pick_pos), pick);
    r.cost[static_cast<std::size_t>(pick_agent)] += pick_delta;
    routed[static_cast<std::size_t>(pick)] = 1;
    summarise(r);
    for (int v = 0; v < n; ++v) {
      if (!routed[static_cast<std::size_t>(v)])
        refresh(v, pick_agent);
    }
  }
  // Recompute from scratch so that costs carry no accumulated rounding.
  for (int a = 0; a < m; ++a) {
    r.cost[static_cast<std::size_t>(a)] =
        route_cost(problem, a, r.routes[static_cast<std::size_t>(a)]);
  }
  summarise(r);
  return r;
}

Routes extend_routes(const RoutingProblem& problem, std::vector<std::vector<int>> routes) {
  const int m = problem.num_agents;
  const int n = problem.num_nodes;
  if (routes.size() != static_cast<std::size_t>(m))
    throw PlanningError("warm-start routes: " + std::to_string(routes.size()) + " routes for " +
                        std::to_string(m) + " agents");
  std::vector<char> routed(static_cast<std::size_t>(n), 0);
  for (const std::vector<int>& route : routes) {
    for (int v : route) {
      if (v < 0 || v >= n || routed[static_cast<std::size_t>(v)])
        throw PlanningError("warm-start routes: node " + std::to_string(v) +
                            " is out of range or repeated");
      routed[static_cast<std::size_t>(v)] = 1;
    }
  }
  Routes r;
  r.routes = std::move(routes);
  r.cost.resize(static_cast<std::size_t>(m));
  for (int a = 0; a < m; ++a)
    r.cost[static_cast<std::size_t>(a)] =
        route_cost(problem, a, r.routes[static_cast<std::size_t>(a)]);
  summarise(r);
  for (int v = 0; v < n; ++v) {
    if (routed[static_cast<std::size_t>(v)])
      continue;
    MAGEX_CHECK(m >= 1);
    double best_key = std::numeric_limits<double>::infinity();
    double best_delta = std::numeric_limits<double>::infinity();
    int best_agent = -1;
    std::size_t best_pos = 0;
    for (int a = 0; a < m; ++a) {
      for_each_insertion(
          problem, a, r.routes[static_cast<std::size_t>(a)], v, [&](std::size_t pos, double delta) {
            const double key = std::max(r.makespan, r.cost[static_cast<std::size_t>(a)] + delta);
            if (key < best_key || (key == best_key && delta < best_delta)) {
              best_key = key;
              best_delta = delta;
              best_agent = a;
              best_pos = pos;
            }
          });
    }
    std::vector<int>& route = r.routes[static_cast<std::size_t>(best_agent)];
    route.insert(route.begin() + static_cast<std::ptrdiff_t>(best_pos), v);
    r.cost[static_cast<std::size_t>(best_agent)] = route_cost(problem, best_agent, route);
    summarise(r);
  }
  return r;
}

Routes improve_routes(const RoutingProblem& problem, Routes r, int move_budget, Rng& rng) {
  const int m = problem.num_agents;
  if (m == 0 || problem.num_nodes == 0)
    return r;
  std::vector<int> scratch_a;
  std::vector<int> scratch_b;
  Largest largest(r);
  // Every change of r goes through here, so `largest` always describes r.
  const auto summarise_r = [&] {
    summarise(r);
    largest = Largest(r);
  };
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
    const double makespan = makespan_with(largest, a, cost_a, b, cost_b);
    const double total = r.total - r.cost[static_cast<std::size_t>(a)] -
                         r.cost[static_cast<std::size_t>(b)] + cost_a + cost_b;
    if (better(makespan, total, r)) {
      r.routes[static_cast<std::size_t>(a)] = std::move(scratch_a);
      r.routes[static_cast<std::size_t>(b)] = std::move(scratch_b);
      r.cost[static_cast<std::size_t>(a)] = cost_a;
      r.cost[static_cast<std::size_t>(b)] = cost_b;
      summarise_r();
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
      summarise_r();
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
        // What does not depend on the position, with the rounding of the full expressions:
        // makespan = max(cost_b, the other costs), total = prefix + cost_b evaluated left to
        // right as r.total - cost[a] (- cost[b] + cost_a) + cost_b.
        const double others =
            a == b ? largest.other_than(a, a) : std::max(cost_a, largest.other_than(a, b));
        const double prefix = a == b ? r.total - r.cost[static_cast<std::size_t>(a)]
                                     : r.total - r.cost[static_cast<std::size_t>(a)] -
                                           r.cost[static_cast<std::size_t>(b)] + cost_a;
        for_each_insertion(problem, b, base, node, [&](std::size_t pos, double delta) {
          const double cost_b = base_cost + delta;
          const double makespan = std::max(cost_b, others);
          const double total = prefix + cost_b;
          const bool take = (best_b < 0) | (makespan < best_makespan) |
                            ((makespan == best_makespan) & (total < best_total));
          best_b = take ? b : best_b;
          best_pos = take ? pos : best_pos;
          best_makespan = take ? makespan : best_makespan;
          best_total = take ? total : best_total;
        });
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
      summarise_r();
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
      const double makespan = makespan_with(largest, a, cost_a);
      const double total = r.total - r.cost[static_cast<std::size_t>(a)] + cost_a;
      if (better(makespan, total, r)) {
        r.routes[static_cast<std::size_t>(a)] = std::move(scratch_a);
        r.cost[static_cast<std::size_t>(a)] = cost_a;
        summarise_r();
      }
    }
  }
  return better(r.makespan, r.total, best) ? r : best;
}

Routes solve_min_max_routes(const RoutingProblem& problem, int move_budget, std::uint64_t seed) {
  Rng rng(seed);
  return improve_routes(problem, construct_routes(problem), move_budget, rng);
}

}  // namespace magex::plan
