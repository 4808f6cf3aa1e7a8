// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "magex/exp/eval_runner.hpp"
#include "magex/learn/trainer.hpp"

namespace magex::exp {

/// The paper's Table I (Luo et al. 2019): average distance per agent over its three maps, for
/// 1 to 10 agents; rows Frontier, Graph-based Frontier, Hungarian, MAG-DQN.
struct PaperRow {
  std::string planner;  ///< our planner name for the same method
  std::string label;    ///< the paper's name
  double distance[10];
};
const std::vector<PaperRow>& paper_table1();

/// Everything `magex reproduce` runs: segmentation and Figure 3(d) of every map, MAG-DQN
/// training (centralised and decentralised), Figure 5, the Table I sweep with the trained model,
/// Figure 4, and REPORT.md tying them together.
struct ReproduceConfig {
  EvalConfig eval;                       ///< maps, team sizes, trials, planners, seeds
  /// MAG-DQN training on eval.maps plus `train_generated` generated plans, once per mode; team
  /// sizes and mode are set per run. train.episodes = 0 skips training, Figure 5 and "magdqn".
  learn::TrainConfig train;
  int train_generated = 8;
  std::int64_t train_eval_every = 0;     ///< greedy evaluation against Hungarian during training
  std::string figure5_map;               ///< a map name of eval.maps; empty: the second (or only)
  std::int64_t figure5_episodes = 800;   ///< per team size and mode (the paper's 800)
  std::int64_t figure5_last = 100;       ///< the paper's last 100
  int figure5_agents_max = 10;
  /// The model of Table I's and Figure 4's "magdqn"; empty: the centralised model this run
  /// trains. (--quick uses the committed models/magdqn.json, as the demo.)
  std::string table_model;
  std::string figure4_map;               ///< a map name of eval.maps; empty: the second (or only)
  int figure4_agents = 4;
  std::vector<std::string> figure4_planners = {"frontier", "graph-frontier", "hungarian", "mtsp"};
  bool quick = false;                    ///< recorded in the report
  void validate() const;
  /// What a rerun must share to reuse the folder (recorded in reproduce_config.json).
  nlohmann::json identity() const;
};

/// Wall time and whether a stage's earlier results were reused.
struct StageRecord {
  std::string name;
  double wall_s = 0.0;
  bool reused = false;
};

/// Runs the stages into `out_dir` (maps/<name>/, eval/, figures/, REPORT.md, manifest.json).
/// A rerun with the same folder reuses finished stages and trials; a folder of another
/// configuration is refused (InputError). Progress goes to stderr.
std::vector<StageRecord> run_reproduce(const ReproduceConfig& config,
                                       const std::filesystem::path& out_dir,
                                       const std::string& command_line = "");

/// The shared dataset's maps folder: $MAGEX_SHARED_DIR/maps, else ../shared/maps from the
/// working directory; empty when neither exists.
std::optional<std::filesystem::path> find_shared_maps();

}  // namespace magex::exp
