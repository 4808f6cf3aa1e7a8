// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "magex/core/rng.hpp"
#include "magex/env/decision_rule.hpp"
#include "magex/env/node_features.hpp"
#include "magex/learn/cheb_gcn.hpp"
#include "magex/learn/model_file.hpp"
#include "magex/learn/scaled_laplacian.hpp"

namespace magex::learn {

/// Chooses nodes at the environment's turns (env::Turn) from Q-values: each row's Q(s, v) under
/// the network of its agent over the turn's valid nodes, then the masked argmax of a one-row
/// turn or, for a turn of distinct nodes (the joint and team rules), the assignment that
/// maximises the rows' summed Q (max_q_assignment). With epsilon > 0 it explores as MAG-DQN's
/// training does: a one-row turn is epsilon-greedy (Sutton and Barto 2018, section 2.2); in a
/// turn of distinct nodes each idle row, after the greedy assignment, takes with probability
/// epsilon a uniformly random valid node no other row got. Reuses its buffers: one per thread.
class QChooser {
 public:
  using NetworkOf = std::function<const ChebGcn&(int agent)>;
  /// Per row of `turn`, its node or -1 (no valid node left for it), into `out`.
  /// `observations`: the turn's rows x n x `width` floats (env::Environment::observations()).
  /// `rng` is needed (and drawn from) only when epsilon > 0.
  void choose(const env::Turn& turn, std::span<const float> observations, int width,
              const ScaledLaplacian& op, const NetworkOf& network_of, double epsilon, Rng* rng,
              std::vector<int>& out);

 private:
  ChebGcn::Workspace workspace_;
  ChebGcn::Vector q_;
  std::vector<FeatureMatrix> states_;
  std::vector<float> team_q_;
  std::vector<int> nodes_;
  std::vector<int> free_;
};

/// The greedy choice of the joint and team rules: Q(s_r, v) for each row's state under
/// network_of(r), then max_q_assignment over the valid nodes (valid[v] != 0). Per row, its node
/// or -1. `ws`, `q` and `matrix` are reused buffers.
std::vector<int> greedy_joint_choice(const std::function<const ChebGcn&(int)>& network_of,
                                     const ScaledLaplacian& op,
                                     const std::vector<FeatureMatrix>& states,
                                     std::span<const std::uint8_t> valid, ChebGcn::Workspace& ws,
                                     ChebGcn::Vector& q, std::vector<float>& matrix);

/// A trained MAG-DQN policy as a model file holds it: one shared network; or a decentralised
/// model's networks, agent k's in model-agent<k>.json beside model.json; or a switched model's
/// two halves, its sparse half deciding while the episode's team has fewer than its threshold of
/// agents per region-graph node, its crowded half from there on. Greedy (epsilon 0), through
/// QChooser. Not thread-safe: one per trial.
class Policy {
 public:
  /// One shared network.
  explicit Policy(ChebGcn network);
  /// A model file read once (load_any_model); `expected`, when given, is the shape the caller
  /// requires. When the path ends in model.json, model-agent1.json, model-agent2.json, ...
  /// beside it are loaded too, each checked against model.json's shape. Throws one InputError
  /// naming the file for a missing, truncated or mismatched one.
  static Policy load(const std::filesystem::path& path,
                     const std::optional<ChebGcnConfig>& expected = std::nullopt);

  /// The shared network (a switched model's sparse half).
  const ChebGcn& network() const { return network_; }
  /// The network that decides for `agent` in this episode: a switched model's crowded half in a
  /// crowded episode; else agent k's of a decentralised model; else the shared one (agents
  /// beyond the model's count use it too).
  const ChebGcn& network_for(int agent) const;
  /// Networks loaded besides the shared one (0 for a centralised model).
  int agent_network_count() const { return static_cast<int>(agent_networks_.size()); }
  /// The model's decision rule (ChebGcnConfig::decision).
  env::DecisionRule decision() const;
  /// Starts an episode of `num_agents` agents on a graph of `num_nodes` nodes (a switched
  /// model picks its half).
  void reset(int num_agents, int num_nodes);
  /// Greedy choices of a turn (see QChooser).
  void act(const env::Turn& turn, std::span<const float> observations, int width,
           const ScaledLaplacian& op, std::vector<int>& out);

 private:
  explicit Policy(std::variant<ChebGcn, SwitchedModel> model);

  ChebGcn network_;
  std::vector<ChebGcn> agent_networks_;     ///< agents 1.. of a decentralised model
  std::optional<ChebGcn> crowded_network_;  ///< a switched model's crowded half
  double crowding_threshold_ = 0.0;         ///< agents per node from which it decides
  bool crowded_ = false;                    ///< this episode's team is crowded
  QChooser chooser_;
};

}  // namespace magex::learn
