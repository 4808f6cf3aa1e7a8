// SPDX-License-Identifier: MIT
#include "magex/viz/episode_timeline.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "magex/core/check.hpp"
#include "magex/core/error.hpp"

namespace magex::viz {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string cell_text(Cell c) {
  return "(" + std::to_string(c.x) + ", " + std::to_string(c.y) + ")";
}

double step_length(Cell a, Cell b) {
  return (a.x != b.x && a.y != b.y) ? std::sqrt(2.0) : 1.0;
}

}  // namespace

EpisodeTimeline::EpisodeTimeline(const map::GridMap& map, const sim::EpisodeResult& episode,
                                 int num_agents) {
  if (num_agents < 1) {
    throw ConfigError("num_agents", std::to_string(num_agents), "must be >= 1");
  }
  paths_.resize(static_cast<std::size_t>(num_agents));
  for (std::size_t i = 0; i < episode.trace.size(); ++i) {
    const sim::TraceEntry& e = episode.trace[i];
    if (e.agent < 0 || e.agent >= num_agents) {
      throw ConfigError("trace entry " + std::to_string(i) + ": agent " + std::to_string(e.agent) +
                        " is outside [0, " + std::to_string(num_agents) + ")");
    }
    if (!map.in_bounds(e.cell)) {
      throw ConfigError("trace entry " + std::to_string(i) + ": cell " + cell_text(e.cell) +
                        " is off the " + std::to_string(map.width()) + " x " +
                        std::to_string(map.height()) + " map");
    }
    if (!std::isfinite(e.t)) {
      throw ConfigError("trace entry " + std::to_string(i) + ": time is not finite");
    }
    paths_[static_cast<std::size_t>(e.agent)].entries.push_back(e);
  }
  end_time_ = std::isfinite(episode.end_time) ? episode.end_time : 0.0;
  for (int a = 0; a < num_agents; ++a) {
    Path& p = paths_[static_cast<std::size_t>(a)];
    std::stable_sort(p.entries.begin(), p.entries.end(),
                     [](const sim::TraceEntry& l, const sim::TraceEntry& r) { return l.t < r.t; });
    if (p.entries.empty() || p.entries.front().t != 0.0) {
      throw ConfigError("agent " + std::to_string(a) +
                        ": the trace has no entry at t = 0 (its start cell)");
    }
    p.walked.push_back(0.0);
    for (std::size_t j = 1; j < p.entries.size(); ++j) {
      const Cell from = p.entries[j - 1].cell;
      const Cell to = p.entries[j].cell;
      const int dx = std::abs(to.x - from.x);
      const int dy = std::abs(to.y - from.y);
      if (dx > 1 || dy > 1 || (dx == 0 && dy == 0)) {
        throw ConfigError("agent " + std::to_string(a) + ": trace cells " + cell_text(from) +
                          " and " + cell_text(to) + " at t = " + format_number(p.entries[j].t) +
                          " are not 8-neighbours");
      }
      p.walked.push_back(p.walked.back() + step_length(from, to));
    }
    end_time_ = std::max(end_time_, p.entries.back().t);
    if (episode.agent_distance.size() == static_cast<std::size_t>(num_agents)) {
      // A step in progress at the end time: its walked part is the final distance beyond the
      // last entered cell (never more than one step).
      const double extra = episode.agent_distance[static_cast<std::size_t>(a)] - p.walked.back();
      p.tail = std::clamp(extra, 0.0, std::sqrt(2.0));
    }
  }

  // Target spans: from the decision to the first entry into the target at or after it, or to
  // the agent's next decision.
  for (const sim::DecisionRecord& d : episode.decision_log) {
    if (d.agent < 0 || d.agent >= num_agents) {
      throw ConfigError("decision at t = " + format_number(d.t) + ": agent " +
                        std::to_string(d.agent) + " is outside [0, " + std::to_string(num_agents) +
                        ")");
    }
    Path& p = paths_[static_cast<std::size_t>(d.agent)];
    if (!p.targets.empty())
      p.targets.back().until = std::min(p.targets.back().until, d.t);
    double until = kInf;
    for (const sim::TraceEntry& e : p.entries) {
      if (e.t >= d.t && e.cell == d.target) {
        until = e.t;
        break;
      }
    }
    // An agent already in its target cell (it entered it at or before the decision) is there.
    const std::size_t n = entered_count(d.agent, d.t);
    if (n > 0 && p.entries[n - 1].cell == d.target)
      until = d.t;
    p.targets.push_back({d.t, until, d.target});
  }

  if (!episode.first_detected.empty()) {
    if (episode.first_detected.size() != map.size()) {
      throw ConfigError("first_detected has " + std::to_string(episode.first_detected.size()) +
                        " entries, expected one per map cell (" + std::to_string(map.size()) + ")");
    }
    for (std::size_t i = 0; i < map.size(); ++i) {
      if (map.is_free(i) && std::isfinite(episode.first_detected[i])) {
        detection_times_.push_back(episode.first_detected[i]);
      }
    }
    std::sort(detection_times_.begin(), detection_times_.end());
  }
  free_cells_ = map.count_free();
}

const EpisodeTimeline::Path& EpisodeTimeline::at(int agent) const {
  MAGEX_CHECK(agent >= 0 && agent < num_agents());
  return paths_[static_cast<std::size_t>(agent)];
}

std::span<const sim::TraceEntry> EpisodeTimeline::path(int agent) const {
  return at(agent).entries;
}

std::size_t EpisodeTimeline::entered_count(int agent, double t) const {
  const auto& entries = at(agent).entries;
  return static_cast<std::size_t>(
      std::upper_bound(entries.begin(), entries.end(), t,
                       [](double v, const sim::TraceEntry& e) { return v < e.t; }) -
      entries.begin());
}

double EpisodeTimeline::step_start(const Path& p, std::size_t j) {
  const double length = p.walked[j] - p.walked[j - 1];
  return std::max(p.entries[j - 1].t, p.entries[j].t - length);
}

AgentPose EpisodeTimeline::pose(int agent, double t) const {
  const Path& p = at(agent);
  const std::size_t n = std::max<std::size_t>(1, entered_count(agent, t));
  const sim::TraceEntry& last = p.entries[n - 1];
  AgentPose out;
  out.cell = last.cell;
  out.position = {static_cast<double>(last.cell.x), static_cast<double>(last.cell.y)};
  if (n == p.entries.size())
    return out;
  const sim::TraceEntry& next = p.entries[n];
  const double s = step_start(p, n);
  if (t <= s)
    return out;
  const double f = (t - s) / (next.t - s);
  out.position.x += f * (next.cell.x - last.cell.x);
  out.position.y += f * (next.cell.y - last.cell.y);
  out.is_moving = true;
  return out;
}

double EpisodeTimeline::distance(int agent, double t) const {
  const Path& p = at(agent);
  const std::size_t n = std::max<std::size_t>(1, entered_count(agent, t));
  const double walked = p.walked[n - 1];
  if (n < p.entries.size())
    return walked + std::max(0.0, t - step_start(p, n));
  return walked + std::clamp(t - (end_time_ - p.tail), 0.0, p.tail);
}

std::optional<Cell> EpisodeTimeline::target(int agent, double t) const {
  for (const TargetSpan& s : at(agent).targets) {
    if (s.from <= t && t < s.until)
      return s.cell;
  }
  return std::nullopt;
}

std::span<const TargetSpan> EpisodeTimeline::targets(int agent) const {
  return at(agent).targets;
}

double EpisodeTimeline::coverage(double t) const {
  if (free_cells_ == 0)
    return 0.0;
  const auto detected = std::upper_bound(detection_times_.begin(), detection_times_.end(), t) -
                        detection_times_.begin();
  return static_cast<double>(detected) / static_cast<double>(free_cells_);
}

}  // namespace magex::viz
