// SPDX-License-Identifier: MIT
#include "magex/sim/simulation.hpp"

#include <algorithm>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "magex/core/check.hpp"
#include "magex/core/error.hpp"
#include "magex/map/distance_field.hpp"

namespace magex::sim {
namespace {

constexpr double kSqrt2 = 1.41421356237309504880;

bool is_diagonal(Cell a, Cell b) {
  return a.x != b.x && a.y != b.y;
}

ExactTime after_step(ExactTime t, Cell from, Cell to) {
  if (is_diagonal(from, to)) {
    ++t.diagonal;
  } else {
    ++t.straight;
  }
  return t;
}

std::string format_cell(Cell c) {
  return "(" + std::to_string(c.x) + ", " + std::to_string(c.y) + ")";
}

void make_idle(AgentState& a) {
  a.target.reset();
  a.path.clear();
  a.path_next = 0;
}

// Validates the episode's inputs before anything is built from them.
const map::GridMap& checked_map(const map::GridMap& map, Cell start, int num_agents,
                                const SimConfig& config) {
  config.validate();
  if (num_agents < 1) {
    throw ConfigError("num_agents", std::to_string(num_agents), "must be >= 1");
  }
  if (!map.in_bounds(start)) {
    throw PlanningError("start " + format_cell(start) + " is off the map (" +
                        std::to_string(map.width()) + " x " + std::to_string(map.height()) +
                        " cells)");
  }
  if (!map.is_free(start)) {
    throw PlanningError("start " + format_cell(start) + " is inside an obstacle");
  }
  return map;
}

const std::shared_ptr<const MapContext>& checked_context(
    const std::shared_ptr<const MapContext>& context, const SimConfig& config) {
  MAGEX_CHECK(context != nullptr);
  if (config.sensor_range_cells != context->sensor_range_cells()) {
    throw ConfigError("sensor_range_cells", std::to_string(config.sensor_range_cells),
                      "must equal the map context's lidar range (" +
                          std::to_string(context->sensor_range_cells()) + ")");
  }
  return context;
}

}  // namespace

double ExactTime::value() const {
  return static_cast<double>(straight) + static_cast<double>(diagonal) * kSqrt2;
}

// sqrt 2 is irrational, so a + b sqrt 2 is zero only when a = b = 0, and mixed signs are settled
// by comparing a^2 with 2 b^2.
int compare(const ExactTime& p, const ExactTime& q) {
  const std::int64_t da = p.straight - q.straight;
  const std::int64_t db = p.diagonal - q.diagonal;
  if (da == 0 && db == 0)
    return 0;
  if (da >= 0 && db >= 0)
    return 1;
  if (da <= 0 && db <= 0)
    return -1;
  const std::int64_t a2 = da * da;
  const std::int64_t b2 = 2 * db * db;
  if (da > 0)
    return a2 > b2 ? 1 : -1;
  return b2 > a2 ? 1 : -1;
}

Simulation::Simulation(const map::GridMap& map, Cell start, int num_agents, const SimConfig& config)
    : map_(&checked_map(map, start, num_agents, config)),
      config_(config),
      world_(MapContext::shared(map, config.sensor_range_cells), start, num_agents),
      motion_(static_cast<std::size_t>(num_agents)) {
  begin();
}

Simulation::Simulation(std::shared_ptr<const MapContext> context, Cell start, int num_agents,
                       const SimConfig& config)
    : map_(&checked_map(checked_context(context, config)->map(), start, num_agents, config)),
      config_(config),
      world_(std::move(context), start, num_agents),
      motion_(static_cast<std::size_t>(num_agents)) {
  begin();
}

void Simulation::begin() {
  map_ = &world_.map();
  max_steps_ = config_.max_steps > 0 ? config_.max_steps
                                     : 100 * static_cast<std::int64_t>(world_.free_count());
  const int num_agents = world_.num_agents();
  for (int i = 0; i < num_agents; ++i)
    record_entry(i, world_.start());
  world_.set_time(0.0);
  world_.sense_from(world_.start());
  if (is_covered()) {
    finish(EpisodeStatus::kCovered);
    return;
  }
  idle_.resize(static_cast<std::size_t>(num_agents));
  for (int i = 0; i < num_agents; ++i)
    idle_[static_cast<std::size_t>(i)] = i;
}

Simulation::~Simulation() = default;

void Simulation::record_entry(int agent, Cell cell) {
  if (config_.record_trace)
    result_.trace.push_back({agent, now_.value(), cell});
}

// Begins the step from the agent's cell to path[path_next] at the current time.
void Simulation::start_step(int i) {
  AgentState& a = world_.mutable_agent(i);
  Motion& m = motion(i);
  m.step_start = now_;
  m.next = after_step(now_, a.position, a.path[a.path_next]);
  a.next_time = m.next.value();
}

void Simulation::apply(const Assignment& assignment) {
  const int i = assignment.agent;
  const Cell target = assignment.target;
  if (i < 0 || i >= world_.num_agents()) {
    throw PlanningError("controller assigned target " + format_cell(target) + " to agent " +
                        std::to_string(i) + ", expected an agent in [0, " +
                        std::to_string(world_.num_agents()) + ")");
  }
  const std::string who =
      "agent " + std::to_string(i) + ": controller target " + format_cell(target);
  if (!map_->in_bounds(target)) {
    throw PlanningError(who + " is off the map (" + std::to_string(map_->width()) + " x " +
                        std::to_string(map_->height()) + " cells)");
  }
  if (!map_->is_free(target))
    throw PlanningError(who + " is an obstacle cell");
  AgentState& a = world_.mutable_agent(i);
  Motion& m = motion(i);
  // An agent part-way through a step finishes it first: it plans from the cell it is entering.
  const bool mid_step = a.is_moving() && compare(m.step_start, now_) < 0;
  const Cell origin = mid_step ? a.path[a.path_next] : a.position;
  if (!world_.is_reachable(map_->index(target))) {
    throw PlanningError(who + " is not reachable from " + format_cell(origin));
  }
  // The same path however it is found: one the controller's search just found, a cached field
  // from here (a planner measured distances from here) or to the target (a region centre), or
  // else a search that stops at the target.
  map::DistanceCache& distances = world_.distances();
  std::vector<Cell> path;
  if (std::optional<std::vector<Cell>> found = distances.take_path(origin, target)) {
    path = std::move(*found);
  } else if (const map::DistanceField* from = distances.find(origin)) {
    path = from->path_to(target);
  } else if (const map::DistanceField* to = distances.find(target)) {
    path = to->path_to_source(origin);
  } else {
    path = map::shortest_path(distances.motion(), origin, target);
  }
  MAGEX_CHECK(!path.empty() && path.front() == origin);
  result_.decision_log.push_back({now_.value(), i, target});
  ++result_.decisions;
  if (mid_step) {
    a.path = std::move(path);  // starts with the cell being entered
    a.path_next = 0;
    a.target = target;
    return;
  }
  path.erase(path.begin());
  if (path.empty()) {  // already there: nothing to walk, the agent stays idle
    make_idle(a);
    return;
  }
  a.path = std::move(path);
  a.path_next = 0;
  a.target = target;
  start_step(i);
}

void Simulation::step(std::span<const Assignment> assignments, Controller* observer) {
  MAGEX_CHECK(!done_);
  std::span<const Assignment> applied = assignments;
  bool capped = false;
  if (config_.max_decisions > 0 &&
      result_.decisions + static_cast<std::int64_t>(assignments.size()) > config_.max_decisions) {
    applied =
        assignments.first(static_cast<std::size_t>(config_.max_decisions - result_.decisions));
    capped = true;
  }
  for (const Assignment& a : applied)
    apply(a);
  if (capped) {
    finish(EpisodeStatus::kStepCap);
    return;
  }
  advance(observer);
}

void Simulation::advance(Controller* observer) {
  const int n = world_.num_agents();
  idle_.clear();
  while (true) {
    // The next event: every agent whose step ends soonest, in index order.
    batch_.clear();
    ExactTime next;
    for (int i = 0; i < n; ++i) {
      if (!world_.agent(i).is_moving())
        continue;
      const ExactTime& t = motion(i).next;
      const int c = batch_.empty() ? -1 : compare(t, next);
      if (c < 0) {
        batch_.clear();
        next = t;
      }
      if (c <= 0)
        batch_.push_back(i);
    }
    if (batch_.empty()) {
      finish(EpisodeStatus::kStalled);
      return;
    }
    if (result_.steps + static_cast<std::int64_t>(batch_.size()) > max_steps_) {
      finish(EpisodeStatus::kStepCap);
      return;
    }

    now_ = next;
    world_.set_time(now_.value());
    for (int i : batch_) {
      AgentState& a = world_.mutable_agent(i);
      Motion& m = motion(i);
      const Cell from = a.position;
      a.position = a.path[a.path_next++];
      m.walked = after_step(m.walked, from, a.position);
      m.step_start = now_;  // at a cell boundary: nothing of a next step walked yet
      a.distance = m.walked.value();
      ++result_.steps;
      record_entry(i, a.position);
      world_.sense_from(a.position);
    }
    if (is_covered()) {
      finish(EpisodeStatus::kCovered);
      return;
    }

    // Arrivals at the same moment are decided together, after all of them have sensed.
    bool any_idle = false;
    for (int i : batch_) {
      AgentState& a = world_.mutable_agent(i);
      if (a.path_next >= a.path.size() ||
          (observer != nullptr && observer->should_replan(world_, i))) {
        make_idle(a);
        any_idle = true;
      } else {
        start_step(i);
      }
    }
    if (!any_idle)
      continue;
    for (int i = 0; i < n; ++i) {
      if (!world_.agent(i).target.has_value())
        idle_.push_back(i);
    }
    return;
  }
}

void Simulation::finish(EpisodeStatus status) {
  done_ = true;
  idle_.clear();
  result_.status = status;
}

EpisodeResult Simulation::take_result() {
  result_.end_time = now_.value();
  const int n = world_.num_agents();
  result_.agent_distance.assign(static_cast<std::size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    const Motion& m = motion(i);
    double d = m.walked.value();
    // The walked part of a step in progress at the end time.
    if (world_.agent(i).is_moving() && compare(m.step_start, now_) < 0) {
      d += now_.value() - m.step_start.value();
    }
    result_.agent_distance[static_cast<std::size_t>(i)] = d;
  }
  double sum = 0.0;
  result_.makespan = 0.0;
  for (double d : result_.agent_distance) {
    sum += d;
    result_.makespan = std::max(result_.makespan, d);
  }
  result_.mean_distance = sum / static_cast<double>(n);
  result_.coverage = world_.coverage();
  result_.first_detected = world_.first_detected();
  return std::move(result_);
}

}  // namespace magex::sim
