// SPDX-License-Identifier: MIT
// `magex eval`: the paper's Table I sweep, every planner x team size x trial on every map.
#include <cstdio>

#include "commands.hpp"
#include "magex/core/error.hpp"
#include "magex/core/log.hpp"
#include "magex/dist/communicator.hpp"
#include "magex/dist/eval.hpp"
#include "magex/exp/eval_runner.hpp"
#include "magex/exp/summary.hpp"
#include "magex/exp/trial.hpp"
#include "params_cli.hpp"

namespace magex::cli {
namespace {

struct EvalOptions {
  exp::EvalConfig config;
  exp::MapSource shared;
  std::vector<std::filesystem::path> maps;
  std::string agents = "1-10";
  std::string planners = "frontier,graph-frontier,hungarian,mtsp";
  std::string out;
  bool no_wall_time = false;
};

void run(EvalOptions& o, const CLI::App& app) {
  const TeamSizes teams = parse_team_sizes(o.agents);
  o.config.agents_min = teams.min;
  o.config.agents_max = teams.max;
  o.config.agents_list = teams.list;
  o.config.planners = split_list(o.planners);
  o.config.maps = map_sources(o.shared, o.maps);
  o.config.wall_time = !o.no_wall_time;
  o.config.validate();
  // STYLE.md: report ignored options. A planner option none of the chosen planners reads.
  for (const std::string& option : unread_options(app, plan::planner_params(), o.config.planners)) {
    log_warning("option '" + option + "' is read by none of the planners " + o.planners +
                "; it is ignored");
  }
  // A planner that cannot be made (no --model, a missing or unreadable model file) is an error of
  // the command, not a failed row for every trial.
  for (const auto& name : o.config.planners) {
    (void)exp::planner_registry().create(name, o.config.planner);
  }
  // Under mpirun (docs/distributed.md): rank 0 runs the sweep and writes the files, the other ranks
  // run their share of the trials for it.
  if (dist::is_distributed()) o.config.threads = dist::threads_per_rank(o.config.threads);
  if (dist::is_distributed() && dist::rank() != 0) {
    dist::serve_eval(o.config);
    return;
  }
  const auto dispatcher = dist::make_eval_dispatcher();  // null for a single process
  const auto dir = prepare_out_dir(o.out, "eval", /*allow_existing=*/true);
  const auto outcome = exp::run_eval(o.config, dir, command_line(), dispatcher.get());
  // All maps pooled (with one map, that map); per-map tables are in summary.md.
  const auto table = exp::make_summary(outcome.rows, exp::Metric::kMeanDistance, "",
                                       o.config.planners, exp::team_sizes(o.config));
  std::printf("distance per agent (cells), mean ± std over %d trials per map:\n\n%s\n",
              o.config.trials, exp::to_markdown(table, "hungarian").c_str());
  std::printf("%d trials run, %d reused, %.1f s; results in %s/{trials.csv,summary.md,summary.csv}\n",
              outcome.ran, outcome.reused, outcome.wall_s, dir.string().c_str());
}

void add_eval_command(CLI::App& parent) {
  auto o = std::make_shared<EvalOptions>();
  CLI::App* app = parent.add_subcommand(
      "eval", "evaluate planners over team sizes and random starts (the paper's Table I)");
  add_map_options(*app, o->shared, &o->maps);
  add_sim_options(*app, o->config.sim);
  add_segmentation_options(*app, o->config.segmentation);
  add_planner_options(*app, o->config.planner);
  app->add_option("--agents", o->agents, "team sizes: N, MIN-MAX or a list of them, e.g. 1-3,5,8")
      ->capture_default_str();
  app->add_option("--trials", o->config.trials, "random starts per map and team size")
      ->capture_default_str();
  app->add_option("--planners", o->planners, "comma-separated planner names: " + known_planners())
      ->capture_default_str();
  app->add_option("--seed", o->config.seed, "root seed of the starts")->capture_default_str();
  app->add_option("--threads", o->config.threads, "worker threads; 0 = all cores")
      ->capture_default_str();
  app->add_flag("--no-wall-time", o->no_wall_time,
                "leave trials.csv's wall_s empty, so the file is byte-identical for one seed");
  app->add_flag("--fail-fast", o->config.fail_fast, "stop at the first failed trial");
  app->add_flag("--team-lower-bound", o->config.team_lower_bound,
                "lower_bound column: the team-aware makespan bound per start and team size");
  app->add_option("--out", o->out,
                  "output folder; rerunning with the same folder resumes (default runs/eval-<utc>)")
      ->type_name("DIR");
  app->callback([o, app] { run(*o, *app); });
}

const CommandRegistrar registrar("eval", add_eval_command);

}  // namespace
}  // namespace magex::cli
