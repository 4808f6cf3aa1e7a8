// SPDX-License-Identifier: MIT
#include "magex/exp/trace_figure.hpp"

#include <cstdio>

#include "magex/exp/episode_io.hpp"
#include "magex/viz/render.hpp"

namespace magex::exp {

std::vector<sim::EpisodeResult> render_trace_figure(
    const PreparedMap& prepared, const std::vector<std::string>& planners,
    const plan::PlannerConfig& planner_config, const sim::SimConfig& sim_config, Cell start,
    int agents, std::uint64_t trial_seed, const std::filesystem::path& png,
    const std::function<std::filesystem::path(const std::string&)>& trace_path,
    const std::function<void(const std::string&, const sim::EpisodeResult&, plan::ExploredRule)>&
        on_episode) {
  std::vector<sim::EpisodeResult> results;
  for (const auto& name : planners) {
    TrialOutcome outcome =
        run_trial(prepared, name, planner_config, sim_config, start, agents, trial_seed);
    results.push_back(std::move(outcome.episode));
    write_trace_csv(trace_path(name), results.back().trace);
    if (on_episode)
      on_episode(name, results.back(), outcome.explored_rule);
  }
  std::vector<viz::TracePanel> panels;
  char title[128];
  for (std::size_t i = 0; i < planners.size(); ++i) {
    std::snprintf(title, sizeof(title), "%s: %.1f per agent", planners[i].c_str(),
                  results[i].mean_distance);
    panels.push_back({title, results[i].trace});
  }
  viz::RenderOptions render;
  // Wide maps (lab_b_scan is 153 x 43) read best stacked; others two panels a row.
  render.panels_per_row = prepared.map.width() > 2 * prepared.map.height() ? 1 : 2;
  render.title = prepared.name + ", " + std::to_string(agents) + " agents from (" +
                 std::to_string(start.x) + ", " + std::to_string(start.y) + ")";
  viz::render_traces(png, prepared.map, panels, agents, start, render);
  return results;
}

}  // namespace magex::exp
