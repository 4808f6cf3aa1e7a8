// SPDX-License-Identifier: MIT
// Ratios of planners to a baseline from trials.csv files, per map and team size, with standard
// errors. The standard error of a ratio of two paired means is the delta method's (e.g. Cochran,
// "Sampling Techniques", 3rd ed., 1977, section 6.3): sd(a_i - R b_i) / (sqrt(n) mean(b)).
#include "magex/exp/compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <regex>
#include <set>
#include <tuple>

#include "magex/core/error.hpp"
#include "magex/exp/trials_csv.hpp"

namespace magex::exp {
namespace {

constexpr const char* kAllMaps = "all maps";

using TrialKey = std::tuple<std::string, int, std::uint64_t, int>;  // map, agents, seed, trial

std::string describe(const TrialKey& key) {
  return "map '" + std::get<0>(key) + "', " + std::to_string(std::get<1>(key)) + " agents, seed " +
         std::to_string(std::get<2>(key)) + ", trial " + std::to_string(std::get<3>(key));
}

struct Sample {
  double value = 0.0;
  int start_x = 0;
  int start_y = 0;
  bool ok = true;
  std::string path;
};

std::filesystem::path trials_file(const std::filesystem::path& path) {
  return std::filesystem::is_directory(path) ? path / "trials.csv" : path;
}

std::string format(const char* pattern, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), pattern, value);
  return buffer;
}

RatioCell make_cell(const std::string& planner, const std::string& map, int agents,
                    const std::vector<std::pair<double, double>>& pairs) {
  RatioCell cell;
  cell.planner = planner;
  cell.map = map;
  cell.agents = agents;
  cell.pairs = static_cast<int>(pairs.size());
  double a = 0.0;
  double b = 0.0;
  for (const auto& [x, y] : pairs) {
    a += x;
    b += y;
  }
  cell.ratio = b > 0.0 ? a / b : std::nan("");
  if (pairs.size() >= 2 && b > 0.0) {
    double squares = 0.0;
    for (const auto& [x, y] : pairs)
      squares += (x - cell.ratio * y) * (x - cell.ratio * y);
    const double n = static_cast<double>(pairs.size());
    const double sd = std::sqrt(squares / (n - 1.0));
    cell.standard_error = sd / (std::sqrt(n) * (b / n));
  }
  return cell;
}

}  // namespace

CompareInput parse_compare_input(const std::string& text) {
  static const std::regex labelled(R"(([A-Za-z0-9_.+-]+)=(.+))");
  std::smatch m;
  if (std::regex_match(text, m, labelled))
    return {std::filesystem::path(m[2].str()), m[1].str()};
  return {std::filesystem::path(text), ""};
}

std::vector<RatioLimit> parse_ratio_limits(const std::string& text) {
  static const std::regex item(R"(\s*(?:(\d{1,4})(?:\s*-\s*(\d{1,4}))?\s*:)?\s*([^,:\s]+)\s*)");
  const auto refuse = [&](const std::string& why) {
    throw ConfigError("limit", "'" + text + "'", why);
  };
  std::vector<RatioLimit> out;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = std::min(text.find(',', pos), text.size());
    const std::string part = text.substr(pos, comma - pos);
    pos = comma + 1;
    std::smatch m;
    if (!std::regex_match(part, m, item)) {
      refuse("expected RATIO or AGENTS:RATIO items (AGENTS N or MIN-MAX), e.g. 1-3:1.05,4-10:1");
    }
    RatioLimit limit;
    if (m[1].matched) {
      limit.min_agents = std::stoi(m[1]);
      limit.max_agents = m[2].matched ? std::stoi(m[2]) : limit.min_agents;
      if (limit.min_agents < 1 || limit.max_agents < limit.min_agents) {
        refuse("a team-size range MIN-MAX needs 1 <= MIN <= MAX");
      }
    } else {
      if (text.find(',') != std::string::npos) {
        refuse("a ratio without team sizes applies to every team size and stands alone");
      }
      limit.min_agents = 1;
      limit.max_agents = 9999;
    }
    char* end = nullptr;
    const std::string ratio = m[3].str();
    limit.limit = std::strtod(ratio.c_str(), &end);
    if (end != ratio.c_str() + ratio.size() || !std::isfinite(limit.limit) || limit.limit <= 0.0) {
      refuse("the ratio '" + ratio + "' must be a finite number > 0");
    }
    for (const RatioLimit& other : out) {
      if (limit.min_agents <= other.max_agents && other.min_agents <= limit.max_agents) {
        refuse("team sizes given two limits");
      }
    }
    out.push_back(limit);
    if (comma == text.size())
      break;
  }
  return out;
}

const RatioCell* Comparison::find(const std::string& planner, const std::string& map,
                                  int team_size) const {
  for (const RatioCell& cell : cells) {
    if (cell.planner == planner && cell.map == map && cell.agents == team_size)
      return &cell;
  }
  return nullptr;
}

std::pair<int, int> Comparison::cells_above_limit(const std::string& planner) const {
  int above = 0;
  int limited = 0;
  for (const RatioCell& cell : cells) {
    if (cell.planner != planner || cell.map == kAllMaps || !cell.limit)
      continue;
    ++limited;
    above += cell.above_limit ? 1 : 0;
  }
  return {above, limited};
}

CompareMetric parse_compare_metric(const std::string& text) {
  if (text == "mean-distance")
    return CompareMetric::mean_distance;
  if (text == "makespan")
    return CompareMetric::makespan;
  throw ConfigError("metric", "'" + text + "'", "mean-distance or makespan");
}

Comparison compare_trials(const std::vector<CompareInput>& inputs, const std::string& baseline,
                          const std::vector<std::string>& planners,
                          const std::vector<RatioLimit>& limits, CompareMetric metric) {
  Comparison result;
  result.baseline = baseline;
  result.metric = metric;
  result.has_limits = !limits.empty();
  std::map<TrialKey, Sample> base;
  std::map<std::string, std::map<TrialKey, Sample>> others;
  std::vector<std::string> order;
  std::set<int> agents;
  for (const CompareInput& input : inputs) {
    const std::filesystem::path file = trials_file(input.path);
    for (const TrialRow& row : read_trials_csv(file)) {
      const TrialKey key{row.map, row.agents, row.seed, row.trial};
      const double value = metric == CompareMetric::makespan ? row.makespan : row.mean_distance;
      const Sample sample{value, row.start_x, row.start_y, row.status == "ok", file.string()};
      if (std::find(result.maps.begin(), result.maps.end(), row.map) == result.maps.end()) {
        result.maps.push_back(row.map);
      }
      agents.insert(row.agents);
      if (row.planner == baseline) {
        auto [it, fresh] = base.emplace(key, sample);
        if (!fresh && (it->second.value != sample.value || it->second.start_x != sample.start_x ||
                       it->second.start_y != sample.start_y)) {
          throw InputError(file.string(), "the " + baseline + " trial of " + describe(key) +
                                              " differs from the one in " + it->second.path +
                                              "; expected one result per trial");
        }
        continue;
      }
      const std::string name = input.label.empty() ? row.planner : input.label;
      if (!planners.empty() &&
          std::find(planners.begin(), planners.end(), name) == planners.end()) {
        continue;
      }
      if (std::find(order.begin(), order.end(), name) == order.end())
        order.push_back(name);
      auto [it, fresh] = others[name].emplace(key, sample);
      if (!fresh) {
        throw InputError(file.string(), "the " + name + " trial of " + describe(key) +
                                            " is also in " + it->second.path +
                                            "; expected each trial once (label the inputs, "
                                            "LABEL=PATH, to compare them as two planners)");
      }
    }
  }
  if (base.empty()) {
    throw ConfigError("baseline", "'" + baseline + "'", "a planner with trials in the inputs");
  }
  for (const std::string& name : planners) {
    if (std::find(order.begin(), order.end(), name) == order.end()) {
      throw ConfigError("planners", "'" + name + "'",
                        "a planner (or input label) with trials in the inputs");
    }
  }
  if (order.empty()) {
    throw ConfigError("planners", "none",
                      "a planner other than the baseline '" + baseline + "' in the inputs");
  }
  result.planners = order;
  result.agents.assign(agents.begin(), agents.end());

  for (const std::string& name : order) {
    std::map<std::pair<std::string, int>, std::vector<std::pair<double, double>>> by_cell;
    for (const auto& [key, sample] : others[name]) {
      const auto match = base.find(key);
      if (match == base.end()) {
        throw InputError(sample.path, "the " + name + " trial of " + describe(key) + " has no " +
                                          baseline +
                                          " trial on the same start in the inputs; "
                                          "expected the baseline on every start");
      }
      if (match->second.start_x != sample.start_x || match->second.start_y != sample.start_y) {
        throw InputError(sample.path, "the " + name + " trial of " + describe(key) +
                                          " starts at (" + std::to_string(sample.start_x) + ", " +
                                          std::to_string(sample.start_y) + "), the " + baseline +
                                          " trial at (" + std::to_string(match->second.start_x) +
                                          ", " + std::to_string(match->second.start_y) +
                                          "); expected the same start");
      }
      if (!sample.ok || !match->second.ok) {
        ++result.skipped_pairs;
        continue;
      }
      const std::pair<double, double> pair{sample.value, match->second.value};
      by_cell[{std::get<0>(key), std::get<1>(key)}].push_back(pair);
      by_cell[{kAllMaps, std::get<1>(key)}].push_back(pair);
    }
    std::vector<std::string> rows = result.maps;
    rows.push_back(kAllMaps);
    for (const std::string& map : rows) {
      for (int a : result.agents) {
        const auto it = by_cell.find({map, a});
        if (it == by_cell.end())
          continue;
        RatioCell cell = make_cell(name, map, a, it->second);
        for (const RatioLimit& limit : limits) {
          if (a >= limit.min_agents && a <= limit.max_agents)
            cell.limit = limit.limit;
        }
        cell.above_limit = cell.limit && cell.ratio > *cell.limit;
        result.cells.push_back(cell);
      }
    }
  }
  return result;
}

std::string comparison_markdown(const Comparison& c) {
  std::string out;
  for (const std::string& planner : c.planners) {
    int fewest = 0;
    int most = 0;
    for (const RatioCell& cell : c.cells) {
      if (cell.planner != planner || cell.map == kAllMaps)
        continue;
      fewest = fewest == 0 ? cell.pairs : std::min(fewest, cell.pairs);
      most = std::max(most, cell.pairs);
    }
    out += "### " + planner + " / " + c.baseline + "\n\n";
    out +=
        std::string(c.metric == CompareMetric::makespan ? "Makespan" : "Mean distance per agent") +
        ", ratio of sums over the same starts \u00b1 standard error; " +
        (fewest == most ? std::to_string(most)
                        : std::to_string(fewest) + "-" + std::to_string(most)) +
        " starts per map and team size.\n\n| map |";
    for (int a : c.agents)
      out += " " + std::to_string(a) + " |";
    out += "\n|---|";
    for (std::size_t i = 0; i < c.agents.size(); ++i)
      out += "---|";
    out += "\n";
    std::vector<std::string> rows = c.maps;
    rows.push_back(kAllMaps);
    for (const std::string& map : rows) {
      out += "| " + map + " |";
      for (int a : c.agents) {
        const RatioCell* cell = c.find(planner, map, a);
        if (cell == nullptr) {
          out += " - |";
          continue;
        }
        out += " " + format("%.3f", cell->ratio);
        if (cell->standard_error)
          out += " \u00b1 " + format("%.3f", *cell->standard_error);
        out += cell->above_limit ? " * |" : " |";
      }
      out += "\n";
    }
    if (c.has_limits) {
      const auto [above, limited] = c.cells_above_limit(planner);
      out += "\ncells above the limit (*, per map): " + std::to_string(above) + " of " +
             std::to_string(limited) + "\n";
    }
    out += "\n";
  }
  if (c.skipped_pairs > 0) {
    out += "left out: " + std::to_string(c.skipped_pairs) +
           " trial pairs in which a trial did not end with status ok\n";
  }
  return out;
}

}  // namespace magex::exp
