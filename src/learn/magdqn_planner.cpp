// SPDX-License-Identifier: MIT
#include "magex/learn/magdqn_planner.hpp"

#include <algorithm>
#include <filesystem>
#include <limits>
#include <utility>
#include <variant>

#include "magex/core/check.hpp"
#include "magex/core/error.hpp"
#include "magex/graph/laplacian.hpp"
#include "magex/learn/action_selection.hpp"
#include "magex/learn/model_file.hpp"
#include "magex/map/distance_field.hpp"
#include "magex/seg/region_graph_builder.hpp"

namespace magex::learn {
namespace {

// The model file: one network, or a switched model (model_file.hpp), read once.
std::variant<ChebGcn, SwitchedModel> load_for_planner(
    const plan::PlannerConfig& config, const std::optional<ChebGcnConfig>& expected) {
  if (config.model_path.empty()) {
    throw ConfigError("model_path", "", "planner 'magdqn' needs a model file (--model PATH)");
  }
  return load_any_model(config.model_path, expected);
}

// The network that decides by default: the one network, or a switched model's sparse half.
ChebGcn& first_network(std::variant<ChebGcn, SwitchedModel>& model) {
  if (auto* switched = std::get_if<SwitchedModel>(&model))
    return switched->sparse;
  return std::get<ChebGcn>(model);
}

FeatureSet feature_set_of(const ChebGcn& network, const std::string& where) {
  try {
    return parse_feature_set(network.config().feature_set);
  } catch (const ConfigError&) {
    throw PlanningError("magdqn: " + where + ": the model's feature set '" +
                        network.config().feature_set + "' is not one the planner can build");
  }
}

}  // namespace

std::vector<int> DecisionHook::choose_jointly(const sim::World& /*world*/,
                                              std::span<const int> /*agents*/,
                                              std::span<const int> /*idle*/,
                                              const std::vector<FeatureMatrix>& /*states*/,
                                              std::span<const std::uint8_t> /*valid*/) {
  throw PlanningError("magdqn: this decision hook does not take joint or team decisions");
}

std::vector<int> greedy_joint_choice(const std::function<const ChebGcn&(int)>& network_of,
                                     const ScaledLaplacian& op,
                                     const std::vector<FeatureMatrix>& states,
                                     std::span<const std::uint8_t> valid, ChebGcn::Workspace& ws,
                                     ChebGcn::Vector& q, std::vector<float>& matrix) {
  const int rows = static_cast<int>(states.size());
  const int n = static_cast<int>(valid.size());
  std::vector<int> nodes;
  for (int v = 0; v < n; ++v) {
    if (valid[static_cast<std::size_t>(v)] != 0)
      nodes.push_back(v);
  }
  matrix.resize(static_cast<std::size_t>(rows) * static_cast<std::size_t>(n));
  for (int r = 0; r < rows; ++r) {
    network_of(r).q_values(op, states[static_cast<std::size_t>(r)], ws, q, valid);
    std::copy(q.data(), q.data() + n, matrix.begin() + static_cast<std::ptrdiff_t>(r) * n);
  }
  return max_q_assignment(matrix, rows, n, nodes);
}

double mean_edge_length(const seg::RegionGraph& graph) {
  double sum = 0.0;
  for (const seg::RegionEdge& e : graph.edges)
    sum += e.distance;
  const double mean = graph.edges.empty() ? 1.0 : sum / static_cast<double>(graph.edges.size());
  return std::max(mean, 1.0);
}

std::shared_ptr<const ScaledLaplacian> region_graph_operator(const seg::RegionGraph& graph) {
  if (graph.num_nodes() == 0)
    throw PlanningError("magdqn: the region graph has no nodes");
  const graph::SpectralGraph spectral = graph::spectral_graph(seg::to_graph(graph));
  return std::make_shared<const ScaledLaplacian>(spectral.scaled_laplacian);
}

MagDqnPlanner::MagDqnPlanner(const plan::PlannerConfig& config,
                             const std::optional<ChebGcnConfig>& expected)
    : MagDqnPlanner(config, load_for_planner(config, expected)) {}

MagDqnPlanner::MagDqnPlanner(const plan::PlannerConfig& config,
                             std::variant<ChebGcn, SwitchedModel> model)
    : MagDqnPlanner(config, std::move(first_network(model))) {
  if (auto* switched = std::get_if<SwitchedModel>(&model)) {  // no per-agent networks beside it
    crowded_network_ = std::move(switched->crowded);
    crowding_threshold_ = switched->threshold;
    return;
  }
  // A decentralised model: model-agent<k>.json beside model.json holds agent k's network (as
  // `magex train --mode decentralised` writes them), the same shape as agent 0's.
  const std::filesystem::path path(config.model_path);
  if (path.filename() != "model.json")
    return;
  for (int k = 1;; ++k) {
    const auto sibling = path.parent_path() / ("model-agent" + std::to_string(k) + ".json");
    if (!std::filesystem::exists(sibling))
      break;
    agent_networks_.push_back(load_model(sibling, network_.config()));
  }
}

const ChebGcn& MagDqnPlanner::network_for(int agent) const {
  if (crowded_)
    return *crowded_network_;
  if (agent >= 1 && agent <= static_cast<int>(agent_networks_.size()))
    return agent_networks_[static_cast<std::size_t>(agent - 1)];
  return network_;
}

MagDqnPlanner::MagDqnPlanner(const plan::PlannerConfig& config, ChebGcn network, DecisionHook* hook)
    : GraphPlanner(config),
      network_(std::move(network)),
      features_(
          feature_set_of(network_, config.model_path.empty() ? "network" : config.model_path)),
      hook_(hook),
      team_(network_.config().decision == kTeamDecision),
      joint_(network_.config().decision == kJointDecision) {}

void MagDqnPlanner::set_decision_rule(const std::string& rule) {
  if (!is_decision_rule(rule))
    throw ConfigError("decision", rule, "must be 'sequential', 'joint' or 'team'");
  team_ = rule == kTeamDecision;
  joint_ = rule == kJointDecision;
}

plan::Capabilities MagDqnPlanner::capabilities() const {
  plan::Capabilities c = GraphPlanner::capabilities();
  c.learned = true;
  c.stochastic = hook_ != nullptr;
  return c;
}

void MagDqnPlanner::set_operator(const seg::RegionGraph* graph,
                                 std::shared_ptr<const ScaledLaplacian> op) {
  operator_graph_ = graph;
  operator_ = std::move(op);
}

void MagDqnPlanner::reset(const plan::Problem& problem) {
  GraphPlanner::reset(problem);
  if (operator_graph_ != problem.graph || operator_ == nullptr ||
      operator_->nodes() != problem.graph->num_nodes()) {
    operator_ = region_graph_operator(*problem.graph);
    operator_graph_ = problem.graph;
  }
  all_explored_reported_ = false;
  crowded_ = crowded_network_.has_value() &&
             static_cast<double>(problem.num_agents) >=
                 crowding_threshold_ * static_cast<double>(problem.graph->num_nodes());
  distance_unit_ = mean_edge_length(*problem.graph);
  frontier_stamp_.reset();
}

void MagDqnPlanner::report_all_explored(const sim::World& world) {
  if (hook_ != nullptr && !all_explored_reported_ && tracker().all_explored()) {
    all_explored_reported_ = true;
    hook_->on_all_explored(world);
  }
}

plan::PlanResult MagDqnPlanner::plan(const sim::World& world, std::span<const int> idle_agents) {
  if (hook_ != nullptr)
    hook_->on_event(world);
  plan::PlanResult result = GraphPlanner::plan(world, idle_agents);
  report_all_explored(world);
  return result;
}

bool MagDqnPlanner::on_agent_step(const sim::World& world, int agent) {
  const bool replan = GraphPlanner::on_agent_step(world, agent);
  if (hook_ != nullptr)
    hook_->on_event(world);
  report_all_explored(world);
  return replan;
}

void MagDqnPlanner::build_state(const sim::World& world, int agent, std::span<const int> pending,
                                FeatureMatrix& out) {
  const plan::NodeTracker& t = tracker();
  const seg::RegionGraph& g = t.graph();
  const int n = t.num_nodes();
  explored_.assign(static_cast<std::size_t>(n), 0);
  undetected_.assign(static_cast<std::size_t>(n), 0.0);
  segment_cells_.assign(static_cast<std::size_t>(n), 1.0);
  for (int v = 0; v < n; ++v) {
    const auto k = static_cast<std::size_t>(v);
    explored_[k] = t.is_explored(v) ? 1 : 0;
    const int total = t.segment_cells(v);
    segment_cells_[k] = std::max(total, 1);
    undetected_[k] =
        total > 0 ? 1.0 - static_cast<double>(t.detected_cells(v)) / static_cast<double>(total)
                  : 0.0;
  }
  others_.clear();
  for (int j = 0; j < world.num_agents(); ++j) {
    if (j == agent)
      continue;
    const int here = g.label(world.agent(j).position);
    if (here >= 0)
      others_.push_back(here);
    // Under the team rule every target is re-decided at once, so the state holds the other
    // agents' positions only: a target marking would make each agent's Q depend on the targets
    // being replaced, and the assignment swing from one event to the next.
    const int target = team_ ? -1 : target_node(world, j);
    if (target >= 0)
      others_.push_back(target);
  }
  others_.insert(others_.end(), pending.begin(), pending.end());
  const int own = g.label(world.agent(agent).position);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  distance_.assign(static_cast<std::size_t>(n), kInf);
  if (has_territory_columns(features_)) {
    // Grid path distances, as Hungarian's costs: from the cell an agent stands in, or enters
    // next when moving, to each node's centre (fields from the centres stay in the cache).
    const auto from = [&](int j) { return world.agent(j).planning_cell(); };
    other_distance_.assign(static_cast<std::size_t>(n), kInf);
    for (int v = 0; v < n; ++v) {
      const map::DistanceField& field = world.distances().field(t.centre(v));
      const auto k = static_cast<std::size_t>(v);
      if (field.reachable(from(agent)))
        distance_[k] = field.distance(from(agent));
      for (int j = 0; j < world.num_agents(); ++j) {
        if (j == agent)
          continue;
        if (field.reachable(from(j)))
          other_distance_[k] = std::min(other_distance_[k], field.distance(from(j)));
      }
    }
  } else if (own >= 0) {
    for (int v = 0; v < n; ++v)
      distance_[static_cast<std::size_t>(v)] = g.distance(own, v);
  }
  if (features_ == FeatureSet::kPaperTerritoryFrontier) {
    update_frontier_distances(world);
    other_frontier_.assign(static_cast<std::size_t>(n), kInf);
    for (int j = 0; j < world.num_agents(); ++j) {
      if (j == agent)
        continue;
      const std::vector<double>& theirs = agent_frontier_[static_cast<std::size_t>(j)];
      for (std::size_t k = 0; k < other_frontier_.size(); ++k)
        other_frontier_[k] = std::min(other_frontier_[k], theirs[k]);
    }
  }
  NodeStateView view;
  view.explored = explored_;
  view.other_agent_nodes = others_;
  view.own_node = own;
  view.path_distance = distance_;
  view.undetected_fraction = undetected_;
  view.segment_cells = segment_cells_;
  view.other_distance = other_distance_;
  view.distance_unit = distance_unit_;
  view.team_size = world.num_agents();
  if (features_ == FeatureSet::kPaperTerritoryFrontier)
    view.frontier_distance = agent_frontier_[static_cast<std::size_t>(agent)];
  view.other_frontier_distance = other_frontier_;
  fill_node_features(features_, view, out);
}

void MagDqnPlanner::update_frontier_distances(const sim::World& world) {
  // One field per agent and decision event, shared by every agent's state (the agents' cells
  // would only churn the world's cache of centre fields).
  if (frontier_stamp_ && frontier_stamp_->first == world.time() &&
      frontier_stamp_->second == world.detected_count())
    return;
  frontier_stamp_.emplace(world.time(), world.detected_count());
  const seg::RegionGraph& g = tracker().graph();
  const int n = tracker().num_nodes();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  agent_frontier_.resize(static_cast<std::size_t>(world.num_agents()));
  for (int j = 0; j < world.num_agents(); ++j) {
    std::vector<double>& nearest = agent_frontier_[static_cast<std::size_t>(j)];
    nearest.assign(static_cast<std::size_t>(n), kInf);
    const map::DistanceField field(world.map(), world.agent(j).planning_cell());
    for (std::size_t i = 0; i < g.labels.size(); ++i) {
      const int v = g.labels[i];
      if (v >= 0 && !world.is_detected(i))
        nearest[static_cast<std::size_t>(v)] =
            std::min(nearest[static_cast<std::size_t>(v)], field.distance(i));
    }
  }
}

void MagDqnPlanner::assign_nodes(const sim::World& world, std::span<const int> idle_agents,
                                 const std::vector<int>& available, plan::PlanResult& out) {
  if (operator_ == nullptr)
    throw PlanningError("magdqn: plan() called before reset()");
  if (team_ || joint_) {
    assign_jointly(world, idle_agents, available, out);
    return;
  }
  const int n = tracker().num_nodes();
  pending_.clear();
  for (int agent : idle_agents) {
    valid_.assign(static_cast<std::size_t>(n), 0);
    bool any = false;
    for (int v : available) {
      if (std::find(pending_.begin(), pending_.end(), v) == pending_.end()) {
        valid_[static_cast<std::size_t>(v)] = 1;
        any = true;
      }
    }
    if (!any)
      continue;  // nothing left for this agent: it waits, as under Hungarian
    build_state(world, agent, pending_, state_);
    std::optional<int> choice;
    if (hook_ != nullptr) {
      choice = hook_->choose(world, agent, state_, valid_);
    } else {
      network_for(agent).q_values(*operator_, state_, workspace_, q_, valid_);
      choice = masked_argmax(std::span<const float>(q_.data(), static_cast<std::size_t>(q_.size())),
                             valid_);
    }
    if (!choice)
      continue;
    pending_.push_back(*choice);
    assign(agent, *choice, out);
  }
}

void MagDqnPlanner::assign_jointly(const sim::World& world, std::span<const int> idle_agents,
                                   const std::vector<int>& available, plan::PlanResult& out) {
  // team: every agent over every unexplored node; joint: the idle agents over the nodes no busy
  // agent targets (busy agents keep their targets, as under sequential decisions).
  const std::vector<int> nodes = team_ ? tracker().unexplored_nodes() : available;
  rows_.clear();
  if (team_) {
    for (int i = 0; i < world.num_agents(); ++i)
      rows_.push_back(i);
  } else {
    rows_.assign(idle_agents.begin(), idle_agents.end());
    std::sort(rows_.begin(), rows_.end());
  }
  if (nodes.empty() || rows_.empty())
    return;
  const int n = tracker().num_nodes();
  const int rows = static_cast<int>(rows_.size());
  valid_.assign(static_cast<std::size_t>(n), 0);
  for (int v : nodes)
    valid_[static_cast<std::size_t>(v)] = 1;
  team_states_.resize(static_cast<std::size_t>(rows));
  for (int r = 0; r < rows; ++r)
    build_state(world, rows_[static_cast<std::size_t>(r)], {},
                team_states_[static_cast<std::size_t>(r)]);
  std::vector<int> choice;
  if (hook_ != nullptr) {
    choice = hook_->choose_jointly(world, rows_, idle_agents, team_states_, valid_);
    MAGEX_CHECK_EQ(choice.size(), static_cast<std::size_t>(rows));
  } else {
    choice = greedy_joint_choice(
        [&](int r) -> const ChebGcn& { return network_for(rows_[static_cast<std::size_t>(r)]); },
        *operator_, team_states_, valid_, workspace_, q_, team_q_);
  }
  for (int r = 0; r < rows; ++r) {
    const int agent = rows_[static_cast<std::size_t>(r)];
    const int node = choice[static_cast<std::size_t>(r)];
    if (node < 0 || target_node(world, agent) == node)
      continue;  // no node for this agent, or already heading there
    assign(agent, node, out);
  }
}

}  // namespace magex::learn
