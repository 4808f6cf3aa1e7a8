// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "magex/exp/map_source.hpp"
#include "magex/exp/segmentation_settings.hpp"
#include "magex/exp/trial.hpp"
#include "magex/learn/trainer.hpp"

namespace magex::exp {

/// One MAG-DQN training run into a folder (what `magex train` and reproduce's training stage
/// do): the maps, the trainer's config, checkpoints, logs and the greedy evaluation.
struct TrainingRunConfig {
  learn::TrainConfig train;
  std::vector<MapSource> maps;         ///< files and generated plans, in training order
  /// Generated office plans trained on after `maps` (generated_training_maps of train.seed;
  /// `train --generated`), >= 0; recorded as "generated" when not 0.
  int generated = 0;
  SegmentationSettings segmentation;
  std::int64_t checkpoint_every = 50;  ///< episodes between checkpoints (>= 1)
  std::int64_t eval_every = 0;         ///< episodes between greedy evaluations; 0 = none
  /// Episodes between kept copies of the models, DIR/snapshots/model-<episode>.json (and
  /// model-agent<k>-<episode>.json when decentralised), for choosing among them later; 0 = none.
  std::int64_t snapshot_every = 0;
  int eval_trials = 3;                 ///< held-out starts per map and team size (>= 1)
  std::vector<int> eval_agents = {2, 5};
  std::int64_t stop_after = 0;  ///< stop (with a checkpoint) after N episodes; 0 = to the end
  bool resume = false;          ///< continue from DIR/checkpoint.bin when it exists
  std::optional<std::filesystem::path> initial_model;  ///< fine-tune this model
  nlohmann::json manifest_config;  ///< the settings recorded in manifest.json, as the caller names them
  /// `maps`, then the `generated` plans: the maps the run trains on, in order.
  std::vector<MapSource> training_maps() const;
  void validate() const;
};

/// The option table of a training run's own settings that are part of its identity: --generated
/// (docs/cli.md). The run's other settings (checkpoints, evaluation, --stop-after) are the
/// command's and do not change what is learned.
const params::Table<TrainingRunConfig>& training_run_params();

/// The training maps `count` generated office plans add: seeds from (root seed, "floorplan", g),
/// 50-120 cells a side (map::random_floorplan_config).
std::vector<MapSource> generated_training_maps(std::uint64_t seed, int count);

/// What a run did.
struct TrainingRunResult {
  std::int64_t episodes_done = 0;  ///< the trainer's episode counter at the end
  std::int64_t ran = 0;            ///< episodes run by this call
  double wall_s = 0.0;
};

/// The option table of a training's settings (docs/cli.md): --episodes, the network (--features
/// with --distance-prior, which also set the input count and the prior; --widths, the order, the
/// state value, --decision, --train-decision), the reward and its weights, the discount, the
/// DQN's (--gamma, --lr, --lr-end, --batch, --target-sync, --replay, --loss, --double-dqn,
/// --no-mask), exploration, the caps, --n-step, --min-agents-per-node and --seed.
const params::Table<learn::TrainConfig>& training_params();

/// A training config as JSON (the manifest's record and reproduce's identity): every setting that
/// changes what is learned, under the names of `magex train`'s options.
nlohmann::json training_identity(const learn::TrainConfig& config);

/// Columns of train.csv and eval.csv.
inline constexpr const char* kTrainCsvHeader =
    "episode,map,agents,epsilon,return,mean_distance,coverage,loss,transitions,updates,status";
inline constexpr const char* kTrainEvalCsvHeader =
    "episode,map,agents,trial,magdqn_distance,hungarian_distance,magdqn_coverage";

/// One train.csv row (no wall times, so a seed gives a byte-identical file).
std::string train_csv_row(const learn::EpisodeLog& log);

/// Keeps the header and the rows of `path` whose episode (first column) is below `episode`, and
/// drops a torn last line; writes the header alone when the file is absent. Atomic.
void truncate_training_log(const std::filesystem::path& path, const char* header,
                           std::int64_t episode);

/// Writes model<suffix>.json (network 0) and model-agent<k><suffix>.json (decentralised
/// networks 1..).
void save_models(const learn::Trainer& trainer, const std::filesystem::path& dir,
                 const std::string& suffix = "");

/// The maps of a run, prepared (loaded, segmented), and a trainer on them, started from
/// config.initial_model when given. Validates the config; logs each map unless `quiet`.
struct PreparedTraining {
  std::vector<PreparedMap> maps;
  std::unique_ptr<learn::Trainer> trainer;
};
PreparedTraining prepare_training(const TrainingRunConfig& config, bool quiet = false);

/// Where a run's episodes come from. Without one the trainer runs them itself; a distributed
/// learner (magex::dist) receives them from actors and learns from their transitions.
class EpisodeSource {
 public:
  virtual ~EpisodeSource() = default;
  /// Called once, after any checkpoint is loaded, with the episode to stop before (> the
  /// trainer's counter when episodes are left, else equal: nothing to run).
  virtual void begin(learn::Trainer& trainer, std::int64_t end_episode) = 0;
  /// The next finished episode's log; the trainer's episode counter has moved past it.
  virtual learn::EpisodeLog next(learn::Trainer& trainer) = 0;
  /// Called after the last episode: may add to the manifest's config.
  virtual void finish(nlohmann::json& manifest_config) = 0;
};

/// Trains into `dir` (which must exist): prepares the maps, resumes from DIR/checkpoint.bin when
/// config.resume, appends train.csv (and eval.csv) row by row, writes the models and the
/// checkpoint every checkpoint_every episodes and at the end, and manifest.json. Progress on
/// stderr. Throws what the readers and configs throw. `source`, when given, supplies the
/// episodes instead of the trainer (see EpisodeSource); the files are the same.
TrainingRunResult run_training(const TrainingRunConfig& config, const std::filesystem::path& dir,
                               const std::string& command_line = "",
                               EpisodeSource* source = nullptr);

}  // namespace magex::exp
