// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "magex/learn/adam.hpp"
#include "magex/learn/cheb_gcn.hpp"
#include "magex/learn/replay_buffer.hpp"
#include "magex/learn/td_loss.hpp"

namespace magex::learn {

/// Settings of the DQN update; defaults are the paper's where it gives them (learning rate 0.01,
/// discount 0.7) and magex's choices elsewhere (docs/learning.md).
struct DqnConfig {
  AdamConfig adam;                         ///< optimiser (lr 0.01)
  TdLoss loss = TdLoss::kSquared;          ///< the paper's squared TD error; Huber as an option
  double huber_delta = 1.0;                ///< kappa of the Huber loss
  int batch_size = 32;                     ///< transitions per update
  std::size_t replay_capacity = 10000;     ///< transitions kept in the replay memory
  std::int64_t target_sync_updates = 100;  ///< copy the online net to the target every N updates
  bool double_dqn = false;  ///< argmax with the online net, value with the target (van Hasselt 2016)
  bool mask_invalid_actions = true;  ///< restrict max/argmax over s' to Transition::next_valid
  double discount = 0.7;  ///< gamma; the trainer turns it into Transition::discount
  /// Throws ConfigError naming the first bad field (includes adam.validate()).
  void validate() const;
};

/// Whether the network's learned part adds one constant to its Q-values on the first `samples`
/// states held in `memory`: Q(s, v) minus the input prior's term spreads by at most 1e-5 of its
/// largest magnitude (or of 1) over every node of those states. Then every ReLU unit of the last
/// layer is dead there and the greedy policy is the prior's alone (Hungarian's costs under the
/// distance prior). False for an empty memory.
bool adds_only_a_constant(const ChebGcn& network, const ReplayBuffer& memory,
                          std::size_t samples);

/// Deep Q-learning with experience replay and a periodically synced target network (Mnih et
/// al. 2015, Nature, "Human-level control through deep reinforcement learning"), optionally
/// Double DQN (van Hasselt, Guez and Silver 2016, AAAI). TD target
/// y = r + discount * max_a' Q_target(s', a') (0 bootstrap when done or when s' has no valid
/// action); the loss is taken on the chosen actions only. Both networks and all buffers live
/// here, so an update allocates nothing once the batch shapes have been seen. Not thread-safe.
class DqnLearner {
 public:
  /// A fresh online network from `seed` and a target copy of it. Validates both configs.
  DqnLearner(const ChebGcnConfig& network, const DqnConfig& config, std::uint64_t seed);
  /// Continues from an existing network (a loaded model); the target starts as a copy.
  DqnLearner(ChebGcn network, const DqnConfig& config);

  /// One gradient step on a batch (any mix of graphs; samples sharing a graph are batched
  /// together). Syncs the target every target_sync_updates updates. Returns the batch loss
  /// before the step. Precondition: batch non-empty, feature widths match the network.
  double update(std::span<const Transition* const> batch);
  /// The TD targets y_b of a batch under the current networks, without learning.
  void td_targets(std::span<const Transition* const> batch, std::span<float> targets);
  /// Copies the online parameters into the target network.
  void sync_target();

  const ChebGcn& online() const { return online_; }
  const ChebGcn& target() const { return target_; }
  /// Mutable access for restoring checkpoints; call sync_target() after replacing parameters.
  ChebGcn& online() { return online_; }
  ChebGcn& target() { return target_; }
  const DqnConfig& config() const { return config_; }
  Adam& optimizer() { return adam_; }
  const Adam& optimizer() const { return adam_; }
  /// Updates performed so far.
  std::int64_t updates() const { return updates_; }
  /// Sets the update counter (checkpoint restore; the target sync phase follows it).
  void restore_updates(std::int64_t updates) { updates_ = updates; }
  /// L2 norm of the last update's gradient, before clipping.
  double last_gradient_norm() const { return last_gradient_norm_; }

 private:
  void group_by_graph(std::span<const Transition* const> batch);

  DqnConfig config_;
  ChebGcn online_;
  ChebGcn target_;
  Adam adam_;
  std::int64_t updates_ = 0;
  double last_gradient_norm_ = 0.0;
  // Reused buffers.
  std::vector<const ScaledLaplacian*> group_graphs_;
  std::vector<int> group_of_;
  std::vector<int> members_;
  std::vector<const FeatureMatrix*> states_;
  std::vector<std::span<const std::uint8_t>> masks_;
  std::vector<int> actions_;
  std::vector<float> targets_;
  std::vector<float> q_;
  std::vector<float> grad_q_;
  std::vector<float> gradient_;
  ChebGcn::Matrix q_next_;
  ChebGcn::Matrix q_next_online_;
  ChebGcn::Vector q_chosen_;
  ChebGcn::Workspace eval_workspace_;
  ChebGcn::Workspace eval_online_workspace_;
  std::vector<ChebGcn::Workspace> train_workspaces_;
  std::vector<std::vector<int>> group_members_;
};

}  // namespace magex::learn
