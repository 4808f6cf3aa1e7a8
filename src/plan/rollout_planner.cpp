// SPDX-License-Identifier: MIT
#include "magex/plan/rollout_planner.hpp"

#include <algorithm>
#include <limits>
#include <utility>

#include "magex/core/check.hpp"
#include "magex/core/error.hpp"

namespace magex::plan {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::unique_ptr<GraphPlanner> clone_graph(const GraphPlanner& planner) {
  std::unique_ptr<Planner> copy = planner.clone();
  auto* graph = dynamic_cast<GraphPlanner*>(copy.get());
  if (graph == nullptr)
    throw PlanningError("rollout: base planner '" + planner.name() + "' cannot be copied");
  copy.release();
  return std::unique_ptr<GraphPlanner>(graph);
}

double objective(double mean, double makespan, double weight) {
  return mean + weight * makespan;
}

// Plays the candidate to the end: its assignments at this event, then the base.
void play(const sim::Simulation& from, GraphPlanner& planner, CandidateValue& c, double weight) {
  sim::Simulation s = from;
  PlannerController controller(planner);
  s.step(c.assignments, &controller);
  std::vector<sim::Assignment> out;
  while (!s.done()) {
    out.clear();
    controller.decide(s.world(), s.idle_agents(), out);
    s.step(out, &controller);
  }
  const sim::EpisodeResult r = s.take_result();
  c.status = r.status;
  c.mean_distance = r.mean_distance;
  c.makespan = r.makespan;
  c.cost = objective(r.mean_distance, r.makespan, weight);
  double sum = 0.0;
  double longest = 0.0;
  for (const sim::AgentState& a : from.world().agents()) {
    sum += a.distance;
    longest = std::max(longest, a.distance);
  }
  c.remaining =
      c.cost - objective(sum / static_cast<double>(from.world().num_agents()), longest, weight);
}

}  // namespace

std::vector<CandidateValue> evaluate_candidates(const sim::Simulation& simulation,
                                                const GraphPlanner& base,
                                                const RolloutOptions& options) {
  MAGEX_CHECK(!simulation.done());
  const sim::World& world = simulation.world();
  const std::span<const int> idle = simulation.idle_agents();
  std::vector<CandidateValue> out;
  std::vector<std::unique_ptr<GraphPlanner>> states;
  {
    std::unique_ptr<GraphPlanner> b = clone_graph(base);
    CandidateValue c;
    c.assignments = b->plan(world, idle).assignments;
    std::vector<int> deciding(idle.begin(), idle.end());
    std::sort(deciding.begin(), deciding.end());
    const bool targetable = !b->targetable_nodes().empty();
    out.push_back(std::move(c));
    std::vector<std::pair<int, int>> variants;  // (agent, node)
    if (targetable) {
      for (int i : deciding) {
        std::optional<Cell> given;
        for (const sim::Assignment& a : out.front().assignments) {
          if (a.agent == i)
            given = a.target;
        }
        int tried = 0;
        for (int v : b->ranked_nodes(world, i)) {
          if (tried >= options.candidates)
            break;
          if (given && b->node_target(world, i, v) == *given)
            continue;
          variants.emplace_back(i, v);
          ++tried;
        }
        if (options.stop && given)
          variants.emplace_back(i, -1);
      }
    }
    states.push_back(std::move(b));
    for (const auto& [i, v] : variants) {
      std::unique_ptr<GraphPlanner> p = clone_graph(base);
      CandidateValue cv;
      cv.agent = i;
      cv.node = v;
      cv.assignments = p->plan_with(world, idle, i, v).assignments;
      out.push_back(std::move(cv));
      states.push_back(std::move(p));
    }
  }
  for (std::size_t k = 0; k < out.size(); ++k)
    play(simulation, *states[k], out[k], options.makespan_weight);
  return out;
}

RolloutPlanner::RolloutPlanner(const PlannerConfig& config) : config_(config) {
  options_.candidates = config.rollout_candidates;
  options_.stop = config.rollout_stop;
  options_.makespan_weight = config.rollout_makespan_weight;
}

RolloutPlanner::RolloutPlanner(const RolloutPlanner& other)
    : Planner(other),
      config_(other.config_),
      options_(other.options_),
      problem_(other.problem_),
      base_(other.base_ ? clone_graph(*other.base_) : nullptr),
      observer_(other.observer_ ? clone_graph(*other.observer_) : nullptr),
      shadow_(other.shadow_),
      pending_(other.pending_),
      last_(other.last_),
      incumbent_(other.incumbent_),
      improvements_(other.improvements_) {}

std::unique_ptr<Planner> RolloutPlanner::clone() const {
  return std::unique_ptr<Planner>(new RolloutPlanner(*this));
}

Capabilities RolloutPlanner::capabilities() const {
  Capabilities c;
  c.needs_region_graph = true;
  c.stochastic =
      PlannerRegistry::instance().create(config_.rollout_base, config_)->capabilities().stochastic;
  return c;
}

void RolloutPlanner::reset(const Problem& problem) {
  std::unique_ptr<Planner> base = PlannerRegistry::instance().create(config_.rollout_base, config_);
  auto* graph = dynamic_cast<GraphPlanner*>(base.get());
  if (graph == nullptr) {
    throw ConfigError("rollout_base", "'" + config_.rollout_base + "'",
                      "must be a graph planner (graph-frontier, hungarian or mtsp)");
  }
  base.release();
  base_.reset(graph);
  base_->reset(problem);
  problem_ = problem;
  sim::SimConfig sim_config = problem.sim;
  sim_config.record_trace = false;
  if (problem.context != nullptr) {
    shadow_.emplace(problem.context, problem.start, problem.num_agents, sim_config);
  } else {
    MAGEX_CHECK(problem.map != nullptr);
    shadow_.emplace(*problem.map, problem.start, problem.num_agents, sim_config);
  }
  observer_.reset();
  pending_.clear();
  last_.clear();
  incumbent_ = kInf;
  improvements_ = 0;
}

PlanResult RolloutPlanner::plan(const sim::World& world, std::span<const int> idle_agents) {
  MAGEX_CHECK(base_ != nullptr && shadow_.has_value());
  if (observer_ != nullptr) {
    // Bring the copy of the episode to this event: the same assignments, and the base as it was
    // after them answering the same questions, give the same motion.
    PlannerController controller(*observer_);
    shadow_->step(pending_, &controller);
  }
  const sim::World& mirror = shadow_->world();
  MAGEX_CHECK(!shadow_->done() && mirror.time() == world.time() &&
              mirror.detected_count() == world.detected_count());
  for (int i = 0; i < world.num_agents(); ++i)
    MAGEX_CHECK(mirror.agent(i).position == world.agent(i).position);
  MAGEX_CHECK(std::equal(idle_agents.begin(), idle_agents.end(), shadow_->idle_agents().begin(),
                         shadow_->idle_agents().end()));

  last_ = evaluate_candidates(*shadow_, *base_, options_);
  // The base's own candidate continues the incumbent trajectory: same cost.
  const CandidateValue& own = last_.front();
  if (incumbent_ < kInf)
    MAGEX_CHECK(own.cost == incumbent_);
  std::size_t best = 0;
  double best_cost = own.cost;
  for (std::size_t k = 1; k < last_.size(); ++k) {
    if (last_[k].status == sim::EpisodeStatus::kCovered && last_[k].cost < best_cost) {
      best = k;
      best_cost = last_[k].cost;
    }
  }
  PlanResult result;
  if (best == 0) {
    result = base_->plan(world, idle_agents);
  } else {
    result = base_->plan_with(world, idle_agents, last_[best].agent, last_[best].node);
    ++improvements_;
  }
  incumbent_ = best_cost;
  MAGEX_CHECK(result.assignments.size() == last_[best].assignments.size());
  for (std::size_t k = 0; k < result.assignments.size(); ++k) {
    MAGEX_CHECK(result.assignments[k].agent == last_[best].assignments[k].agent &&
                result.assignments[k].target == last_[best].assignments[k].target);
  }
  observer_ = clone_graph(*base_);
  pending_ = result.assignments;
  return result;
}

bool RolloutPlanner::on_agent_step(const sim::World& world, int agent) {
  return base_->on_agent_step(world, agent);
}

}  // namespace magex::plan
