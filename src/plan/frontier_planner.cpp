// SPDX-License-Identifier: MIT
#include "magex/plan/frontier_planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "magex/map/distance_field.hpp"

namespace magex::plan {

void FrontierPlanner::reset(const Problem& /*problem*/) {
  log_cursor_ = 0;
  slot_.clear();
  frontier_.clear();
  utility_.clear();
}

void FrontierPlanner::add(std::uint32_t cell) {
  slot_[cell] = static_cast<std::int32_t>(frontier_.size());
  frontier_.push_back(cell);
}

void FrontierPlanner::remove(std::uint32_t cell) {
  const std::int32_t k = slot_[cell];
  const std::uint32_t last = frontier_.back();
  frontier_[static_cast<std::size_t>(k)] = last;
  slot_[last] = k;
  frontier_.pop_back();
  slot_[cell] = -1;
}

// Frontier cells are undetected reachable cells with a detected 8-neighbour. A cell that becomes
// detected leaves the frontier, and its undetected reachable neighbours join it; taking in the
// detections one by one gives exactly the frontier of the current detected set.
void FrontierPlanner::sync(const sim::World& world) {
  const map::GridMap& map = world.map();
  const std::span<const std::uint32_t> log = world.detection_log();
  if (slot_.size() != map.size() || log_cursor_ > log.size()) {
    slot_.assign(map.size(), -1);  // a new episode (or another World): start afresh
    frontier_.clear();
    log_cursor_ = 0;
  }
  const int w = map.width();
  const int h = map.height();
  for (; log_cursor_ < log.size(); ++log_cursor_) {
    const std::uint32_t c = log[log_cursor_];
    if (slot_[c] >= 0)
      remove(c);
    const int x = static_cast<int>(c % static_cast<std::uint32_t>(w));
    const int y = static_cast<int>(c / static_cast<std::uint32_t>(w));
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = x + dx;
        const int ny = y + dy;
        if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= w || ny >= h)
          continue;
        const auto n = static_cast<std::uint32_t>(ny * w + nx);
        if (slot_[n] < 0 && world.is_reachable(n) && !world.is_detected(n))
          add(n);
      }
    }
  }
}

PlanResult FrontierPlanner::plan(const sim::World& world, std::span<const int> idle_agents) {
  const map::GridMap& map = world.map();
  sync(world);
  PlanResult result;
  if (frontier_.empty()) {
    result.status = PlanStatus::kNoFrontier;
    return result;
  }
  utility_.assign(frontier_.size(), 1.0);
  const double radius = config_.frontier_discount_radius_cells;
  // Cells farther than radius + 1 along an axis are beyond the radius whatever the rounding of
  // the Euclidean distance, so they skip the square root.
  const double reach = radius + 1.0;
  const auto discount_around = [&](Cell target) {
    for (std::size_t k = 0; k < frontier_.size(); ++k) {
      const Cell c = map.cell(frontier_[k]);
      if (std::abs(c.x - target.x) > reach || std::abs(c.y - target.y) > reach)
        continue;
      const double d = euclidean_distance(target, c);
      if (d < radius)
        utility_[k] -= 1.0 - d / radius;
    }
  };
  is_idle_.assign(static_cast<std::size_t>(world.num_agents()), 0);
  for (int i : idle_agents)
    is_idle_[static_cast<std::size_t>(i)] = 1;
  for (int j = 0; j < world.num_agents(); ++j) {
    const sim::AgentState& a = world.agent(j);
    if (!is_idle_[static_cast<std::size_t>(j)] && a.target)
      discount_around(*a.target);
  }
  order_.assign(idle_agents.begin(), idle_agents.end());
  std::sort(order_.begin(), order_.end());
  for (int agent : order_) {
    const map::DistanceField& field = world.distances().field(world.agent(agent).position);
    double v_max = 0.0;
    for (std::uint32_t i : frontier_)
      v_max = std::max(v_max, field.distance(i));
    const double inv_v_max = v_max > 0.0 ? 1.0 / v_max : 0.0;
    const bool squared = variant_ == Variant::kPaper;
    std::size_t best = frontier_.size();
    double best_score = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < frontier_.size(); ++k) {
      const double v = field.distance(frontier_[k]) * inv_v_max;  // in [0, 1]
      const double score = utility_[k] - config_.frontier_beta * (squared ? v * v : v);
      // Ties go to the first cell in row-major order.
      if (score > best_score ||
          (score == best_score && best < frontier_.size() && frontier_[k] < frontier_[best])) {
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
