// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "magex/exp/map_source.hpp"
#include "magex/exp/segmentation_settings.hpp"
#include "magex/learn/trainer.hpp"

namespace magex::exp {

/// The paper's Figure 5 (Luo et al. 2019): for each mode and team size, MAG-DQN trained from
/// scratch on one map, and the mean distance per agent of its last training episodes.
struct LearningCurvesConfig {
  learn::TrainConfig train;  ///< episodes, features, reward, seed; team size set per run
  MapSource map;
  SegmentationSettings segmentation;
  std::vector<learn::TrainMode> modes = {learn::TrainMode::kCentralised,
                                         learn::TrainMode::kDecentralised};
  int agents_min = 1;
  int agents_max = 10;
  std::int64_t last = 100;  ///< episodes at the end that are averaged, in [1, episodes]
  int threads = 1;          ///< trainings run at once; 0 = all cores (results do not depend on it)
  void validate() const;
};

/// One point of Figure 5.
struct CurvePoint {
  std::string mode;
  int agents = 0;
  double mean_distance = 0.0;  ///< over the last episodes, cells
  double std_distance = 0.0;
  double coverage = 0.0;
};

/// Columns of figure5.csv.
inline constexpr const char* kFigure5CsvHeader =
    "mode,agents,episodes,last,mean_distance,std_distance,coverage";

/// Trains every (mode, team size) into `dir`/figure5.csv, one durable row per finished training
/// (rows already there are kept, so a rerun resumes), up to `threads` trainings at once, then
/// rewrites the file in mode, then team-size order and plots `dir`/figure5.png. Returns the
/// points in that order. Each training depends only on the seed, so neither the thread count
/// nor an interruption changes a number. Progress on stderr. `dir`/manifest.json records the
/// settings (training_identity, the map's name, the segmentation and `last`); a rerun into a
/// folder that holds rows refuses other settings (the modes and team sizes may change: rows are
/// per mode and team size) with one line naming the option and both values.
std::vector<CurvePoint> run_learning_curves(const LearningCurvesConfig& config,
                                            const std::filesystem::path& dir,
                                            const std::string& command_line = "");

}  // namespace magex::exp
