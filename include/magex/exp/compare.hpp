// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace magex::exp {

/// One input of a comparison: a trials.csv (or a folder holding one) and an optional label.
/// With a label, every row of the file whose planner is not the baseline is counted as the
/// planner `label`, so two evaluations of one planner (say two `magdqn` models) can be told
/// apart.
struct CompareInput {
  std::filesystem::path path;
  std::string label;
};

/// Parses `LABEL=PATH` or `PATH` (a path that holds '=' needs a label in front of it).
CompareInput parse_compare_input(const std::string& text);

/// The largest ratio a cell may have at the team sizes [min_agents, max_agents].
struct RatioLimit {
  int min_agents = 0;
  int max_agents = 0;
  double limit = 1.0;
};

/// Parses a limit list: `RATIO` for every team size, or comma-separated `AGENTS:RATIO` items
/// with AGENTS `N` or `MIN-MAX`, e.g. `1-3:1.05,4-10:1`. Throws ConfigError (key `limit`) on
/// anything else, on a ratio that is not a finite number > 0, on an inverted range and on team
/// sizes listed twice.
std::vector<RatioLimit> parse_ratio_limits(const std::string& text);

/// What a comparison divides: a trial's mean distance per agent or its makespan (both in cells,
/// trials.csv's `mean_distance` and `makespan` columns).
enum class CompareMetric { mean_distance, makespan };

/// Parses `mean-distance` or `makespan`; throws ConfigError (key `metric`) on anything else.
CompareMetric parse_compare_metric(const std::string& text);

/// One planner on one map (or on every map, `map` = "all maps") at one team size, against the
/// baseline on the same starts.
struct RatioCell {
  std::string planner;
  std::string map;
  int agents = 0;
  int pairs = 0;       ///< trials of the planner matched with the baseline's on the same start
  double ratio = 0.0;  ///< sum of the planner's metric / sum of the baseline's
  /// Standard error of `ratio` over the starts (delta method for a ratio of paired means:
  /// sd(a_i - ratio b_i) / (sqrt(n) mean(b))); empty for fewer than two pairs.
  std::optional<double> standard_error;
  std::optional<double> limit;  ///< the limit at this team size, when one was given
  bool above_limit = false;     ///< ratio > limit
};

/// The result of compare_trials: every cell of every planner, maps in the order they first
/// appear, team sizes ascending.
struct Comparison {
  std::string baseline;
  CompareMetric metric = CompareMetric::mean_distance;
  std::vector<std::string> planners;
  std::vector<std::string> maps;
  std::vector<int> agents;
  std::vector<RatioCell> cells;  ///< per planner: every map, then "all maps", each per team size
  int skipped_pairs = 0;         ///< pairs left out because one of the two trials was not `ok`
  bool has_limits = false;
  /// The cell with these keys, or nullptr.
  const RatioCell* find(const std::string& planner, const std::string& map, int team_size) const;
  /// Per-map cells of `planner` whose ratio is above their limit (the "all maps" row is not
  /// counted), and the number of per-map cells that have a limit.
  std::pair<int, int> cells_above_limit(const std::string& planner) const;
};

/// Reads every input and compares each planner (all but `baseline`, or only `planners` when not
/// empty) with `baseline`, trial by trial: a trial is keyed by (map, agents, seed, trial), the
/// baseline must have run the same start, and the ratio of a cell is the planner's summed
/// `metric` (mean distance per agent, or makespan) over the baseline's. Inputs with different seeds
/// pool into one cell. Throws InputError for unreadable files, a trial of a planner without the
/// baseline on its start, two different baseline results for one trial, and one planner's trial
/// given twice (label the inputs); ConfigError for an absent baseline or planner.
Comparison compare_trials(const std::vector<CompareInput>& inputs, const std::string& baseline,
                          const std::vector<std::string>& planners,
                          const std::vector<RatioLimit>& limits,
                          CompareMetric metric = CompareMetric::mean_distance);

/// The comparison as Markdown: one table per planner (rows: maps, then all maps; columns: team
/// sizes; cells `ratio ± standard error`, `*` after a cell above its limit), then, with limits,
/// the count of per-map cells above them.
std::string comparison_markdown(const Comparison& comparison);

}  // namespace magex::exp
