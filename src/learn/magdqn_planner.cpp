// SPDX-License-Identifier: MIT
#include "magex/learn/magdqn_planner.hpp"

#include <utility>

#include "magex/core/error.hpp"
#include "magex/graph/laplacian.hpp"
#include "magex/learn/model_file.hpp"
#include "magex/seg/region_graph_builder.hpp"

namespace magex::learn {
namespace {

Policy load_for_planner(const plan::PlannerConfig& config,
                        const std::optional<ChebGcnConfig>& expected) {
  if (config.model_path.empty()) {
    throw ConfigError("model_path", "", "planner 'magdqn' needs a model file (--model PATH)");
  }
  return Policy::load(config.model_path, expected);
}

std::string option_value(bool target, const plan::PlannerConfig& c) {
  return target ? "--graph-target " + plan::to_string(c.graph_target)
                : "--graph-redecide " + plan::to_string(c.graph_redecide);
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

std::shared_ptr<const ScaledLaplacian> region_graph_operator(const seg::RegionGraph& graph) {
  if (graph.num_nodes() == 0)
    throw PlanningError("magdqn: the region graph has no nodes");
  const graph::SpectralGraph spectral = graph::spectral_graph(seg::to_graph(graph));
  return std::make_shared<const ScaledLaplacian>(spectral.scaled_laplacian);
}

plan::PlannerConfig with_model_semantics(const plan::PlannerConfig& config,
                                         const ChebGcnConfig& model, const std::string& where) {
  const plan::GraphTarget target = plan::parse_graph_target(model.graph_target);
  const plan::GraphRedecide redecide = plan::parse_graph_redecide(model.graph_redecide);
  const auto refuse = [&](bool target_option) {
    throw InputError(where, "trained under " + semantics_text(model) + ", the options ask for " +
                                option_value(target_option, config) +
                                " (drop the option to run the model as trained)");
  };
  if (config.graph_target_given && config.graph_target != target)
    refuse(true);
  plan::PlannerConfig out = config;
  out.graph_target = target;
  if (target != plan::GraphTarget::kCentre) {
    if (config.graph_redecide_given && config.graph_redecide != redecide)
      refuse(false);
    out.graph_redecide = redecide;
  }
  if (!model.explored_rule.empty()) {
    const plan::ExploredRule rule = plan::parse_explored_rule(model.explored_rule);
    if (config.explored_rule_given && config.explored_rule != rule) {
      throw InputError(where, "trained under " + semantics_text(model) +
                                  ", the options ask for --explored-rule " +
                                  plan::to_string(config.explored_rule) +
                                  " (drop the option to run the model as trained)");
    }
    out.explored_rule = rule;
  }
  return out;
}

ChebGcnConfig with_planner_semantics(ChebGcnConfig network, const plan::PlannerConfig& config) {
  network.graph_target = plan::to_string(config.graph_target);
  network.graph_redecide = config.graph_target != plan::GraphTarget::kCentre
                               ? plan::to_string(config.graph_redecide)
                               : std::string("seen");
  // Only the cells rule is recorded, so files trained under the others stay as they were.
  network.explored_rule =
      config.explored_rule == plan::ExploredRule::kCellsDetected ? std::string("cells") : "";
  return network;
}

struct MagDqnPlanner::Loaded {
  plan::PlannerConfig config;
  Policy policy;
};

MagDqnPlanner::MagDqnPlanner(const plan::PlannerConfig& config,
                             const std::optional<ChebGcnConfig>& expected)
    : MagDqnPlanner([&] {
        Policy policy = load_for_planner(config, expected);
        plan::PlannerConfig resolved =
            with_model_semantics(config, policy.network().config(), config.model_path);
        return Loaded{std::move(resolved), std::move(policy)};
      }()) {}

MagDqnPlanner::MagDqnPlanner(Loaded loaded)
    : MagDqnPlanner(loaded.config, std::move(loaded.policy)) {}

MagDqnPlanner::MagDqnPlanner(const plan::PlannerConfig& config, ChebGcn network)
    : MagDqnPlanner(config, Policy(std::move(network))) {}

MagDqnPlanner::MagDqnPlanner(const plan::PlannerConfig& config, Policy policy)
    : config_(config),
      policy_(std::move(policy)),
      decisions_(config, policy_.decision()),
      builder_(feature_set_of(policy_.network(),
                              config.model_path.empty() ? "network" : config.model_path)) {}

void MagDqnPlanner::set_decision_rule(const std::string& rule) {
  decisions_.set_rule(env::parse_decision_rule(rule));
}

plan::Capabilities MagDqnPlanner::capabilities() const {
  plan::Capabilities c;
  c.needs_region_graph = true;
  c.learned = true;
  return c;
}

void MagDqnPlanner::set_operator(const seg::RegionGraph* graph,
                                 std::shared_ptr<const ScaledLaplacian> op) {
  operator_graph_ = graph;
  operator_ = std::move(op);
}

void MagDqnPlanner::reset(const plan::Problem& problem) {
  if (problem.map == nullptr)
    throw PlanningError("planner '" + name() + "' was given no map");
  if (problem.graph == nullptr) {
    throw PlanningError("planner '" + name() + "' needs a region graph, none was given");
  }
  try {
    decisions_.reset(*problem.map, *problem.graph, problem.num_agents);
  } catch (const PlanningError& e) {
    throw PlanningError("planner '" + name() + "': " + e.what());
  }
  if (operator_graph_ != problem.graph || operator_ == nullptr ||
      operator_->nodes() != problem.graph->num_nodes()) {
    operator_ = region_graph_operator(*problem.graph);
    operator_graph_ = problem.graph;
  }
  policy_.reset(problem.num_agents, problem.graph->num_nodes());
  builder_.reset(*problem.graph);
}

plan::PlanResult MagDqnPlanner::plan(const sim::World& world, std::span<const int> idle_agents) {
  if (operator_ == nullptr)
    throw PlanningError("magdqn: plan() called before reset()");
  plan::PlanResult result;
  if (!decisions_.begin_event(world, idle_agents, result.assignments, result.status))
    return result;  // every node explored: the clean-up rule's targets
  const int size = decisions_.tracker().num_nodes() * builder_.width();
  while (decisions_.next_turn()) {
    const env::Turn& turn = decisions_.turn();
    observations_.resize(turn.agents.size() * static_cast<std::size_t>(size));
    for (std::size_t r = 0; r < turn.agents.size(); ++r) {
      builder_.build(
          world, decisions_.tracker(), decisions_.marked_targets(), turn.agents[r], turn.pending,
          std::span<float>(observations_)
              .subspan(r * static_cast<std::size_t>(size), static_cast<std::size_t>(size)));
    }
    policy_.act(turn, observations_, builder_.width(), *operator_, choices_);
    decisions_.take(world, choices_, result.assignments);
  }
  return result;
}

bool MagDqnPlanner::on_agent_step(const sim::World& world, int agent) {
  return decisions_.on_agent_step(world, agent);
}

}  // namespace magex::learn
