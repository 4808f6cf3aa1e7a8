// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "magex/learn/cheb_gcn.hpp"
#include "magex/learn/model_file.hpp"
#include "magex/learn/node_features.hpp"
#include "magex/learn/scaled_laplacian.hpp"
#include "magex/plan/graph_planner.hpp"
#include "magex/seg/region_graph.hpp"

namespace magex::learn {

/// The scaled Laplacian of a region graph (seg::to_graph, graph::spectral_graph), as the network
/// reads it. Throws PlanningError for a graph without nodes.
std::shared_ptr<const ScaledLaplacian> region_graph_operator(const seg::RegionGraph& graph);

/// Lets the trainer take over MAG-DQN's decisions and see the episode as it unfolds. The planner
/// calls on_event() after every agent step and before every round of decisions (the simulator
/// does not report arrivals at a target as steps), choose() for every decision it makes, and
/// on_all_explored() once, as soon as the last node counts as explored.
class DecisionHook {
 public:
  DecisionHook() = default;
  DecisionHook(const DecisionHook&) = delete;
  DecisionHook& operator=(const DecisionHook&) = delete;
  virtual ~DecisionHook() = default;
  /// The node for `agent` given its state (n x F features) and the valid nodes (1 = may be
  /// chosen, at least one); empty leaves the agent waiting.
  virtual std::optional<int> choose(const sim::World& world, int agent, const FeatureMatrix& state,
                                    std::span<const std::uint8_t> valid) = 0;
  /// A joint decision (decision rules "joint" and "team"): per entry of `agents`, its node or -1
  /// (keep its target), given each one's state and the valid nodes; `idle` lists the agents that
  /// need a target now. The default throws PlanningError.
  virtual std::vector<int> choose_jointly(const sim::World& world, std::span<const int> agents,
                                          std::span<const int> idle,
                                          const std::vector<FeatureMatrix>& states,
                                          std::span<const std::uint8_t> valid);
  virtual void on_event(const sim::World& /*world*/) {}
  virtual void on_all_explored(const sim::World& /*world*/) {}
};

/// The greedy choice of the joint and team rules: Q(s_r, v) for each row's state under
/// network_of(r), then max_q_assignment over the valid nodes (valid[v] != 0). Per row, its node
/// or -1. `ws`, `q` and `matrix` are reused buffers.
std::vector<int> greedy_joint_choice(const std::function<const ChebGcn&(int)>& network_of,
                                     const ScaledLaplacian& op,
                                     const std::vector<FeatureMatrix>& states,
                                     std::span<const std::uint8_t> valid, ChebGcn::Workspace& ws,
                                     ChebGcn::Vector& q, std::vector<float>& matrix);

/// The mean region-graph edge length (cells, at least 1): the distance unit of the rewards and of
/// the paper+territory features.
double mean_edge_length(const seg::RegionGraph& graph);

/// MAG-DQN (Luo, Tian, Wang, Li and Liu 2019, IEEE ICA, "Multi-agent exploration of known
/// indoor maps with graph neural networks", Sections II-C and III-B): each idle agent picks the
/// region-graph node with the largest Q(s_i, v) of a Chebyshev graph-convolutional Q-network,
/// where s_i holds, per node, the one-hot {unexplored, explored, occupied or targeted by another
/// agent, occupied by agent i} (feature set "paper"; see FeatureSet for the richer sets).
///
/// Built on plan::GraphPlanner, so the explored rule, the replanning when a target node becomes
/// explored, and the clean-up fallback are exactly those of the Hungarian baseline.
///
/// Decisions (decision rule "sequential", the paper's): idle agents decide in index order; each
/// sees the nodes chosen by the agents before it (and the targets of busy agents, and the nodes
/// other agents stand in) as "another agent", the paper's state. The argmax runs over the
/// unexplored nodes that no other agent targets (masking; the paper does not say, and an explored
/// or already targeted node only adds distance); when none is left the agent waits and is asked
/// again at the next event, as under Hungarian. Path distances (feature sets paper+distance and
/// extended) are the region graph's centre-to-centre distances from the node the agent stands in;
/// paper+territory uses the grid path distance from the agent's cell (the cell it enters next when
/// moving) to each node's centre, as Hungarian's costs, and the same from the nearest other agent.
/// Deviation from the paper: decisions are asynchronous (continuous time), not in lock-step rounds.
///
/// Decision rule "joint" (ChebGcnConfig::decision, from the model file; an extension): the idle
/// agents of an event are assigned together, maximising the sum of their Q(s_i, v_i) over the
/// nodes no busy agent targets (max_q_assignment), instead of one after the other; states as
/// under "sequential" without the pending choices.
///
/// Decision rule "team" (also an extension): at every
/// decision event the whole team is re-assigned, as by the Hungarian baseline, maximising the
/// sum of Q(s_i, v_i) over distinct unexplored nodes (max_q_assignment); s_i marks only the
/// nodes the other agents stand in as "another agent" (their targets are being re-decided). An
/// agent whose node is its current target keeps going; one left without a node (more agents than
/// nodes) keeps its target. With the paper+territory features, a distance prior of weight W and a
/// zero network, Q(s_i, v) = -W d_i(v) / e, so the rule is exactly the Hungarian baseline's.
///
/// The same weights serve every graph and team size. Not thread-safe: one per trial.
class MagDqnPlanner final : public plan::GraphPlanner {
 public:
  /// Loads the model from config.model_path. Throws ConfigError when no path is given and one
  /// InputError (see load_model) for a missing, truncated or mismatched file; `expected`, when
  /// given, is the shape the caller requires (another feature set or K is refused). When the
  /// path ends in model.json, model-agent1.json, model-agent2.json, ... beside it (a
  /// decentralised model) are loaded too, each checked against model.json's shape.
  explicit MagDqnPlanner(const plan::PlannerConfig& config,
                         const std::optional<ChebGcnConfig>& expected = std::nullopt);
  /// Uses a network in memory (trainer, evaluation). `hook`, when not null, makes the decisions
  /// instead of the greedy argmax and must outlive the planner.
  MagDqnPlanner(const plan::PlannerConfig& config, ChebGcn network, DecisionHook* hook = nullptr);

  std::string name() const override { return "magdqn"; }
  plan::Capabilities capabilities() const override;
  /// As GraphPlanner::reset, and computes the graph's operator unless set_operator() gave one
  /// for this graph.
  void reset(const plan::Problem& problem) override;
  plan::PlanResult plan(const sim::World& world, std::span<const int> idle_agents) override;
  bool on_agent_step(const sim::World& world, int agent) override;

  /// Acts with another decision rule than the model's ("sequential", "joint" or "team"; the
  /// trainer's TrainConfig::train_decision). Throws ConfigError for another name.
  void set_decision_rule(const std::string& rule);
  /// Makes the next reset() on `graph` use `op` (the trainer shares one per map).
  void set_operator(const seg::RegionGraph* graph, std::shared_ptr<const ScaledLaplacian> op);
  const std::shared_ptr<const ScaledLaplacian>& graph_operator() const { return operator_; }
  const ChebGcn& network() const { return network_; }
  /// The network that decides for `agent`: a switched model's crowded network in a crowded
  /// episode; else agent k's of a decentralised model (model-agent<k>.json beside model.json);
  /// else the shared one (agents beyond the model's count use it too).
  const ChebGcn& network_for(int agent) const;
  /// Networks loaded besides the shared one (0 for a centralised model).
  int agent_network_count() const { return static_cast<int>(agent_networks_.size()); }
  FeatureSet feature_set() const { return features_; }

  /// The state of `agent` with `pending` nodes counting as targeted by another agent, into
  /// `out` (n x F). Call after the tracker is up to date (inside plan() or on_agent_step()).
  void build_state(const sim::World& world, int agent, std::span<const int> pending,
                   FeatureMatrix& out);

 protected:
  void assign_nodes(const sim::World& world, std::span<const int> idle_agents,
                    const std::vector<int>& available, plan::PlanResult& out) override;

 private:
  /// A loaded model file (load_any_model). A switched model: its sparse half decides while the
  /// episode's team has fewer than its threshold of agents per region-graph node, its crowded
  /// half from there on (fixed per episode at reset()). One network: as the constructor above,
  /// with the per-agent networks of a decentralised model beside it.
  MagDqnPlanner(const plan::PlannerConfig& config, std::variant<ChebGcn, SwitchedModel> model);

  ChebGcn network_;
  std::vector<ChebGcn> agent_networks_;  ///< agents 1.. of a decentralised model
  std::optional<ChebGcn> crowded_network_;  ///< a switched model's crowded half
  double crowding_threshold_ = 0.0;         ///< agents per node from which it decides
  bool crowded_ = false;                    ///< this episode's team is crowded
  FeatureSet features_;
  DecisionHook* hook_ = nullptr;
  const seg::RegionGraph* operator_graph_ = nullptr;
  std::shared_ptr<const ScaledLaplacian> operator_;
  void report_all_explored(const sim::World& world);

  void assign_jointly(const sim::World& world, std::span<const int> idle_agents,
                      const std::vector<int>& available, plan::PlanResult& out);

  bool all_explored_reported_ = false;
  bool team_ = false;
  bool joint_ = false;
  std::vector<int> rows_;
  std::vector<FeatureMatrix> team_states_;
  std::vector<float> team_q_;
  // Reused buffers.
  std::vector<std::uint8_t> explored_;
  std::vector<int> others_;
  std::vector<double> distance_;
  std::vector<double> other_distance_;
  double distance_unit_ = 1.0;
  // paper+territory+frontier: per agent, the distance to each node's nearest undetected cell,
  // computed once per decision event (world time, detected count).
  void update_frontier_distances(const sim::World& world);
  std::optional<std::pair<double, std::size_t>> frontier_stamp_;
  std::vector<std::vector<double>> agent_frontier_;
  std::vector<double> other_frontier_;
  std::vector<double> undetected_;
  std::vector<double> segment_cells_;
  std::vector<std::uint8_t> valid_;
  std::vector<int> pending_;
  FeatureMatrix state_;
  ChebGcn::Workspace workspace_;
  ChebGcn::Vector q_;
};

}  // namespace magex::learn
