// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "magex/plan/graph_planner.hpp"
#include "magex/plan/min_max_routing.hpp"

namespace magex::plan {

/// A stronger graph reference than the paper's baselines: min-max multi-agent routing (the
/// min-max multiple TSP with open paths; e.g. Frederickson, Hecht and Kim 1978, "Approximation
/// algorithms for some routing problems", SIAM J. Computing 7(2), and the local-search moves of
/// Lin and Kernighan's school: relocate, exchange, 2-opt) over the unexplored nodes, replanned at
/// every decision event as nodes become explored.
///
/// At each decision event every agent gets an open route from where it will be free: an idle
/// agent from its cell (cost 0), a busy agent from its current target with the remaining path
/// distance as committed cost (an unexplored node it heads for is fixed as its first node and
/// removed from the instance). Routes are built by solve_min_max_routes with
/// mtsp_iterations moves, seeded by (trial seed, decision event), so a trial is deterministic.
/// Each idle agent then takes the first node of its route; an idle agent with an empty route
/// waits (adding it to some route would not shorten the longest). Clean-up and replanning as in
/// GraphPlanner. With mtsp_warm_start the search starts from the previous event's routes
/// (extend_routes) instead of construct_routes, so a partition of the building is kept until a
/// move improves on it.
class MtspPlanner final : public GraphPlanner {
 public:
  using GraphPlanner::GraphPlanner;
  std::string name() const override { return "mtsp"; }
  std::unique_ptr<Planner> clone() const override {
    return std::unique_ptr<Planner>(new MtspPlanner(*this));
  }
  Capabilities capabilities() const override;
  void reset(const Problem& problem) override;
  /// The routes of the last decision event (for tests and pictures).
  const Routes& last_routes() const { return last_routes_; }

 protected:
  void assign_nodes(const sim::World& world, std::span<const int> idle_agents,
                    const std::vector<int>& available, PlanResult& out) override;

 private:
  std::uint64_t events_ = 0;
  Routes last_routes_;
  // mtsp_warm_start: per agent, the graph nodes of its last route (a busy agent's own node
  // first), the start of the next search.
  std::vector<std::vector<int>> previous_nodes_;
};

}  // namespace magex::plan
