// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "magex/core/cell.hpp"
#include "magex/core/rng.hpp"
#include "magex/env/environment.hpp"
#include "magex/env/reward.hpp"
#include "magex/learn/cheb_gcn.hpp"
#include "magex/learn/dqn_learner.hpp"
#include "magex/learn/epsilon_schedule.hpp"
#include "magex/learn/node_features.hpp"
#include "magex/learn/replay_buffer.hpp"
#include "magex/learn/scaled_laplacian.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/plan/planner.hpp"
#include "magex/seg/region_graph.hpp"
#include "magex/sim/episode.hpp"
#include "magex/sim/sim_config.hpp"

namespace magex::learn {

// The environment's reward names, as a training config uses them (env/reward.hpp).
using env::parse_reward;
using env::RewardKind;
using env::to_string;

/// How a transition lasting tau time units is discounted.
enum class DiscountMode {
  kPerDecision,  ///< "decision": gamma per transition, whatever its length (default)
  kElapsed,      ///< "elapsed": gamma^(tau / mean edge length)
};
std::string to_string(DiscountMode mode);
DiscountMode parse_discount_mode(const std::string& name);

/// One shared network for every agent, or one per agent index.
enum class TrainMode {
  kCentralised,    ///< one network trained on every agent's transitions
  kDecentralised,  ///< network i chooses for and learns from agent i only
};
std::string to_string(TrainMode mode);
TrainMode parse_train_mode(const std::string& name);

/// Settings of a MAG-DQN training run (Algorithm 2 of Luo et al. 2019, asynchronous).
struct TrainConfig {
  ChebGcnConfig network;  ///< the shape; network.feature_set is the FeatureSet's name
  DqnConfig dqn;          ///< lr 0.01, gamma 0.7, batch 32, target sync, loss, Double DQN
  std::int64_t episodes = 800;
  double epsilon_start = 0.95;  ///< in [0, 1]
  double epsilon_end = 0.05;    ///< in [0, 1]
  int agents_min = 1;           ///< team size drawn uniformly in [agents_min, agents_max]
  int agents_max = 10;
  /// Draw only teams of at least this many agents per region-graph node on each map: the team
  /// size is drawn in [max(agents_min, the least such size), agents_max] (agents_max when even
  /// it is below). 0 = off; >= 0. For the crowded half of a switched model.
  double min_agents_per_node = 0.0;
  TrainMode mode = TrainMode::kCentralised;
  RewardKind reward = RewardKind::kDistance;
  double coverage_weight = 1.0;  ///< beta, >= 0
  double terminal_bonus = 1.0;   ///< added to every agent's last transition when all is explored
  DiscountMode discount_mode = DiscountMode::kPerDecision;
  std::int64_t max_decisions = 100;  ///< the paper's cap of decisions per episode; 0 = none
  int updates_per_transition = 1;    ///< gradient steps per stored transition, >= 0
  /// Transitions per stored return: 1 = one-step TD (the paper's); n > 1 = agent i's next n
  /// transitions' rewards, each discounted by those before it, then the bootstrap from the
  /// n-th's s' (n-step Q-learning); 0 = no bootstrap, the return to the episode's end (Monte
  /// Carlo). Must be >= 0.
  int n_step = 1;
  /// When set, Adam's learning rate falls linearly from dqn.adam.learning_rate at episode 0 to
  /// this at the last episode (as epsilon does), so late updates move the weights less; unset =
  /// constant. Must be > 0.
  std::optional<double> learning_rate_end;
  /// The decision rule of the training episodes; empty = the model's (network.decision). The
  /// model file records network.decision, the rule the trained policy acts with (and the
  /// periodic greedy evaluation uses), so a policy can be trained under "joint" and act "team".
  std::string train_decision;
  /// W of the distance prior network.input_prior holds (learn::distance_prior of the feature
  /// set and W; 0 = none), kept so that the prior can be made again when the feature set
  /// changes. exp::training_params()' --features and --distance-prior rows set both.
  double distance_prior = 0.0;
  std::uint64_t seed = 1;
  /// Every episode starts here when set (tests, demonstrations); else a uniformly drawn cell
  /// inside some segment of the drawn map. Must then be such a cell on every map.
  std::optional<Cell> start;
  plan::PlannerConfig planner;  ///< explored rule (as in evaluation)
  sim::SimConfig sim;           ///< sensor range, coverage target
  /// Throws ConfigError naming the first bad field.
  void validate() const;
  /// The epsilon schedule over `episodes`.
  EpsilonSchedule epsilon() const;
  /// Adam's learning rate during 0-based episode `episode` (learning_rate_end's schedule).
  double learning_rate(std::int64_t episode) const;
  /// The environment of the training episodes: the network's features, train_decision (or the
  /// network's rule), the reward, the explored rule, and the simulator with max_decisions.
  env::EnvConfig training_environment() const;
  /// The environment of the greedy evaluation: the network's own rule, no decision cap, and no
  /// observations kept with the transitions.
  env::EnvConfig evaluation_environment() const;
};

/// A training map: a working map and its region graph (outliving the trainer).
using TrainingMap = env::EnvMap;

/// One row of train.csv.
struct EpisodeLog {
  std::int64_t episode = 0;
  std::string map;
  int agents = 0;
  double epsilon = 0.0;
  double episode_return = 0.0;  ///< sum of the rewards of every agent's transitions
  double mean_distance = 0.0;
  double coverage = 0.0;
  double loss = 0.0;  ///< mean batch loss of the episode's updates (0 when none)
  std::int64_t transitions = 0;
  std::int64_t updates = 0;
  sim::EpisodeStatus status = sim::EpisodeStatus::kStalled;
};

/// A closed transition as the trainer saw it (for tests and diagnostics).
struct TransitionRecord {
  int agent = 0;
  int action = 0;
  double start_time = 0.0;
  double end_time = 0.0;
  double reward = 0.0;
  double discount = 0.0;
  bool done = false;
};

/// A closed transition an actor collected (Trainer::collect_episode) for a learner: the network
/// that learns from it and the map it was taken on (an index into the trainer's maps).
struct CollectedTransition {
  int network = 0;
  std::uint32_t map = 0;
  Transition transition;  ///< its graph is the collector's; Trainer::learn sets its own
};

/// One greedy comparison on a held-out start.
struct EvalRow {
  std::string map;
  int agents = 0;
  int trial = 0;
  double magdqn_distance = 0.0;  ///< mean distance per agent
  double hungarian_distance = 0.0;
  double magdqn_coverage = 0.0;
};

/// MAG-DQN training (Algorithm 2 of Luo, Subagdja, Wang and Tan 2019, with asynchronous
/// decisions) driving the environment: each episode draws (from the seed and the episode number
/// alone) a map, a team size and a start cell, resets an env::Environment on them and answers
/// its turns epsilon-greedily (QChooser) with each agent's network. The trainer owns what is
/// learned: every transition the environment closes is discounted (gamma per decision, or
/// gamma^(tau / mean edge length)), folded into an n-step return (NStepReturns) and pushed into
/// the replay memory of its agent's network; updates_per_transition DQN updates follow once the
/// memory holds a batch. Learning happens as each transition closes, before the agent's next
/// choice. Deterministic for a seed; not thread-safe.
class Trainer {
 public:
  /// Validates the config, builds each map's graph operator and the networks.
  Trainer(const TrainConfig& config, std::vector<TrainingMap> maps);
  ~Trainer();
  Trainer(const Trainer&) = delete;
  Trainer& operator=(const Trainer&) = delete;

  /// Starts every network (and its target) from `network` (fine-tuning a saved model).
  /// Precondition: same shape as config().network (load it with that as `expected`).
  void set_initial_network(const ChebGcn& network);
  /// Runs the next episode and returns its log row.
  EpisodeLog run_episode();
  /// Episodes run so far (the next episode's number).
  std::int64_t episode() const { return episode_; }
  const TrainConfig& config() const { return config_; }
  /// Networks: 1 (centralised) or agents_max (decentralised).
  int num_networks() const { return static_cast<int>(learners_.size()); }
  const ChebGcn& network(int index = 0) const;
  /// The networks whose learned part adds one constant to their prior on the states of their
  /// replay memory (adds_only_a_constant on its first 256): their ReLU units died, and gradient
  /// descent cannot revive them. Empty when every network still depends on its input.
  std::vector<int> constant_networks() const;
  /// The transitions closed during the last episode, in closing order.
  const std::vector<TransitionRecord>& last_transitions() const { return records_; }

  // The actor/learner split of a distributed run (magex::dist, docs/distributed.md): actors play
  // with a recent copy of the parameters, the learner stores what they collected and updates.
  /// Runs episode number `episode` as run_episode() would draw it (map, team size, start,
  /// epsilon) with the current networks, but learns nothing: the closed transitions are
  /// appended to `out` in closing order. The episode counter does not move.
  EpisodeLog collect_episode(std::int64_t episode, std::vector<CollectedTransition>& out) const;
  /// Stores a transition in its network's replay memory, then runs updates_per_transition
  /// updates once the memory holds a batch, sampling with `rng`, exactly as run_episode() does
  /// for each transition it closes. Adds each update's batch loss to `loss_sum`; returns the
  /// number of updates.
  std::int64_t learn(CollectedTransition transition, Rng& rng, double& loss_sum);
  /// Each training map's graph operator, in the order of the maps.
  const std::vector<std::shared_ptr<const ScaledLaplacian>>& graph_operators() const {
    return operators_;
  }
  /// Every network's online parameters, network 0 first, concatenated.
  std::vector<float> parameters() const;
  /// Sets every online network from parameters() of a trainer with the same config (the target
  /// networks are left alone: an actor only acts).
  void set_parameters(std::span<const float> values);
  /// Sets the episode counter (a learner counts the episodes it has learned from).
  void set_episode(std::int64_t episode) { episode_ = episode; }
  /// Greedy MAG-DQN (network 0, or network i for agent i when decentralised, as trained) in the
  /// evaluation environment against Hungarian on `trials` held-out starts per map and team size.
  std::vector<EvalRow> evaluate(int trials, const std::vector<int>& team_sizes) const;

  /// Writes networks, target networks, optimiser state, update counts, the replay memories and
  /// the episode counter to `path` (binary, atomically). Randomness is derived from the seed and
  /// the episode number, so a resumed run continues exactly as an uninterrupted one.
  void save_checkpoint(const std::filesystem::path& path) const;
  /// Restores a checkpoint written with the same config and maps. Throws InputError for a
  /// missing, truncated or foreign file.
  void load_checkpoint(const std::filesystem::path& path);

 private:
  class EpisodeSink;
  int network_for(int agent) const;
  /// Episode `episode`: learning into `learning` (null: not), or collecting into `collect`.
  EpisodeLog play(std::int64_t episode, Trainer* learning,
                  std::vector<CollectedTransition>* collect,
                  std::vector<TransitionRecord>* records) const;

  TrainConfig config_;
  std::vector<TrainingMap> maps_;
  std::vector<std::shared_ptr<const ScaledLaplacian>> operators_;
  std::vector<std::unique_ptr<DqnLearner>> learners_;
  std::vector<std::unique_ptr<ReplayBuffer>> replays_;
  std::int64_t episode_ = 0;
  std::vector<TransitionRecord> records_;
  std::vector<const Transition*> batch_;  ///< learn()'s sampled batch
};

}  // namespace magex::learn
