// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "magex/core/rng.hpp"

namespace magex::plan {

/// A min-max multi-agent routing instance with open paths: agent a starts where it is, having
/// already committed start_cost[a], and visits the nodes of its route in order, ending anywhere.
/// Every node must be visited by exactly one agent. Distances are finite and symmetric between
/// nodes.
struct RoutingProblem {
  int num_agents = 0;
  int num_nodes = 0;
  std::vector<double> start_cost;     ///< per agent, >= 0
  std::vector<double> agent_to_node;  ///< row-major num_agents x num_nodes
  std::vector<double> node_to_node;   ///< row-major num_nodes x num_nodes

  double from_agent(int agent, int node) const {
    return agent_to_node[static_cast<std::size_t>(agent) * static_cast<std::size_t>(num_nodes) +
                         static_cast<std::size_t>(node)];
  }
  double between(int a, int b) const {
    return node_to_node[static_cast<std::size_t>(a) * static_cast<std::size_t>(num_nodes) +
                        static_cast<std::size_t>(b)];
  }
};

/// Routes for every agent and their costs.
struct Routes {
  std::vector<std::vector<int>> routes;  ///< per agent, nodes in visiting order
  std::vector<double> cost;              ///< per agent: start_cost + length of its route
  double makespan = 0.0;                 ///< largest cost (0 with no agents)
  double total = 0.0;                    ///< sum of costs
};

/// start_cost[agent] plus the length of `route` walked from the agent's start.
double route_cost(const RoutingProblem& problem, int agent, std::span<const int> route);

/// Greedy min-max insertion: repeatedly takes the unrouted node whose cheapest insertion (least
/// resulting makespan, then least added length) is the most expensive, and inserts it there.
/// Deterministic; O(n^2 (n + m)) for n nodes and m agents. Precondition: num_agents >= 1 or no
/// nodes.
Routes construct_routes(const RoutingProblem& problem);

/// Routes that keep `routes` (indices into the problem's nodes, each at most once, one list per
/// agent) in their order and insert every node they leave out, in increasing index order, at its
/// cheapest position over all agents (least resulting makespan, then least added length, first
/// such agent and position). A warm start for improve_routes when the instance changed a little
/// since `routes` were found. Throws PlanningError when `routes` has the wrong size or repeats or
/// leaves the range of nodes.
Routes extend_routes(const RoutingProblem& problem, std::vector<std::vector<int>> routes);

/// Local search from `start`: `move_budget` random move attempts (relocate a node to its best
/// position in some route, exchange two nodes of different routes, reverse a segment of one route
/// (2-opt on an open path)), each kept only when it lowers (makespan, total) lexicographically.
/// Deterministic for a given Rng state; never returns worse than `start`.
Routes improve_routes(const RoutingProblem& problem, Routes start, int move_budget, Rng& rng);

/// construct_routes then improve_routes with Rng(seed).
Routes solve_min_max_routes(const RoutingProblem& problem, int move_budget, std::uint64_t seed);

}  // namespace magex::plan
