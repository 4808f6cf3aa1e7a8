// SPDX-License-Identifier: MIT
// `magex train`: MAG-DQN training (Algorithm 2 of Luo et al. 2019, asynchronous decisions).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "magex/core/log.hpp"
#include "magex/exp/manifest.hpp"
#include "magex/exp/trial.hpp"
#include "magex/learn/model_file.hpp"
#include "magex/learn/register.hpp"
#include "magex/learn/trainer.hpp"
#include "magex/map/floorplan.hpp"

namespace magex::cli {
namespace {

struct TrainOptions {
  learn::TrainConfig config;
  exp::MapSource shared;
  exp::SegmentationSettings segmentation;
  std::vector<std::filesystem::path> maps;
  int generated = 0;
  std::string agents = "1-10";
  std::string mode = "centralised";
  std::string features = "paper";
  std::string reward = "distance";
  std::string discount = "decision";
  std::string loss = "squared";
  std::vector<int> widths{32, 32};
  std::int64_t checkpoint_every = 50;
  std::int64_t eval_every = 0;
  int eval_trials = 3;
  std::string eval_agents = "2,5";
  std::int64_t stop_after = 0;
  bool resume = false;
  std::string out;
};

std::string fmt(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.6g", v);
  return buffer;
}

constexpr const char* kTrainHeader =
    "episode,map,agents,epsilon,return,mean_distance,coverage,loss,transitions,updates,status";
constexpr const char* kEvalHeader =
    "episode,map,agents,trial,magdqn_distance,hungarian_distance,magdqn_coverage";

// Keeps the header and the rows whose first column (episode) is below `episode`: rows appended
// after the checkpoint a resumed run restarts from.
void truncate_log(const std::filesystem::path& path, const char* header, std::int64_t episode) {
  std::string kept = std::string(header) + "\n";
  if (std::filesystem::exists(path)) {
    std::istringstream in(read_file(path));
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      if (line.empty())
        continue;
      if (std::stoll(line.substr(0, line.find(','))) < episode)
        kept += line + "\n";
    }
  }
  write_file_atomic(path, kept);
}

void save_models(const learn::Trainer& trainer, const std::filesystem::path& dir) {
  learn::save_model(dir / "model.json", trainer.network(0));
  for (int k = 1; k < trainer.num_networks(); ++k) {
    learn::save_model(dir / ("model-agent" + std::to_string(k) + ".json"), trainer.network(k));
  }
}

void run(TrainOptions& o) {
  learn::TrainConfig& c = o.config;
  const auto [lo, hi] = parse_agent_range(o.agents);
  c.agents_min = lo;
  c.agents_max = hi;
  c.mode = learn::parse_train_mode(o.mode);
  c.reward = learn::parse_reward(o.reward);
  c.discount_mode = learn::parse_discount_mode(o.discount);
  const learn::FeatureSet features = learn::parse_feature_set(o.features);
  c.network.feature_set = learn::feature_set_name(features);
  c.network.input_features = learn::feature_count(features);
  c.network.layer_widths = o.widths;
  if (o.loss == "squared") {
    c.dqn.loss = learn::TdLoss::kSquared;
  } else if (o.loss == "huber") {
    c.dqn.loss = learn::TdLoss::kHuber;
  } else {
    throw ConfigError("loss", o.loss, "must be one of squared, huber");
  }
  if (o.generated < 0)
    throw ConfigError("generated", std::to_string(o.generated), "must be >= 0");
  if (o.checkpoint_every < 1) {
    throw ConfigError("checkpoint_every", std::to_string(o.checkpoint_every), "must be >= 1");
  }
  if (o.stop_after < 0)
    throw ConfigError("stop_after", std::to_string(o.stop_after), "must be >= 0");
  if (o.eval_every < 0)
    throw ConfigError("eval_every", std::to_string(o.eval_every), "must be >= 0");
  if (o.eval_trials < 1)
    throw ConfigError("eval_trials", std::to_string(o.eval_trials), "must be >= 1");
  std::vector<int> eval_agents;
  for (const std::string& s : split_list(o.eval_agents)) {
    const auto [a, b] = parse_agent_range(s);
    for (int k = a; k <= b; ++k)
      eval_agents.push_back(k);
  }
  c.validate();
  o.segmentation.validate();
  std::optional<learn::ChebGcn> initial;
  if (!c.planner.model_path.empty())
    initial = learn::load_model(c.planner.model_path, c.network);

  std::vector<exp::MapSource> sources;
  if (!o.maps.empty() || o.generated == 0)
    sources = map_sources(o.shared, o.maps);
  for (int g = 0; g < o.generated; ++g) {
    exp::MapSource s;
    s.floorplan_seed = mix_seed(c.seed, {hash_string("floorplan"), static_cast<std::uint64_t>(g)});
    s.floorplan = map::random_floorplan_config(s.floorplan_seed, 50, 120);
    sources.push_back(s);
  }
  const auto dir = prepare_out_dir(o.out, "train", /*allow_existing=*/o.resume);
  const auto started = std::chrono::steady_clock::now();
  std::vector<exp::PreparedMap> prepared;
  prepared.reserve(sources.size());
  std::vector<learn::TrainingMap> maps;
  for (const exp::MapSource& s : sources) {
    s.validate();
    prepared.push_back(exp::prepare(s, o.segmentation, c.sim.sensor_range_cells));
  }
  for (const exp::PreparedMap& p : prepared) {
    maps.push_back({p.name, &p.map, &p.graph});
    log_info("map " + p.name + ": " + std::to_string(p.map.width()) + "x" +
             std::to_string(p.map.height()) + " cells, " + std::to_string(p.graph.num_nodes()) +
             " nodes");
  }
  learn::Trainer trainer(c, maps);
  if (initial)
    trainer.set_initial_network(*initial);

  const auto checkpoint = dir / "checkpoint.bin";
  const auto train_csv = dir / "train.csv";
  const auto eval_csv = dir / "eval.csv";
  if (o.resume && std::filesystem::exists(checkpoint)) {
    trainer.load_checkpoint(checkpoint);
    log_info("resuming at episode " + std::to_string(trainer.episode()));
  }
  truncate_log(train_csv, kTrainHeader, trainer.episode());
  if (o.eval_every > 0)
    truncate_log(eval_csv, kEvalHeader, trainer.episode());

  exp::Manifest manifest;
  manifest.command = "train";
  manifest.command_line = command_line();
  manifest.config = {{"episodes", c.episodes},
                     {"agents", o.agents},
                     {"mode", o.mode},
                     {"features", c.network.feature_set},
                     {"layer_widths", c.network.layer_widths},
                     {"chebyshev_order", c.network.chebyshev_order},
                     {"reward", o.reward},
                     {"coverage_weight", c.coverage_weight},
                     {"terminal_bonus", c.terminal_bonus},
                     {"discount_mode", o.discount},
                     {"gamma", c.dqn.discount},
                     {"lr", c.dqn.adam.learning_rate},
                     {"batch", c.dqn.batch_size},
                     {"target_sync_updates", c.dqn.target_sync_updates},
                     {"loss", o.loss},
                     {"double_dqn", c.dqn.double_dqn},
                     {"mask", c.dqn.mask_invalid_actions},
                     {"epsilon_start", c.epsilon_start},
                     {"epsilon_end", c.epsilon_end},
                     {"max_decisions", c.max_decisions},
                     {"seed", c.seed},
                     {"sensor_range_cells", c.sim.sensor_range_cells},
                     {"explored_rule", plan::to_string(c.planner.explored_rule)},
                     {"segmentation", o.segmentation.to_json()}};
  for (const exp::PreparedMap& p : prepared)
    manifest.config["maps"].push_back(p.name);
  manifest.started_utc = exp::utc_now_iso8601();
  exp::write_manifest(dir, manifest);

  std::int64_t ran = 0;
  while (trainer.episode() < c.episodes && (o.stop_after == 0 || ran < o.stop_after)) {
    ++ran;
    const auto t0 = std::chrono::steady_clock::now();
    const learn::EpisodeLog log = trainer.run_episode();
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    append_line_durable(
        train_csv, std::to_string(log.episode) + "," + log.map + "," + std::to_string(log.agents) +
                       "," + fmt(log.epsilon) + "," + fmt(log.episode_return) + "," +
                       fmt(log.mean_distance) + "," + fmt(log.coverage) + "," + fmt(log.loss) +
                       "," + std::to_string(log.transitions) + "," + std::to_string(log.updates) +
                       "," + sim::to_string(log.status));
    char line[512];
    std::snprintf(line, sizeof(line),
                  "episode %lld/%lld %s agents=%d eps=%.3f return=%.3f distance=%.1f "
                  "coverage=%.3f loss=%.4g (%.3f s)",
                  static_cast<long long>(log.episode + 1), static_cast<long long>(c.episodes),
                  log.map.c_str(), log.agents, log.epsilon, log.episode_return, log.mean_distance,
                  log.coverage, log.loss, wall);
    log_info(line);
    const std::int64_t done = trainer.episode();
    if (o.eval_every > 0 && (done % o.eval_every == 0 || done == c.episodes)) {
      double sum_m = 0.0;
      double sum_h = 0.0;
      for (const learn::EvalRow& r : trainer.evaluate(o.eval_trials, eval_agents)) {
        append_line_durable(eval_csv, std::to_string(done) + "," + r.map + "," +
                                          std::to_string(r.agents) + "," + std::to_string(r.trial) +
                                          "," + fmt(r.magdqn_distance) + "," +
                                          fmt(r.hungarian_distance) + "," + fmt(r.magdqn_coverage));
        sum_m += r.magdqn_distance;
        sum_h += r.hungarian_distance;
      }
      char line2[160];
      std::snprintf(line2, sizeof(line2),
                    "eval after %lld episodes: magdqn/hungarian distance = %.3f",
                    static_cast<long long>(done), sum_h > 0.0 ? sum_m / sum_h : 0.0);
      log_info(line2);
    }
    if (done % o.checkpoint_every == 0 || done == c.episodes || ran == o.stop_after) {
      save_models(trainer, dir);
      trainer.save_checkpoint(checkpoint);
    }
  }
  manifest.finished_utc = exp::utc_now_iso8601();
  manifest.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  exp::write_manifest(dir, manifest);
  std::printf("trained to episode %lld of %lld; model in %s/model.json, log in %s\n",
              static_cast<long long>(trainer.episode()), static_cast<long long>(c.episodes),
              dir.string().c_str(), train_csv.string().c_str());
}

void add_train_command(CLI::App& parent) {
  learn::register_planners();
  auto o = std::make_shared<TrainOptions>();
  CLI::App* app = parent.add_subcommand(
      "train", "train a MAG-DQN policy (Luo et al. 2019, Algorithm 2) on maps and team sizes");
  add_map_options(*app, o->shared, &o->maps);
  add_sim_options(*app, o->config.sim);
  add_segmentation_options(*app, o->segmentation);
  add_planner_options(*app, o->config.planner);
  app->add_option("--generated", o->generated, "also train on N generated floor plans")
      ->capture_default_str();
  app->add_option("--episodes", o->config.episodes, "training episodes")->capture_default_str();
  app->add_option("--agents", o->agents, "team sizes drawn per episode, N or MIN-MAX")
      ->capture_default_str();
  app->add_option("--mode", o->mode, "centralised (one shared network) or decentralised")
      ->capture_default_str();
  app->add_option("--features", o->features, "node features: paper, paper+distance, extended")
      ->capture_default_str();
  app->add_option("--widths", o->widths, "Chebyshev layer widths")->capture_default_str();
  app->add_option("--chebyshev-order", o->config.network.chebyshev_order, "K")
      ->capture_default_str();
  app->add_option("--reward", o->reward, "reward: team, agent or distance (docs/learn.md)")
      ->capture_default_str();
  app->add_option("--coverage-weight", o->config.coverage_weight, "beta of the reward")
      ->capture_default_str();
  app->add_option("--terminal-bonus", o->config.terminal_bonus,
                  "reward added when every node is explored")
      ->capture_default_str();
  app->add_option("--discount", o->discount, "decision (gamma per decision) or elapsed")
      ->capture_default_str();
  app->add_option("--gamma", o->config.dqn.discount, "discount factor")->capture_default_str();
  app->add_option("--lr", o->config.dqn.adam.learning_rate, "Adam learning rate")
      ->capture_default_str();
  app->add_option("--batch", o->config.dqn.batch_size, "batch size")->capture_default_str();
  app->add_option("--target-sync", o->config.dqn.target_sync_updates,
                  "updates between target-network copies")
      ->capture_default_str();
  app->add_option("--replay", o->config.dqn.replay_capacity, "replay memory, transitions")
      ->capture_default_str();
  app->add_option("--loss", o->loss, "squared or huber")->capture_default_str();
  app->add_flag("--double-dqn", o->config.dqn.double_dqn, "Double DQN targets");
  app->add_flag_function(
      "--no-mask", [o](std::int64_t) { o->config.dqn.mask_invalid_actions = false; },
      "take max over every node of s' in the TD target, not only the valid ones");
  app->add_option("--epsilon-start", o->config.epsilon_start, "exploration at episode 0")
      ->capture_default_str();
  app->add_option("--epsilon-end", o->config.epsilon_end, "exploration at the last episode")
      ->capture_default_str();
  app->add_option("--max-decisions", o->config.max_decisions,
                  "decision cap per episode (the paper's 100); 0 = none")
      ->capture_default_str();
  app->add_option("--updates-per-transition", o->config.updates_per_transition,
                  "gradient steps per stored transition")
      ->capture_default_str();
  app->add_option("--seed", o->config.seed, "root seed")->capture_default_str();
  app->add_option("--checkpoint-every", o->checkpoint_every, "episodes between checkpoints")
      ->capture_default_str();
  app->add_option("--eval-every", o->eval_every,
                  "episodes between greedy evaluations against hungarian (eval.csv); 0 = none")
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
  app->add_option("--out", o->out, "output folder (default runs/train-<utc>)")->type_name("DIR");
  app->callback([o] { run(*o); });
}

const CommandRegistrar registrar("train", add_train_command);

}  // namespace
}  // namespace magex::cli
