// SPDX-License-Identifier: MIT
#include "magex/plan/mtsp_planner.hpp"

#include <algorithm>

#include "magex/core/rng.hpp"
#include "magex/map/distance_field.hpp"

namespace magex::plan {

Capabilities MtspPlanner::capabilities() const {
  Capabilities c = GraphPlanner::capabilities();
  c.stochastic = true;  // the local search draws from the trial seed (deterministic given it)
  return c;
}

void MtspPlanner::reset(const Problem& problem) {
  GraphPlanner::reset(problem);
  events_ = 0;
  last_routes_ = {};
  previous_nodes_.clear();
}

void MtspPlanner::assign_nodes(const sim::World& world, std::span<const int> idle_agents,
                               const std::vector<int>& available, PlanResult& out) {
  const int m = world.num_agents();
  const int n = static_cast<int>(available.size());
  std::vector<char> is_idle(static_cast<std::size_t>(m), 0);
  for (int i : idle_agents)
    is_idle[static_cast<std::size_t>(i)] = 1;

  RoutingProblem rp;
  rp.num_agents = m;
  rp.num_nodes = n;
  rp.start_cost.assign(static_cast<std::size_t>(m), 0.0);
  rp.agent_to_node.assign(static_cast<std::size_t>(m) * static_cast<std::size_t>(n), 0.0);
  rp.node_to_node.assign(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), 0.0);
  const seg::RegionGraph& graph = tracker().graph();
  for (int u = 0; u < n; ++u) {
    for (int v = 0; v < n; ++v) {
      rp.node_to_node[static_cast<std::size_t>(u) * static_cast<std::size_t>(n) +
                      static_cast<std::size_t>(v)] =
          graph.distance(available[static_cast<std::size_t>(u)],
                         available[static_cast<std::size_t>(v)]);
    }
  }
  for (int a = 0; a < m; ++a) {
    const sim::AgentState& s = world.agent(a);
    // Where the agent will be free: its cell when idle, else its current target, reached after
    // the remaining path (committed, so it counts towards this agent's route cost).
    Cell from = s.position;
    if (!is_idle[static_cast<std::size_t>(a)] && s.target) {
      from = *s.target;
      rp.start_cost[static_cast<std::size_t>(a)] = world.distances().distance(from, s.position);
    }
    // Centre targets: from the centres' fields, which the map's store keeps for every episode
    // (path distances are exactly symmetric). Frontier targets: to each node's nearest
    // undetected cell from `from`; the legs between nodes stay centre to centre.
    for (int v = 0; v < n; ++v) {
      rp.agent_to_node[static_cast<std::size_t>(a) * static_cast<std::size_t>(n) +
                       static_cast<std::size_t>(v)] =
          node_distance(world, from, available[static_cast<std::size_t>(v)]);
    }
  }
  const std::uint64_t seed = mix_seed(problem().seed, {events_++});
  if (!config().mtsp_warm_start || previous_nodes_.size() != static_cast<std::size_t>(m)) {
    last_routes_ = solve_min_max_routes(rp, config().mtsp_iterations, seed);
  } else {
    // The previous routes over the nodes still in the instance, in their order.
    std::vector<int> index(static_cast<std::size_t>(graph.num_nodes()), -1);
    for (int v = 0; v < n; ++v)
      index[static_cast<std::size_t>(available[static_cast<std::size_t>(v)])] = v;
    std::vector<std::vector<int>> start(static_cast<std::size_t>(m));
    for (int a = 0; a < m; ++a) {
      for (int node : previous_nodes_[static_cast<std::size_t>(a)]) {
        int& v = index[static_cast<std::size_t>(node)];
        if (v >= 0)
          start[static_cast<std::size_t>(a)].push_back(v);
        v = -1;  // at most once
      }
    }
    Rng rng(seed);
    last_routes_ =
        improve_routes(rp, extend_routes(rp, std::move(start)), config().mtsp_iterations, rng);
  }
  if (config().mtsp_warm_start) {
    previous_nodes_.assign(static_cast<std::size_t>(m), {});
    for (int a = 0; a < m; ++a) {
      std::vector<int>& nodes = previous_nodes_[static_cast<std::size_t>(a)];
      const int own = is_idle[static_cast<std::size_t>(a)] ? -1 : target_node(world, a);
      if (own >= 0)
        nodes.push_back(own);
      for (int v : last_routes_.routes[static_cast<std::size_t>(a)])
        nodes.push_back(available[static_cast<std::size_t>(v)]);
    }
  }
  std::vector<int> agents(idle_agents.begin(), idle_agents.end());
  std::sort(agents.begin(), agents.end());
  for (int a : agents) {
    const std::vector<int>& route = last_routes_.routes[static_cast<std::size_t>(a)];
    if (!route.empty())
      assign(a, available[static_cast<std::size_t>(route.front())], out);
  }
}

}  // namespace magex::plan
