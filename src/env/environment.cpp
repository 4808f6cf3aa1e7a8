// SPDX-License-Identifier: MIT
#include "magex/env/environment.hpp"

#include <algorithm>
#include <string>
#include <utility>

#include "magex/core/check.hpp"
#include "magex/core/error.hpp"
#include "magex/core/rng.hpp"

namespace magex::env {

void EnvConfig::validate() const {
  reward.validate();
  planner.validate();
  sim.validate();
}

std::vector<Cell> start_cells(const EnvMap& m) {
  std::vector<Cell> cells;
  for (int y = 0; y < m.graph->height; ++y) {
    for (int x = 0; x < m.graph->width; ++x) {
      const Cell c{x, y};
      if (m.graph->label(c) >= 0 && m.map->is_free(c))
        cells.push_back(c);
    }
  }
  return cells;
}

// Passed to Simulation::step: asked after every cell an agent enters whether it becomes idle.
class Environment::Observer final : public sim::Controller {
 public:
  explicit Observer(Environment& env) : env_(&env) {}
  void decide(const sim::World&, std::span<const int>, std::vector<sim::Assignment>&) override {}
  bool should_replan(const sim::World& world, int agent) override {
    if (env_->watcher_ != nullptr)
      (void)env_->watcher_->should_replan(world, agent);
    return env_->on_agent_step(world, agent);
  }

 private:
  Environment* env_;
};

Environment::Environment(const EnvConfig& config)
    : config_(config), decisions_(config.planner, config.decision), builder_(config.features) {
  config_.validate();
}

void Environment::reset(const EnvMap& map, int num_agents, std::uint64_t seed) {
  if (map.map == nullptr || map.graph == nullptr)
    throw PlanningError("environment: map '" + map.name + "' has no region graph");
  const std::vector<Cell> cells = start_cells(map);
  if (cells.empty())
    throw PlanningError("map '" + map.name + "' has no start cell");
  Rng rng(seed);
  reset(map, num_agents, cells[rng.uniform_index(cells.size())]);
}

void Environment::reset(const EnvMap& map, int num_agents, Cell start) {
  if (map.map == nullptr || map.graph == nullptr)
    throw PlanningError("environment: map '" + map.name + "' has no region graph");
  const seg::RegionGraph& graph = *map.graph;
  if (graph.num_nodes() == 0)
    throw PlanningError("environment: the region graph of map '" + map.name + "' has no nodes");
  done_ = true;
  simulation_.reset();
  map_ = map;
  num_agents_ = num_agents;
  decisions_ = NodeDecisions(config_.planner, config_.decision);
  try {
    decisions_.reset(*map.map, graph, num_agents);
  } catch (const PlanningError& e) {
    throw PlanningError("environment: map '" + map.name + "': " + e.what());
  }
  simulation_.emplace(*map.map, start, num_agents, config_.sim);
  distance_unit_ = mean_edge_length(graph);
  double cells = 0.0;
  for (const seg::RegionNode& node : graph.nodes)
    cells += node.cells;
  cell_unit_ = std::max(cells / graph.num_nodes(), 1.0);
  builder_ = ObservationBuilder(config_.features);
  builder_.reset(graph);
  credit_.reset(map.map->size(), num_agents, simulation_->world().start());
  reward_ = RewardFunction(config_.reward, distance_unit_, cell_unit_, num_agents);
  open_.assign(static_cast<std::size_t>(num_agents), Open{});
  last_distance_.assign(static_cast<std::size_t>(num_agents), 0.0);
  last_detected_ = 0.0;
  last_time_ = 0.0;
  all_explored_reported_ = false;
  assignments_.clear();
  observations_.clear();
  closed_.clear();
  result_ = sim::EpisodeResult{};
  done_ = false;
  advance();
}

std::span<const float> Environment::observation(int row) const {
  const std::size_t size =
      static_cast<std::size_t>(num_nodes()) * static_cast<std::size_t>(feature_count());
  MAGEX_CHECK(row >= 0 && static_cast<std::size_t>(row + 1) * size <= observations_.size());
  return std::span<const float>(observations_).subspan(static_cast<std::size_t>(row) * size, size);
}

void Environment::step(std::span<const int> choices, bool shared) {
  MAGEX_CHECK(!done_);
  closed_.clear();
  decisions_.take(simulation_->world(), choices, assignments_,
                  shared);  // validates the choices first
  const sim::World& world = simulation_->world();
  const Turn& t = decisions_.turn();
  for (std::size_t r = 0; r < t.agents.size(); ++r) {
    const int agent = t.agents[r];
    const int node = choices[r];
    if (node < 0)
      continue;
    if (decisions_.rule() != DecisionRule::kSequential) {
      // A transition runs from one choice of a node to the next choice of another node.
      const Open& o = open_[static_cast<std::size_t>(agent)];
      if (o.active && o.action == node)
        continue;
      close(agent, world.time(), static_cast<int>(r), false, false, 0.0);
    }
    open(world, agent, static_cast<int>(r), node);
  }
  if (prepare_turn())
    return;
  Observer observer(*this);
  simulation_->step(assignments_, &observer);
  advance();
}

void Environment::advance() {
  Observer observer(*this);
  while (!simulation_->done()) {
    const sim::World& world = simulation_->world();
    observe(world);
    assignments_.clear();
    plan::PlanStatus status = plan::PlanStatus::kOk;
    if (decisions_.begin_event(world, simulation_->idle_agents(), assignments_, status)) {
      if (prepare_turn())
        return;  // the caller chooses
    } else {
      report_all_explored(world);
    }
    simulation_->step(assignments_, &observer);
  }
  // What is still open after the episode (it ended before every node counted explored).
  for (int i = 0; i < num_agents_; ++i)
    close(i, last_time_, -1, false, true, 0.0);
  observations_.clear();
  result_ = simulation_->take_result();
  done_ = true;
}

bool Environment::prepare_turn() {
  if (!decisions_.next_turn())
    return false;
  const sim::World& world = simulation_->world();
  const Turn& t = decisions_.turn();
  const std::size_t size =
      static_cast<std::size_t>(num_nodes()) * static_cast<std::size_t>(feature_count());
  observations_.resize(t.agents.size() * size);
  for (std::size_t r = 0; r < t.agents.size(); ++r) {
    builder_.build(world, decisions_.tracker(), decisions_.marked_targets(), t.agents[r], t.pending,
                   std::span<float>(observations_).subspan(r * size, size));
  }
  if (decisions_.rule() == DecisionRule::kSequential)
    close(t.agents.front(), world.time(), 0, false, false, 0.0);  // asked again: s' is this turn
  return true;
}

bool Environment::on_agent_step(const sim::World& world, int agent) {
  const bool replan = decisions_.on_agent_step(world, agent);
  observe(world);
  report_all_explored(world);
  return replan;
}

void Environment::observe(const sim::World& world) {
  credit_.observe(world);
  for (int j = 0; j < world.num_agents(); ++j)
    last_distance_[static_cast<std::size_t>(j)] = world.agent(j).distance;
  last_detected_ = static_cast<double>(world.detected_count());
  last_time_ = world.time();
}

void Environment::report_all_explored(const sim::World& world) {
  if (all_explored_reported_ || !decisions_.tracker().all_explored())
    return;
  all_explored_reported_ = true;
  observe(world);
  for (int i = 0; i < num_agents_; ++i)
    close(i, world.time(), -1, true, false, config_.reward.terminal_bonus);
}

Progress Environment::progress_of(int agent) const {
  Progress p;
  p.distance = last_distance_[static_cast<std::size_t>(agent)];
  for (double d : last_distance_)
    p.team_distance += d;
  p.team_cells = last_detected_;
  p.own_cells = credit_.own_cells()[static_cast<std::size_t>(agent)];
  return p;
}

Progress Environment::current_progress(const sim::World& world, int agent) const {
  Progress p;
  p.distance = world.agent(agent).distance;
  for (int j = 0; j < world.num_agents(); ++j)
    p.team_distance += world.agent(j).distance;
  p.team_cells = static_cast<double>(world.detected_count());
  p.own_cells = credit_.own_cells()[static_cast<std::size_t>(agent)];
  return p;
}

void Environment::open(const sim::World& world, int agent, int row, int action) {
  Open& o = open_[static_cast<std::size_t>(agent)];
  o.active = true;
  o.action = action;
  o.time = world.time();
  o.progress = current_progress(world, agent);
  if (config_.keep_observations) {
    const std::span<const float> x = observation(row);
    o.observation.assign(x.begin(), x.end());
  }
}

void Environment::close(int agent, double time, int row, bool terminated, bool truncated,
                        double bonus) {
  Open& o = open_[static_cast<std::size_t>(agent)];
  if (!o.active)
    return;
  o.active = false;
  EnvTransition t;
  t.agent = agent;
  t.action = o.action;
  t.start_time = o.time;
  t.end_time = time;
  t.reward = reward_(o.progress, progress_of(agent), bonus);
  t.terminated = terminated;
  t.truncated = truncated;
  if (config_.keep_observations) {
    t.observation = std::move(o.observation);
    o.observation.clear();
    if (row >= 0) {
      const std::span<const float> x = observation(row);
      t.next_observation.assign(x.begin(), x.end());
      t.next_valid = decisions_.turn().valid;
    }
  }
  closed_.push_back(std::move(t));
}

}  // namespace magex::env
