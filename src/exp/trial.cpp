// SPDX-License-Identifier: MIT
#include "magex/exp/trial.hpp"

#include <chrono>
#include <vector>

#include "magex/learn/register.hpp"
#include "magex/seg/region_graph_builder.hpp"
#include "magex/seg/segmenter.hpp"

namespace magex::exp {

plan::PlannerRegistry& planner_registry() {
  static const bool registered = [] {
    learn::register_planners();
    return true;
  }();
  (void)registered;
  return plan::PlannerRegistry::instance();
}

PreparedMap prepare(const MapSource& source, const SegmentationSettings& segmentation,
                    int sensor_range_cells, std::optional<Cell> start) {
  segmentation.validate();
  PreparedMap out;
  LoadedMap loaded = load_map(source, start);
  out.name = std::move(loaded.name);
  out.map = std::move(loaded.map);
  const auto t0 = std::chrono::steady_clock::now();
  const auto segmenter = seg::make_segmenter(segmentation.segmenter, segmentation.segmenter_config);
  out.graph = seg::build_region_graph(out.map, segmenter->segment(out.map), segmentation.graph);
  segmentation.annotate(out.graph, segmenter->name());
  out.segmentation_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.lidar = std::make_shared<const sim::Lidar>(sensor_range_cells);
  const auto t1 = std::chrono::steady_clock::now();
  out.context = std::make_shared<const sim::MapContext>(out.map, sensor_range_cells);
  std::vector<Cell> centres;
  for (const seg::RegionNode& node : out.graph.nodes)
    centres.push_back(node.centre);
  out.context->distances()->keep(centres);
  out.context_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  return out;
}

TrialRow make_trial_row(const std::string& map_name, const std::string& planner, int agents,
                        int trial, std::uint64_t seed, Cell start,
                        const sim::EpisodeResult& result, plan::ExploredRule explored_rule) {
  TrialRow row;
  row.map = map_name;
  row.planner = planner;
  row.agents = agents;
  row.trial = trial;
  row.seed = seed;
  row.start_x = start.x;
  row.start_y = start.y;
  row.mean_distance = result.mean_distance;
  row.makespan = result.makespan;
  row.coverage = result.coverage;
  row.decisions = result.decisions;
  row.status = sim::to_string(result.status);
  row.explored_rule = plan::to_string(explored_rule);
  return row;
}

TrialOutcome run_trial(const PreparedMap& prepared, const std::string& planner_name,
                       const plan::PlannerConfig& planner_config, const sim::SimConfig& sim_config,
                       Cell start, int agents, std::uint64_t trial_seed) {
  auto planner = planner_registry().create(planner_name, planner_config);
  plan::Problem problem;
  problem.map = &prepared.map;
  problem.graph = &prepared.graph;
  problem.start = start;
  problem.num_agents = agents;
  problem.seed = trial_seed;
  problem.sim = sim_config;
  if (prepared.context != nullptr &&
      prepared.context->sensor_range_cells() == sim_config.sensor_range_cells) {
    problem.context = prepared.context;
  }
  planner->reset(problem);
  plan::PlannerController controller(*planner);
  TrialOutcome out;
  out.start = start;
  out.explored_rule = planner->acting_explored_rule().value_or(planner_config.explored_rule);
  if (prepared.context != nullptr &&
      prepared.context->sensor_range_cells() == sim_config.sensor_range_cells) {
    out.episode = sim::run_episode(prepared.context, start, agents, controller, sim_config);
  } else {
    out.episode = sim::run_episode(prepared.map, start, agents, controller, sim_config);
  }
  return out;
}

}  // namespace magex::exp
