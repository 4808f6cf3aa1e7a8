// SPDX-License-Identifier: MIT
// `magex trace`: the paper's Figure 4, the motion traces of a team from one start, one panel per
// planner, plus each planner's trace.csv.
#include <cstdio>

#include "commands.hpp"
#include "magex/core/error.hpp"
#include "magex/exp/episode_io.hpp"
#include "magex/exp/manifest.hpp"
#include "magex/exp/trace_figure.hpp"
#include "magex/exp/trial.hpp"
#include "magex/exp/trials_csv.hpp"
#include "magex/map/map_io.hpp"
#include "magex/plan/lower_bound.hpp"

namespace magex::cli {
namespace {

struct TraceOptions {
  exp::MapSource source;
  sim::SimConfig sim;
  exp::SegmentationSettings segmentation;
  plan::PlannerConfig planner;
  std::string planners = "graph-frontier,hungarian,mtsp";
  int agents = 4;
  int trial = 0;
  std::uint64_t seed = 0;
  std::string out;
};

void run(const TraceOptions& o) {
  o.sim.validate();
  o.planner.validate();
  const auto names = split_list(o.planners);
  if (names.empty()) throw ConfigError("planners", "(none)", "give at least one planner");
  for (const auto& n : names) (void)exp::planner_registry().create(n, o.planner);
  const auto prepared = exp::prepare(o.source, o.segmentation, o.sim.sensor_range_cells);
  const auto dir = prepare_out_dir(o.out, "trace");
  const Cell start = exp::trial_start(prepared.map, prepared.name, o.seed, o.trial);
  const double bound =
      plan::makespan_lower_bound(prepared.map, *prepared.lidar, start, o.sim.coverage_target);

  exp::TrialsCsvWriter writer(dir / "trials.csv");
  exp::render_trace_figure(
      prepared, names, o.planner, o.sim, start, o.agents,
      exp::trial_seed(prepared.name, o.seed, o.trial), dir / "traces.png",
      [&dir](const std::string& name) { return dir / ("trace_" + name + ".csv"); },
      [&](const std::string& name, const sim::EpisodeResult& episode) {
        exp::TrialRow row = exp::make_trial_row(prepared.name, name, o.agents, o.trial, o.seed,
                                                start, episode, o.planner.explored_rule);
        row.lower_bound = bound;
        writer.append(row);
        std::printf("%-16s distance per agent %8.2f  makespan %8.2f  (lower bound %.2f)  %s\n",
                    name.c_str(), row.mean_distance, row.makespan, bound, row.status.c_str());
      });
  map::write_map(dir / "map.pgm", prepared.map);
  std::printf("output in %s/{traces.png,trials.csv,trace_<planner>.csv,map.pgm}\n",
              dir.string().c_str());
}

void add_trace_command(CLI::App& parent) {
  auto o = std::make_shared<TraceOptions>();
  CLI::App* app = parent.add_subcommand(
      "trace", "draw the agents' motion traces from one start, one panel per planner (Figure 4)");
  add_map_options(*app, o->source);
  add_sim_options(*app, o->sim);
  add_segmentation_options(*app, o->segmentation);
  add_planner_options(*app, o->planner);
  app->add_option("--planners", o->planners, "comma-separated planner names: " + known_planners())
      ->capture_default_str();
  app->add_option("--agents", o->agents, "team size")->check(CLI::Range(1, 64))->capture_default_str();
  app->add_option("--trial", o->trial, "which trial's start (as in eval)")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  app->add_option("--seed", o->seed, "root seed of the starts (as in eval)")->capture_default_str();
  app->add_option("--out", o->out, "output folder (default runs/trace-<utc>)")->type_name("DIR");
  app->callback([o] { run(*o); });
}

const CommandRegistrar registrar("trace", add_trace_command);

}  // namespace
}  // namespace magex::cli
