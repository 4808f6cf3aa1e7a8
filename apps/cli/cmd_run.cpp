// SPDX-License-Identifier: MIT
// `magex run`: one exploration episode on one map, with a summary, trials.csv, trace.csv, the
// working map and a picture of the agents' traces over the coverage.
#include <chrono>
#include <cstdio>
#include <optional>
#include <vector>

#include "commands.hpp"
#include "magex/core/error.hpp"
#include "magex/core/log.hpp"
#include "magex/exp/episode_io.hpp"
#include "magex/exp/manifest.hpp"
#include "magex/exp/trial.hpp"
#include "magex/exp/trials_csv.hpp"
#include "magex/map/map_io.hpp"
#include "magex/sim/episode.hpp"
#include "magex/sim/nearest_controller.hpp"
#include "magex/viz/render.hpp"
#include "params_cli.hpp"

namespace magex::cli {
namespace {

struct RunOptions {
  exp::MapSource source;
  sim::SimConfig sim;
  exp::SegmentationSettings segmentation;
  plan::PlannerConfig planner_config;
  std::string agents_text = "4";
  int agents = 4;
  std::uint64_t seed = 0;
  std::vector<int> start;
  std::string out;
  std::string planner = "nearest";
};

nlohmann::json to_json(const RunOptions& o, const exp::LoadedMap& loaded, Cell start) {
  return {
      {"map", o.source.path ? o.source.path->string() : std::string("(generated)")},
      {"map_name", loaded.name},
      {"map_cells", {loaded.map.width(), loaded.map.height()}},
      {"free_cells", loaded.map.count_free()},
      {"downsample", o.source.prepare.downsample},
      {"crop", o.source.prepare.crop},
      {"free_threshold", o.source.read.free_threshold},
      {"map_seed", o.source.floorplan_seed},
      {"planner", o.planner},
      {"agents", o.agents},
      {"seed", o.seed},
      {"start", {start.x, start.y}},
      {"sensor_range_cells", o.sim.sensor_range_cells},
      {"coverage_target", o.sim.coverage_target},
  };
}

// One team size from --agents: a list or a range is refused, saying so.
int one_team_size(const std::string& text) {
  const TeamSizes teams = parse_team_sizes(text);
  if (!teams.list.empty() || teams.min != teams.max) {
    throw ConfigError("agents", text,
                      "run takes one team size, e.g. --agents 4 (eval takes lists and ranges)");
  }
  if (teams.min < 1 || teams.min > 64) {
    throw ConfigError("agents", std::to_string(teams.min), "must be in [1, 64]");
  }
  return teams.min;
}

void run(RunOptions& o, const CLI::App& app) {
  o.agents = one_team_size(o.agents_text);
  for (const std::string& option : unread_options(app, plan::planner_params(), {o.planner})) {
    log_warning("option '" + option + "' is not read by planner " + o.planner + "; it is ignored");
  }
  const auto started = std::chrono::steady_clock::now();
  exp::Manifest manifest;
  manifest.command = "run";
  manifest.command_line = command_line();
  manifest.started_utc = exp::utc_now_iso8601();

  o.sim.validate();
  o.planner_config.validate();
  std::optional<Cell> given_start;
  if (!o.start.empty()) given_start = Cell{o.start[0], o.start[1]};
  // nearest runs the simulator's own rule on the loaded map (no segmentation); every other
  // planner comes from the registry, on the segmented map, as one eval trial.
  const bool nearest = o.planner == "nearest";
  if (!nearest)
    (void)exp::planner_registry().create(o.planner, o.planner_config);
  exp::LoadedMap loaded;
  exp::PreparedMap prepared;
  if (nearest) {
    loaded = exp::load_map(o.source, given_start);
  } else {
    prepared = exp::prepare(o.source, o.segmentation, o.sim.sensor_range_cells, given_start);
    loaded.name = prepared.name;
    loaded.map = prepared.map;
  }
  const Cell start = given_start ? *given_start : exp::trial_start(loaded.map, loaded.name, o.seed, 0);
  const auto out_dir = prepare_out_dir(o.out, "run");

  const auto t0 = std::chrono::steady_clock::now();
  sim::EpisodeResult result;
  plan::ExploredRule explored_rule = plan::PlannerConfig{}.explored_rule;
  if (nearest) {
    sim::NearestUndetectedController controller;
    result = sim::run_episode(loaded.map, start, o.agents, controller, o.sim);
  } else {
    exp::TrialOutcome outcome = exp::run_trial(prepared, o.planner, o.planner_config, o.sim, start,
                                               o.agents, exp::trial_seed(prepared.name, o.seed, 0));
    result = std::move(outcome.episode);
    explored_rule = outcome.explored_rule;
  }
  const double episode_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  exp::TrialRow row = exp::make_trial_row(loaded.name, o.planner, o.agents, 0, o.seed, start,
                                          result, explored_rule);
  row.wall_s = episode_s;
  exp::TrialsCsvWriter(out_dir / "trials.csv").append(row);
  exp::write_trace_csv(out_dir / "trace.csv", result.trace);
  map::write_map(out_dir / "map.pgm", loaded.map);
  viz::RenderOptions render;
  render.title = loaded.name + ": " + std::to_string(o.agents) + " agents, " + o.planner;
  viz::render_exploration(out_dir / "exploration.png", loaded.map, result.first_detected,
                          result.trace, o.agents, start, render);

  std::printf("map        %s (%d x %d cells, %zu free)\n", loaded.name.c_str(), loaded.map.width(),
              loaded.map.height(), loaded.map.count_free());
  std::printf("start      (%d, %d), %d agents, planner %s, sensor range %d cells\n", start.x,
              start.y, o.agents, o.planner.c_str(), o.sim.sensor_range_cells);
  std::printf("status     %s, coverage %.4f\n", row.status.c_str(), result.coverage);
  std::printf("distance   mean %.2f cells per agent, makespan %.2f\n", result.mean_distance,
              result.makespan);
  std::printf("per agent ");
  for (double d : result.agent_distance) std::printf(" %.2f", d);
  std::printf("\n");
  std::printf("steps      %lld cell steps, %lld decisions, %.3f s\n",
              static_cast<long long>(result.steps), static_cast<long long>(result.decisions),
              episode_s);
  std::printf("output     %s/{trials.csv,trace.csv,map.pgm,exploration.png,manifest.json}\n",
              out_dir.string().c_str());

  manifest.config = to_json(o, loaded, start);
  if (!nearest) {
    exp::add_settings(manifest.config, plan::planner_params().values(o.planner_config));
    manifest.config["segmentation"] = o.segmentation.to_json();
  }
  manifest.finished_utc = exp::utc_now_iso8601();
  manifest.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  manifest.stages["episode"] = episode_s;
  exp::write_manifest(out_dir, manifest);
}

void add_run_command(CLI::App& parent) {
  auto options = std::make_shared<RunOptions>();
  CLI::App* app = parent.add_subcommand(
      "run", "run one exploration episode and write trials.csv, trace.csv, map.pgm and a picture");
  add_map_options(*app, options->source);
  add_sim_options(*app, options->sim);
  add_segmentation_options(*app, options->segmentation);
  add_planner_options(*app, options->planner_config);
  app->add_option("--agents", options->agents_text, "team size, 1 to 64")->capture_default_str();
  app->add_option("--seed", options->seed, "root seed (start cell and planner randomness)")
      ->capture_default_str();
  app->add_option("--start", options->start, "start cell X Y on the working map (default: drawn by the seed)")
      ->expected(2)
      ->type_name("X Y");
  app->add_option("--planner", options->planner, "planner: " + known_planners())
      ->capture_default_str();
  app->add_option("--out", options->out, "output folder (default runs/run-<utc time>)")
      ->type_name("DIR");
  app->callback([options, app] { run(*options, *app); });
}

const CommandRegistrar registrar("run", add_run_command);

}  // namespace
}  // namespace magex::cli
