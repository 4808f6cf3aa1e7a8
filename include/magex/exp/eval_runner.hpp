// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "magex/exp/map_source.hpp"
#include "magex/exp/trials_csv.hpp"
#include "magex/plan/planner.hpp"
#include "magex/exp/segmentation_settings.hpp"
#include "magex/sim/sim_config.hpp"

namespace magex::exp {

/// An evaluation sweep: every planner on every map for every team size, `trials` random starts
/// each (the same starts for every planner and team size).
struct EvalConfig {
  std::vector<MapSource> maps;
  int agents_min = 1;
  int agents_max = 10;
  int trials = 20;
  std::vector<std::string> planners = {"frontier", "graph-frontier", "hungarian", "mtsp"};
  std::uint64_t seed = 0;
  sim::SimConfig sim;
  plan::PlannerConfig planner;
  SegmentationSettings segmentation;
  int threads = 0;          ///< 0: all cores; results do not depend on it
  bool wall_time = true;    ///< fill trials.csv's wall_s (the only column that varies run to run)
  bool fail_fast = false;   ///< stop at the first failed trial instead of recording it
  /// Throws ConfigError: empty or inverted agent range, zero trials, unknown or no planners.
  void validate() const;
  /// Everything that determines the results (not threads): compared on resume.
  nlohmann::json identity() const;
};

/// What a sweep did.
struct EvalOutcome {
  std::vector<TrialRow> rows;  ///< every trial, in job order (map, planner, agents, trial)
  int ran = 0;                 ///< trials run now
  int reused = 0;              ///< trials found finished in the output folder
  double wall_s = 0.0;
};

/// Runs the sweep into `out_dir`: trials.csv (each row appended as its trial finishes, rewritten
/// in job order at the end), summary.md, summary.csv, eval_config.json, manifest.json. Rerunning
/// with the same folder skips finished trials; a folder holding results of another
/// configuration is refused (InputError). Progress goes to stderr.
EvalOutcome run_eval(const EvalConfig& config, const std::filesystem::path& out_dir,
                     const std::string& command_line = "");

/// The agent counts of a config, agents_min..agents_max.
std::vector<int> team_sizes(const EvalConfig& config);

}  // namespace magex::exp
