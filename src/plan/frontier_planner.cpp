// SPDX-License-Identifier: MIT
#include "magex/plan/frontier_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "magex/map/distance_field.hpp"

namespace magex::plan {

void FrontierPlanner::reset(const Problem& /*problem*/) {
  frontier_.clear();
  utility_.clear();
}

PlanResult FrontierPlanner::plan(const sim::World& world, std::span<const int> idle_agents) {
  const map::GridMap& map = world.map();
  const int w = map.width();
  const int h = map.height();
  frontier_.clear();
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = map.index(Cell{x, y});
      if (!world.is_reachable(i) || world.is_detected(i))
        continue;
      bool borders_detected = false;
      for (int dy = -1; dy <= 1 && !borders_detected; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const Cell n{x + dx, y + dy};
          if ((dx != 0 || dy != 0) && map.in_bounds(n) && world.is_detected(map.index(n))) {
            borders_detected = true;
            break;
          }
        }
      }
      if (borders_detected)
        frontier_.push_back(i);
    }
  }
  PlanResult result;
  if (frontier_.empty()) {
    result.status = PlanStatus::kNoFrontier;
    return result;
  }
  utility_.assign(frontier_.size(), 1.0);
  const double radius = config_.frontier_discount_radius_cells;
  const auto discount_around = [&](Cell target) {
    for (std::size_t k = 0; k < frontier_.size(); ++k) {
      const double d = euclidean_distance(target, map.cell(frontier_[k]));
      if (d < radius)
        utility_[k] -= 1.0 - d / radius;
    }
  };
  std::vector<char> is_idle(static_cast<std::size_t>(world.num_agents()), 0);
  for (int i : idle_agents)
    is_idle[static_cast<std::size_t>(i)] = 1;
  for (int j = 0; j < world.num_agents(); ++j) {
    const sim::AgentState& a = world.agent(j);
    if (!is_idle[static_cast<std::size_t>(j)] && a.target)
      discount_around(*a.target);
  }
  std::vector<int> order(idle_agents.begin(), idle_agents.end());
  std::sort(order.begin(), order.end());
  for (int agent : order) {
    const map::DistanceField& field = world.distances().field(world.agent(agent).position);
    double v_max = 0.0;
    for (std::size_t i : frontier_)
      v_max = std::max(v_max, field.distance(i));
    const double inv_v_max = v_max > 0.0 ? 1.0 / v_max : 0.0;
    const bool squared = variant_ == Variant::kPaper;
    std::size_t best = frontier_.size();
    double best_score = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < frontier_.size(); ++k) {  // strict > keeps row-major order on ties
      const double v = field.distance(frontier_[k]) * inv_v_max;  // in [0, 1]
      const double score = utility_[k] - config_.frontier_beta * (squared ? v * v : v);
      if (score > best_score) {
        best_score = score;
        best = k;
      }
    }
    if (best == frontier_.size())
      continue;
    const Cell target = map.cell(frontier_[best]);
    result.assignments.push_back({agent, target});
    discount_around(target);
  }
  return result;
}

bool FrontierPlanner::on_agent_step(const sim::World& world, int agent) {
  if (variant_ == Variant::kPaper) return false;  // drives on to its frontier cell
  const sim::AgentState& a = world.agent(agent);
  return a.target.has_value() && world.is_detected(world.map().index(*a.target));
}

}  // namespace magex::plan
