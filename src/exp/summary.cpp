// SPDX-License-Identifier: MIT
#include "magex/exp/summary.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>

namespace magex::exp {
namespace {

std::string format(const char* pattern, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), pattern, value);
  return buffer;
}

std::optional<double> metric_value(const TrialRow& row, Metric metric) {
  switch (metric) {
    case Metric::kMeanDistance:
      return row.mean_distance;
    case Metric::kMakespan:
      return row.makespan;
    case Metric::kGap:
      if (!row.lower_bound || *row.lower_bound <= 0.0) return std::nullopt;
      return row.makespan / *row.lower_bound - 1.0;
  }
  return std::nullopt;
}

}  // namespace

Stat summarise(const std::vector<double>& values) {
  Stat s;
  s.count = static_cast<int>(values.size());
  if (values.empty()) return s;
  double sum = 0.0;
  for (double v : values) sum += v;
  s.mean = sum / static_cast<double>(values.size());
  if (values.size() > 1) {
    double sq = 0.0;
    for (double v : values) sq += (v - s.mean) * (v - s.mean);
    s.stddev = std::sqrt(sq / static_cast<double>(values.size() - 1));
  }
  return s;
}

std::string to_string(Metric metric) {
  switch (metric) {
    case Metric::kMeanDistance:
      return "mean_distance";
    case Metric::kMakespan:
      return "makespan";
    case Metric::kGap:
      return "gap_to_lower_bound";
  }
  return "?";
}

SummaryTable make_summary(const std::vector<TrialRow>& rows, Metric metric, const std::string& map,
                          const std::vector<std::string>& planners,
                          const std::vector<int>& agents) {
  SummaryTable table;
  table.metric = metric;
  table.map = map;
  table.planners = planners;
  table.agents = agents;
  std::map<std::pair<std::string, int>, std::vector<double>> values;
  for (const auto& row : rows) {
    if (!map.empty() && row.map != map) continue;
    if (row.status != "ok") {
      ++table.failed_trials;
      continue;
    }
    if (const auto v = metric_value(row, metric)) values[{row.planner, row.agents}].push_back(*v);
  }
  for (const auto& planner : planners) {
    std::vector<Stat> line;
    for (int a : agents) line.push_back(summarise(values[{planner, a}]));
    table.cells.push_back(line);
  }
  return table;
}

std::string to_markdown(const SummaryTable& table, const std::string& ratio_to) {
  const bool percent = table.metric == Metric::kGap;
  auto cell_text = [&](const Stat& s) {
    if (s.count == 0) return std::string("–");
    if (percent) {
      return format("%.1f", 100.0 * s.mean) + " ± " + format("%.1f", 100.0 * s.stddev) + " %";
    }
    return format("%.2f", s.mean) + " ± " + format("%.2f", s.stddev);
  };
  std::string out = "| planner |";
  std::string rule = "|---|";
  for (int a : table.agents) {
    out += " " + std::to_string(a) + " |";
    rule += "---|";
  }
  out += "\n" + rule + "\n";
  for (std::size_t p = 0; p < table.planners.size(); ++p) {
    out += "| " + table.planners[p] + " |";
    for (const auto& s : table.cells[p]) out += " " + cell_text(s) + " |";
    out += "\n";
  }
  std::size_t ref = table.planners.size();
  for (std::size_t p = 0; p < table.planners.size(); ++p) {
    if (table.planners[p] == ratio_to) ref = p;
  }
  if (ref < table.planners.size()) {
    out += "\nDivided by " + ratio_to + " at the same team size:\n\n| planner |";
    for (int a : table.agents) out += " " + std::to_string(a) + " |";
    out += "\n" + rule + "\n";
    for (std::size_t p = 0; p < table.planners.size(); ++p) {
      out += "| " + table.planners[p] + " |";
      for (std::size_t a = 0; a < table.agents.size(); ++a) {
        const Stat& s = table.cells[p][a];
        const Stat& r = table.cells[ref][a];
        out += (s.count == 0 || r.count == 0 || r.mean == 0.0)
                   ? std::string(" – |")
                   : " " + format("%.3f", s.mean / r.mean) + " |";
      }
      out += "\n";
    }
  }
  if (table.failed_trials > 0) {
    out += "\n" + std::to_string(table.failed_trials) +
           " trial(s) did not finish with status ok and are left out.\n";
  }
  return out;
}

std::string to_csv(const SummaryTable& table, bool with_header) {
  std::string out = with_header ? "map,metric,planner,agents,mean,std,count\n" : "";
  for (std::size_t p = 0; p < table.planners.size(); ++p) {
    for (std::size_t a = 0; a < table.agents.size(); ++a) {
      const Stat& s = table.cells[p][a];
      out += (table.map.empty() ? std::string("all") : table.map) + "," + to_string(table.metric) +
             "," + table.planners[p] + "," + std::to_string(table.agents[a]) + "," +
             format("%.6f", s.mean) + "," + format("%.6f", s.stddev) + "," +
             std::to_string(s.count) + "\n";
    }
  }
  return out;
}

}  // namespace magex::exp
