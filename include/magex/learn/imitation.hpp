// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "magex/learn/adam.hpp"
#include "magex/learn/cheb_gcn.hpp"
#include "magex/learn/demonstration.hpp"

namespace magex::learn {

/// The regression loss on teacher values.
enum class ValueLoss {
  kSquared,  ///< "squared": (Q - y)^2 / 2
  kHuber,    ///< "huber": Huber with kappa = 1
};
std::string to_string(ValueLoss loss);
/// Parses "squared" or "huber"; ConfigError naming the key 'value_loss' otherwise.
ValueLoss parse_value_loss(const std::string& name);

/// Settings of a supervised (imitation) training run.
struct ImitationConfig {
  ChebGcnConfig network;  ///< the shape (feature set and count must be the demonstrations')
  AdamConfig adam;        ///< lr 0.01 by default, as DQN
  int epochs = 20;        ///< passes over the training rows
  int batch_size = 32;    ///< rows (agent, turn) per minibatch, >= 1
  /// Softmax temperature of the choice and listwise losses (> 0): p(v) ~ exp(Q(s, v) / T).
  double temperature = 1.0;
  /// Weight of the cross-entropy of the teacher's choice under the softmax over the row's valid
  /// nodes (>= 0).
  double choice_weight = 1.0;
  /// Weight of the regression of Q(s, v) on the teacher's value of v (rows with values; >= 0).
  double value_weight = 0.0;
  ValueLoss value_loss = ValueLoss::kHuber;
  /// Weight of the listwise loss (>= 0): the cross-entropy between the softmax of the teacher's
  /// values and that of Q over the same candidates (ListNet, Cao et al. 2007, top-one form).
  double listwise_weight = 0.0;
  /// Share of the episodes held out for the validation loss, in [0, 1): episode e is held out
  /// when a uniform draw from (seed, e) falls below it.
  double validation_fraction = 0.1;
  std::uint64_t seed = 1;
  /// Throws ConfigError naming the first bad field.
  void validate() const;
};

/// One supervised sample: row `row` of turn `turn` of episode `episode` (indices into a
/// Demonstrations), with a teacher's choice or values to learn from.
struct ImitationSample {
  std::uint32_t episode = 0;
  std::uint32_t turn = 0;
  std::uint32_t row = 0;
};

/// The loss of one row and its gradient d loss / d Q over the row's n nodes. `q` is Q(s, .) at
/// every node; `valid` the turn's mask; `choice` the teacher's node or -1; `value_nodes` /
/// `values` the row's candidate values (possibly empty). Returns the weighted sum of the
/// config's losses and writes `grad` (size n; zero at nodes no loss reads). For tests and the
/// trainer.
double imitation_row_loss(const ImitationConfig& config, std::span<const double> q,
                          std::span<const std::uint8_t> valid, int choice,
                          std::span<const int> value_nodes, std::span<const float> values,
                          std::span<double> grad);

/// `a`'s episodes then `b`'s in one set (b's map indices moved past a's maps), and per episode
/// whether it came from `b`. The two must share feature set, F and decision rule (InputError
/// naming `b_source` otherwise).
std::pair<Demonstrations, std::vector<bool>> merge_demonstrations(Demonstrations a,
                                                                  Demonstrations b,
                                                                  const std::string& b_source);

/// One epoch's figures.
struct ImitationEpoch {
  int epoch = 0;                 ///< 1-based
  double train_loss = 0.0;       ///< mean row loss over the epoch's minibatches
  double validation_loss = 0.0;  ///< mean row loss on the held-out rows (0 when none)
  /// Held-out rows whose teacher choice the student's decision reproduces (the turn's masked
  /// argmax, or for a turn of distinct nodes the max-Q assignment), over held-out rows with a
  /// choice; 0 when none.
  double validation_agreement = 0.0;
  std::int64_t train_rows = 0;
  std::int64_t validation_rows = 0;
};

/// Supervised training of a ChebGcn Q-network on demonstrations: minibatches of rows (each
/// minibatch from one map, so it is one batched forward and backward on that map's graph), the
/// losses of imitation_row_loss, Adam. Under the joint and team rules a turn's choices are one
/// assignment of distinct nodes, so the choice loss of row r runs over the valid nodes that the
/// teacher gave no other row of the turn (the pseudo-likelihood of the assignment, Besag 1975:
/// in an optimal assignment each row's node is the best of those); rows of identical
/// observations with different labels (agents standing together) are then consistent. Each epoch's
/// order comes from (seed, epoch) alone, so a run is deterministic for a seed and a resumed run
/// continues exactly as an uninterrupted one.
class ImitationTrainer {
 public:
  /// Validates the config against the demonstrations' feature set and count; builds the network
  /// from the seed (or takes `initial`, which must have the config's shape). With an input prior
  /// (fixed or learned) and no initial network, the head starts at zero, so the untrained
  /// student is the prior (as `magex train` starts). The network records the demonstrations'
  /// target semantics (DemoHeader::graph_target); an initial network trained under others is
  /// refused (ConfigError).
  /// `held_out`, when given (one flag per episode), says which episodes are held out instead of
  /// validation_fraction's draw (episodes from validation-split maps, merge_demonstrations).
  ImitationTrainer(const ImitationConfig& config, std::shared_ptr<const Demonstrations> demos,
                   std::optional<ChebGcn> initial = std::nullopt,
                   std::optional<std::vector<bool>> held_out = std::nullopt);
  /// Runs the next epoch and returns its figures.
  ImitationEpoch run_epoch();
  /// Epochs run so far.
  int epoch() const { return epoch_; }
  const ChebGcn& network() const { return network_; }
  const ImitationConfig& config() const { return config_; }
  /// The held-out figures of the current network (loss and agreement), as run_epoch reports.
  ImitationEpoch evaluate() const;
  /// Training and held-out rows.
  std::span<const ImitationSample> train_samples() const { return train_; }
  std::span<const ImitationSample> validation_samples() const { return validation_; }
  /// The mean loss of the current network over `samples`.
  double mean_loss(std::span<const ImitationSample> samples) const;
  /// Writes network, Adam's state and the epoch counter (binary, atomically).
  void save_checkpoint(const std::filesystem::path& path) const;
  /// Restores a checkpoint of a run with the same config and demonstrations; InputError for a
  /// missing, truncated or foreign file.
  void load_checkpoint(const std::filesystem::path& path);

 private:
  /// Loss of `samples` (all on map `map`) and, when `gradient` is not empty, its gradient added.
  double batch_loss(std::uint32_t map, std::span<const ImitationSample> samples,
                    std::span<float> gradient, ChebGcn::Workspace& ws) const;
  ImitationConfig config_;
  std::shared_ptr<const Demonstrations> demos_;
  ChebGcn network_;
  Adam adam_;
  int epoch_ = 0;
  std::vector<ImitationSample> train_;
  std::vector<ImitationSample> validation_;
  std::vector<float> gradient_;
  bool distinct_ = false;  ///< the demonstrations' rule gives each row a distinct node
  mutable std::vector<std::uint8_t> mask_;
  mutable ChebGcn::Workspace workspace_;
};

}  // namespace magex::learn
