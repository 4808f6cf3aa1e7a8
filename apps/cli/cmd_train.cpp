// SPDX-License-Identifier: MIT
// `magex train`: MAG-DQN training (Algorithm 2 of Luo et al. 2019, asynchronous decisions).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "magex/core/error.hpp"
#include "magex/core/log.hpp"
#include "magex/dist/communicator.hpp"
#include "magex/dist/train.hpp"
#include "magex/exp/map_split.hpp"
#include "magex/exp/training_run.hpp"
#include "magex/learn/register.hpp"
#include "params_cli.hpp"

namespace magex::cli {
namespace {

struct TrainOptions {
  learn::TrainConfig config;
  exp::TrainingRunConfig run;  ///< the run's table rows (--generated)
  exp::MapSource shared;
  exp::SegmentationSettings segmentation;
  std::vector<std::filesystem::path> maps;
  std::int64_t checkpoint_every = 50;
  std::int64_t eval_every = 0;
  std::int64_t snapshot_every = 0;
  int eval_trials = 3;
  std::string eval_agents = "2,5";
  std::int64_t stop_after = 0;
  bool resume = false;
  std::string splits;           ///< the split file; empty: the one found (default_split_file)
  bool force_test_map = false;  ///< train on test-split maps all the same
  std::int64_t sync_every = 1;  ///< under mpirun: episodes between parameter broadcasts
  std::string out;
};

// docs/protocol.md: training never sees a test-split map unless told to.
void check_training_maps(const TrainOptions& o) {
  if (o.maps.empty() || o.force_test_map)
    return;
  const std::filesystem::path file =
      o.splits.empty() ? default_split_file() : std::filesystem::path(o.splits);
  if (file.empty()) {
    log_warning(
        "no split file found (configs/splits.json); the training maps are not checked "
        "against the test split");
    return;
  }
  const exp::MapSplit split = exp::MapSplit::read(file);
  const std::vector<exp::Split> allowed = {exp::Split::kTrain, exp::Split::kValidation};
  const auto violations = exp::check_maps(split, o.maps, allowed, /*allow_unlisted=*/true);
  if (!violations.empty()) {
    throw ConfigError(exp::split_refusal_message(split, violations, allowed, "train --map") +
                      "; give --force-test-map to train on it all the same");
  }
}

void run(TrainOptions& o) {
  check_training_maps(o);
  exp::TrainingRunConfig run = o.run;
  learn::TrainConfig& c = o.config;
  run.eval_agents.clear();
  for (const std::string& s : split_list(o.eval_agents)) {
    const auto [a, b] = parse_agent_range(s);
    for (int k = a; k <= b; ++k)
      run.eval_agents.push_back(k);
  }
  run.train = c;
  // The --map files (or the generated default unless --generated plans replace it); the
  // --generated plans follow (TrainingRunConfig::training_maps).
  if (!o.maps.empty() || run.generated == 0)
    run.maps = map_sources(o.shared, o.maps);
  run.segmentation = o.segmentation;
  run.checkpoint_every = o.checkpoint_every;
  run.eval_every = o.eval_every;
  run.snapshot_every = o.snapshot_every;
  run.eval_trials = o.eval_trials;
  run.stop_after = o.stop_after;
  run.resume = o.resume;
  if (!c.planner.model_path.empty())
    run.initial_model = c.planner.model_path;
  run.manifest_config = exp::training_identity(c);
  run.manifest_config["distance_prior"] = c.distance_prior;
  run.validate();
  if (o.sync_every < 1)
    throw ConfigError("sync_every", std::to_string(o.sync_every), "must be >= 1");
  // Under mpirun (docs/distributed.md): rank 0 is the learner and writes the files, the others act.
  if (dist::is_distributed() && dist::rank() != 0) {
    dist::run_training_actor(run);
    return;
  }
  dist::Gate gate;  // releases the actors should rank 0 fail before training starts
  const auto dir = prepare_out_dir(o.out, "train", /*allow_existing=*/o.resume);
  const exp::TrainingRunResult result =
      dist::is_distributed()
          ? dist::run_training_learner(gate, run, dir, command_line(), o.sync_every)
          : exp::run_training(run, dir, command_line());
  std::printf("trained to episode %lld of %lld; model in %s/model.json, log in %s\n",
              static_cast<long long>(result.episodes_done), static_cast<long long>(c.episodes),
              dir.string().c_str(), (dir / "train.csv").string().c_str());
}

void add_train_command(CLI::App& parent) {
  learn::register_planners();
  auto o = std::make_shared<TrainOptions>();
  CLI::App* app = parent.add_subcommand(
      "train", "train a MAG-DQN policy (Luo et al. 2019, Algorithm 2) on maps and team sizes");
  add_map_options(*app, o->shared, &o->maps);
  add_sim_options(*app, o->config.sim);
  add_segmentation_options(*app, o->segmentation);
  // Only the planner options training reads (the magdqn rows: the explored rule, the model).
  add_planner_options(*app, o->config.planner,
                      ParamFilter{.reader = "magdqn", .only = {}, .except = {}});
  add_params(*app, exp::training_run_params(), o->run);
  add_params(*app, exp::training_params(), o->config,
             ParamFilter{.reader = "",
                         .only = {"agents", "mode", "episodes", "min-agents-per-node"},
                         .except = {}});
  add_learning_options(*app, o->config);
  app->add_option("--checkpoint-every", o->checkpoint_every, "episodes between checkpoints")
      ->capture_default_str();
  app->add_option("--eval-every", o->eval_every,
                  "episodes between greedy evaluations against hungarian (eval.csv); 0 = none")
      ->capture_default_str();
  app->add_option("--snapshot-every", o->snapshot_every,
                  "episodes between kept copies of the model, DIR/snapshots/model-<episode>.json; "
                  "0 = none")
      ->capture_default_str();
  app->add_option("--eval-trials", o->eval_trials, "held-out starts per map and team size")
      ->capture_default_str();
  app->add_option("--eval-agents", o->eval_agents, "team sizes of the evaluation, e.g. 2,5")
      ->capture_default_str();
  app->add_option(
         "--stop-after", o->stop_after,
         "stop (with a checkpoint) after N episodes of this invocation; 0 = run to the end")
      ->capture_default_str();
  app->add_flag("--resume", o->resume, "continue from DIR/checkpoint.bin");
  app->add_option("--splits", o->splits,
                  "the map split file whose test maps training refuses (default: "
                  "configs/splits.json of the installation or the source tree; docs/protocol.md)")
      ->type_name("FILE");
  app->add_flag("--force-test-map", o->force_test_map,
                "train on --map files of the test split all the same (they are refused otherwise)");
  app->add_option("--sync-every", o->sync_every,
                  "under mpirun: episodes the learner takes between sending its parameters to "
                  "the actors (docs/distributed.md)")
      ->capture_default_str();
  app->add_option("--out", o->out, "output folder (default runs/train-<utc>)")->type_name("DIR");
  app->callback([o] { run(*o); });
}

const CommandRegistrar registrar("train", add_train_command);

}  // namespace
}  // namespace magex::cli
