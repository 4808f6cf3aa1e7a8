// SPDX-License-Identifier: MIT
// `magex reproduce`: the paper's results in one command, into DIR/REPORT.md.
#include <algorithm>
#include <cstdio>

#include "commands.hpp"
#include "magex/core/check.hpp"
#include "magex/core/error.hpp"
#include "magex/exp/reproduce.hpp"
#include "magex/learn/node_features.hpp"

namespace magex::cli {
namespace {

struct ReproduceOptions {
  exp::ReproduceConfig config;
  exp::MapSource shared;
  std::vector<std::filesystem::path> maps;
  bool quick = false;
  bool no_crop = false;
  std::string out;
  // -1: the full or quick default.
  std::int64_t train_episodes = -1;
  int train_generated = -1;
  std::int64_t figure5_episodes = -1;
  int figure5_agents = -1;
  std::string recipe = "paper";
  std::string features;          ///< empty: the recipe's
  double distance_prior = -1.0;  ///< negative: the recipe's
};

// The MAG-DQN training recipes (docs/learning.md): "paper" is Algorithm 2 as the paper gives it
// (sequential decisions, per-agent distance reward); "team" trains a one-unit network on the
// exact-distance features with the distance prior, the team-distance reward and Monte Carlo
// returns under the joint rule, and lets the model act under the team rule (docs/learning.md).
void apply_recipe(const std::string& recipe, learn::TrainConfig& train, std::string& features,
                  double& distance_prior) {
  if (recipe == "paper") {
    if (features.empty())
      features = "paper+distance";
    if (distance_prior < 0.0)
      distance_prior = 0.0;
    return;
  }
  MAGEX_CHECK(recipe == "team");
  if (features.empty())
    features = "paper+territory";
  if (distance_prior < 0.0)
    distance_prior = 1.0;
  train.network.chebyshev_order = 1;
  train.network.layer_widths = {1};
  train.network.decision = learn::kTeamDecision;
  train.train_decision = learn::kJointDecision;
  train.reward = learn::RewardKind::kTeamDistance;
  train.dqn.double_dqn = true;
  train.max_decisions = 0;  // the decision cap counts every assignment
  train.n_step = 0;         // Monte Carlo returns (docs/learning.md)
}

const char* const kPaperMaps[] = {"lab_f_scan.png", "lab_b_scan.png", "lab_intel.png"};

void run(ReproduceOptions& o) {
  auto& eval = o.config.eval;
  o.config.quick = o.quick;
  eval.trials = o.quick ? 3 : 20;
  eval.agents_min = 1;
  eval.agents_max = o.quick ? 4 : 10;
  eval.planners = {"frontier", "graph-frontier", "hungarian", "mtsp"};
  learn::TrainConfig& train = o.config.train;
  const auto pick = [&](auto given, auto full, auto quick) {
    return given >= 0 ? given : (o.quick ? quick : full);
  };
  train.episodes = pick(o.train_episodes, std::int64_t{3000}, std::int64_t{40});
  o.config.train_generated = pick(o.train_generated, 8, 0);
  o.config.train_eval_every = o.quick ? 0 : std::max<std::int64_t>(1, train.episodes / 3);
  o.config.figure5_episodes = pick(o.figure5_episodes, std::int64_t{800}, std::int64_t{30});
  o.config.figure5_last = std::min<std::int64_t>(o.quick ? 10 : 100, o.config.figure5_episodes);
  o.config.figure5_agents_max = pick(o.figure5_agents, 10, 2);
  apply_recipe(o.recipe, train, o.features, o.distance_prior);
  const learn::FeatureSet features = learn::parse_feature_set(o.features);
  train.network.feature_set = learn::feature_set_name(features);
  train.network.input_features = learn::feature_count(features);
  train.network.input_prior = learn::distance_prior(features, o.distance_prior);
  train.distance_prior = o.distance_prior;  // the weight of the prior, as training's row keeps it
  // --model (a planner option) names the model of Table I's magdqn row; without it the run's
  // own centralised model, or with --quick the committed one when run from the repository.
  o.config.table_model = o.config.eval.planner.model_path;
  if (o.config.table_model.empty() && o.quick && std::filesystem::exists("models/magdqn.json"))
    o.config.table_model = "models/magdqn.json";
  train.sim = eval.sim;
  train.planner.explored_rule = eval.planner.explored_rule;
  train.planner.explored_fraction = eval.planner.explored_fraction;
  exp::MapSource shared = o.shared;
  shared.prepare.crop = !o.no_crop;
  std::vector<std::filesystem::path> paths = o.maps;
  if (paths.empty()) {
    if (const auto dir = exp::find_shared_maps()) {
      for (const char* name : kPaperMaps) paths.push_back(*dir / name);
    } else if (!o.quick) {
      throw ConfigError(
          "the shared maps were not found (../shared/maps or $MAGEX_SHARED_DIR/maps); give "
          "--map PATH... or --quick to run on the embedded generated map");
    }
  }
  if (paths.empty()) {
    // The embedded default: a generated floor plan, already in cells.
    shared.prepare.crop = false;
    shared.prepare.downsample = 1;
    shared.floorplan.width_cells = 80;
    shared.floorplan.height_cells = 60;
  }
  eval.maps = map_sources(shared, paths);
  const auto dir = prepare_out_dir(o.out, "reproduce", /*allow_existing=*/true);
  const auto stages = exp::run_reproduce(o.config, dir, command_line());
  for (const auto& s : stages) {
    std::printf("%-14s %8.1f s%s\n", s.name.c_str(), s.wall_s, s.reused ? "  (reused)" : "");
  }
  std::printf("report     %s\n", (dir / "REPORT.md").string().c_str());
}

void add_reproduce_command(CLI::App& parent) {
  auto o = std::make_shared<ReproduceOptions>();
  o->shared.prepare.downsample = 6;
  CLI::App* app = parent.add_subcommand(
      "reproduce",
      "reproduce the paper: segmentation and Figure 3(d), MAG-DQN training, Figure 5, Table I, "
      "Figure 4, into DIR/REPORT.md");
  add_map_options(*app, o->shared, &o->maps);
  add_sim_options(*app, o->config.eval.sim);
  add_segmentation_options(*app, o->config.eval.segmentation);
  add_planner_options(*app, o->config.eval.planner);
  app->add_flag("--quick", o->quick,
                "a reduced run (3 trials, 1-4 agents) that takes minutes; on the embedded map "
                "when the shared maps are absent");
  app->add_option("--train-episodes", o->train_episodes,
                  "MAG-DQN training episodes per mode (default 3000, quick 40); 0 skips training, "
                  "Figure 5 and the magdqn row");
  app->add_option("--train-generated", o->train_generated,
                  "generated floor plans added to the training maps (default 8, quick 0)");
  app->add_option("--figure5-episodes", o->figure5_episodes,
                  "Figure 5 episodes per team size and mode (default 800, quick 30)");
  app->add_option("--figure5-agents", o->figure5_agents,
                  "Figure 5 team sizes 1..N (default 10, quick 2)");
  app->add_option("--recipe", o->recipe,
                  "MAG-DQN training recipe: paper (Algorithm 2: sequential decisions, each "
                  "agent's distance) or team (one-unit network, distance prior, team-distance "
                  "reward, Monte Carlo returns, trained under the joint rule, acting under the "
                  "team rule)")
      ->check(CLI::IsMember({"paper", "team"}))
      ->capture_default_str();
  app->add_option("--features", o->features,
                  std::string("MAG-DQN node features: ") + learn::kFeatureSetNames +
                      " (default: the recipe's, paper+distance or paper+territory)");
  app->add_option("--distance-prior", o->distance_prior,
                  "weight of the fixed distance prior in Q (needs a paper+territory set; 0 = none; "
                  "default: the recipe's, 0 or 1)");
  app->add_flag("--no-crop", o->no_crop, "keep the full images instead of their content boxes");
  app->add_option("--seed", o->config.eval.seed, "root seed of the starts")->capture_default_str();
  app->add_option("--threads", o->config.eval.threads, "worker threads; 0 = all cores")
      ->capture_default_str();
  app->add_option("--out", o->out,
                  "output folder; a rerun with the same folder reuses finished stages and trials "
                  "(default runs/reproduce-<utc>)")
      ->type_name("DIR");
  app->callback([o] { run(*o); });
}

const CommandRegistrar registrar("reproduce", add_reproduce_command);

}  // namespace
}  // namespace magex::cli
