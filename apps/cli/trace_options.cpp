// SPDX-License-Identifier: MIT
// The options and episodes that `trace` and `view` share.
#include <cstdio>
#include <optional>

#include "commands.hpp"
#include "magex/core/error.hpp"
#include "magex/exp/episode_io.hpp"
#include "magex/exp/trace_figure.hpp"
#include "magex/exp/trials_csv.hpp"
#include "magex/map/map_io.hpp"
#include "magex/plan/lower_bound.hpp"
#include "params_cli.hpp"

namespace magex::cli {

void add_trace_options(CLI::App& app, TraceOptions& o, const std::string& command) {
  add_map_options(app, o.source);
  add_sim_options(app, o.sim);
  add_segmentation_options(app, o.segmentation);
  add_planner_options(app, o.planner);
  app.add_option("--planners", o.planners, "comma-separated planner names: " + known_planners())
      ->capture_default_str();
  app.add_option("--agents", o.agents, "team size")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option("--trial", o.trial, "which trial's start (as in eval)")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  app.add_option("--seed", o.seed, "root seed of the starts (as in eval)")->capture_default_str();
  app.add_option("--start", o.start,
                 "start cell X Y on the working map (default: drawn by --seed and --trial)")
      ->expected(2)
      ->type_name("X Y");
  app.add_option("--out", o.out, "output folder (default runs/" + command + "-<utc>)")
      ->type_name("DIR");
}

// The command line of trace and view holds only options the run reads: every planner option is
// offered (any planner may be chosen), one that none of the chosen planners reads is refused, and
// so are the generated plan's options beside a map file.
void refuse_unread_options(const TraceOptions& o, const CLI::App& app,
                           const std::vector<std::string>& planners) {
  const std::vector<std::string> unread = unread_options(app, plan::planner_params(), planners);
  if (!unread.empty()) {
    std::string names;
    for (const auto& n : planners)
      names += (names.empty() ? "" : ",") + n;
    throw ConfigError("option '" + unread.front() + "' is read by none of the planners " + names +
                      "; drop it or add a planner that reads it to --planners");
  }
  if (o.source.path) {
    for (const char* option : {"--map-seed", "--map-size"}) {
      const CLI::Option* given = app.get_option_no_throw(option);
      if (given != nullptr && given->count() > 0) {
        throw ConfigError(
            "option '" + std::string(option) +
            "' sets the generated floor plan, which --map replaces; drop one of them");
      }
    }
  }
}

TraceRun run_traces(const TraceOptions& o, const std::string& command, const CLI::App& app,
                    const std::function<void(const std::vector<std::string>&)>& check_more) {
  o.sim.validate();
  o.planner.validate();
  TraceRun run;
  run.planners = split_list(o.planners);
  if (run.planners.empty())
    throw ConfigError("planners", "(none)", "give at least one planner");
  for (const auto& n : run.planners)
    (void)exp::planner_registry().create(n, o.planner);
  refuse_unread_options(o, app, run.planners);
  if (check_more)
    check_more(run.planners);
  std::optional<Cell> given;
  if (!o.start.empty())
    given = Cell{o.start[0], o.start[1]};
  run.prepared = exp::prepare(o.source, o.segmentation, o.sim.sensor_range_cells, given);
  const exp::PreparedMap& prepared = run.prepared;
  run.dir = prepare_out_dir(o.out, command);
  run.start = given ? *given : exp::trial_start(prepared.map, prepared.name, o.seed, o.trial);
  const double bound =
      plan::makespan_lower_bound(prepared.map, *prepared.lidar, run.start, o.sim.coverage_target);

  exp::TrialsCsvWriter writer(run.dir / "trials.csv");
  run.episodes = exp::render_trace_figure(
      prepared, run.planners, o.planner, o.sim, run.start, o.agents,
      exp::trial_seed(prepared.name, o.seed, o.trial), run.dir / "traces.png",
      [&run](const std::string& name) { return run.dir / ("trace_" + name + ".csv"); },
      [&](const std::string& name, const sim::EpisodeResult& episode, plan::ExploredRule rule) {
        exp::TrialRow row = exp::make_trial_row(prepared.name, name, o.agents, o.trial, o.seed,
                                                run.start, episode, rule);
        row.lower_bound = bound;
        writer.append(row);
        std::printf("%-16s distance per agent %8.2f  makespan %8.2f  (lower bound %.2f)  %s\n",
                    name.c_str(), row.mean_distance, row.makespan, bound, row.status.c_str());
      });
  map::write_map(run.dir / "map.pgm", prepared.map);
  return run;
}

}  // namespace magex::cli
