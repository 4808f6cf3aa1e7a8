// SPDX-License-Identifier: MIT
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "magex/env/node_decisions.hpp"
#include "magex/env/observation_builder.hpp"
#include "magex/learn/cheb_gcn.hpp"
#include "magex/learn/node_features.hpp"
#include "magex/learn/policy.hpp"
#include "magex/learn/scaled_laplacian.hpp"
#include "magex/plan/planner.hpp"
#include "magex/seg/region_graph.hpp"

namespace magex::learn {

/// The scaled Laplacian of a region graph (seg::to_graph, graph::spectral_graph), as the network
/// reads it. Throws PlanningError for a graph without nodes.
std::shared_ptr<const ScaledLaplacian> region_graph_operator(const seg::RegionGraph& graph);

/// `config` with the target semantics (graph_target, graph_redecide) of a model trained under
/// `model`'s: each one the options did not give (PlannerConfig::graph_target_given and
/// graph_redecide_given) is taken from the model (a file without them was trained under centre);
/// one the options gave must be the model's, else one InputError naming `where` (the model
/// file), the option and both values: "m.json: trained under --graph-target frontier
/// --graph-redecide seen, the options ask for --graph-target centre (drop the option to run the
/// model as trained)". Under centre the redecide rule plays no part and is not compared.
plan::PlannerConfig with_model_semantics(const plan::PlannerConfig& config,
                                         const ChebGcnConfig& model, const std::string& where);

/// `network` with the target semantics of `config` (graph_target, and graph_redecide under
/// frontier; "seen" under centre), as a trainer records what it trained under.
ChebGcnConfig with_planner_semantics(ChebGcnConfig network, const plan::PlannerConfig& config);

/// MAG-DQN (Luo, Subagdja, Wang and Tan 2019, "Multi-Agent Collaborative Exploration through
/// Graph-based Deep Reinforcement Learning", IEEE ICA, Sections II-C and III-B) as a
/// plan::Planner: a thin adapter from a trained Policy to the planner interface. Each idle agent
/// gets the region-graph node with the largest Q(s_i, v) of a Chebyshev graph-convolutional
/// Q-network, where s_i holds, per node, the one-hot {unexplored, explored, occupied or targeted
/// by another agent, occupied by agent i} (feature set "paper"; see env::FeatureSet for the
/// richer sets).
///
/// The environment's pieces do the rest, exactly as in training: env::NodeDecisions (the
/// explored rule, the decision events and their turns under the model's env::DecisionRule,
/// replanning and the clean-up fallback, as the Hungarian baseline's) and env::ObservationBuilder
/// (the features). The sequential rule is the paper's; the joint and team rules, and the
/// masking of explored and targeted nodes, are extensions (see env::DecisionRule). Deviation
/// from the paper: decisions are asynchronous (continuous time), not in lock-step rounds.
/// With the paper+territory features, a distance prior of weight W and a zero network,
/// Q(s_i, v) = -W d_i(v) / e, so the team rule is exactly the Hungarian baseline's.
///
/// The same weights serve every graph and team size. Not thread-safe: one per trial.
class MagDqnPlanner final : public plan::Planner {
 public:
  /// Loads the model from config.model_path (Policy::load) and acts under its target semantics
  /// (with_model_semantics). Throws ConfigError when no path is given and one InputError for a
  /// missing, truncated or mismatched file or semantics the options refuse; `expected`, when
  /// given, is the shape the caller requires (another feature set or K is refused).
  explicit MagDqnPlanner(const plan::PlannerConfig& config,
                         const std::optional<ChebGcnConfig>& expected = std::nullopt);
  /// Acts with a network in memory, under config's target semantics as they are.
  MagDqnPlanner(const plan::PlannerConfig& config, ChebGcn network);
  /// Acts with a policy, under config's target semantics as they are.
  MagDqnPlanner(const plan::PlannerConfig& config, Policy policy);

  std::string name() const override { return "magdqn"; }
  plan::Capabilities capabilities() const override;
  /// Throws PlanningError naming the planner when the problem has no map or region graph, or a
  /// graph that does not match the map; computes the graph's operator unless set_operator()
  /// gave one for this graph.
  void reset(const plan::Problem& problem) override;
  plan::PlanResult plan(const sim::World& world, std::span<const int> idle_agents) override;
  bool on_agent_step(const sim::World& world, int agent) override;

  /// Acts with another decision rule than the model's ("sequential", "joint" or "team"). Throws
  /// ConfigError for another name.
  void set_decision_rule(const std::string& rule);
  /// Makes the next reset() on `graph` use `op` (shared between episodes on one map).
  void set_operator(const seg::RegionGraph* graph, std::shared_ptr<const ScaledLaplacian> op);
  const std::shared_ptr<const ScaledLaplacian>& graph_operator() const { return operator_; }
  const Policy& policy() const { return policy_; }
  /// The settings it acts under: the given ones, with a model file's target semantics.
  const plan::PlannerConfig& config() const { return config_; }
  std::optional<plan::ExploredRule> acting_explored_rule() const override {
    return config_.explored_rule;
  }
  const ChebGcn& network() const { return policy_.network(); }
  /// See Policy::network_for.
  const ChebGcn& network_for(int agent) const { return policy_.network_for(agent); }
  int agent_network_count() const { return policy_.agent_network_count(); }
  FeatureSet feature_set() const { return builder_.feature_set(); }
  const plan::NodeTracker& tracker() const { return decisions_.tracker(); }

 private:
  struct Loaded;  // a model file's policy and the config it acts under
  explicit MagDqnPlanner(Loaded loaded);

  plan::PlannerConfig config_;
  Policy policy_;
  env::NodeDecisions decisions_;
  env::ObservationBuilder builder_;
  const seg::RegionGraph* operator_graph_ = nullptr;
  std::shared_ptr<const ScaledLaplacian> operator_;
  std::vector<float> observations_;
  std::vector<int> choices_;
};

}  // namespace magex::learn
