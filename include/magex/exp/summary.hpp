// SPDX-License-Identifier: MIT
#pragma once

#include <string>
#include <vector>

#include "magex/exp/trials_csv.hpp"

namespace magex::exp {

/// Mean and sample standard deviation of a set of values, with their count.
struct Stat {
  double mean = 0.0;
  double stddev = 0.0;
  int count = 0;
};
Stat summarise(const std::vector<double>& values);

/// Which quantity a summary table shows.
enum class Metric {
  kMeanDistance,  ///< distance per agent (the paper's Table I)
  kMakespan,      ///< the longest agent distance: the completion time
  kGap,           ///< makespan / lower bound - 1
};
std::string to_string(Metric metric);

/// A table in the paper's layout: rows are planners (in the given order), columns team sizes;
/// cells mean ± std over trials (and over maps when `map` is empty). Trials whose status is not
/// "ok" are counted separately and left out of the statistics.
struct SummaryTable {
  Metric metric = Metric::kMeanDistance;
  std::string map;  ///< empty: all maps pooled
  std::vector<std::string> planners;
  std::vector<int> agents;
  std::vector<std::vector<Stat>> cells;  ///< [planner][agents]
  int failed_trials = 0;
};
SummaryTable make_summary(const std::vector<TrialRow>& rows, Metric metric, const std::string& map,
                          const std::vector<std::string>& planners, const std::vector<int>& agents);

/// Markdown: a header line, then one row per planner with "mean ± std" cells; when `ratio_to`
/// names a planner, a second block gives each mean divided by that planner's mean at the same
/// team size.
std::string to_markdown(const SummaryTable& table, const std::string& ratio_to = "");
/// CSV: map,metric,planner,agents,mean,std,count.
std::string to_csv(const SummaryTable& table, bool with_header);

}  // namespace magex::exp
