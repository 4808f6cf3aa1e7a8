// SPDX-License-Identifier: MIT
// `magex learning-curves`: the paper's Figure 5, centralised against decentralised training: for
// each team size, train from scratch on one map and report the mean distance per agent of the
// last episodes.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "magex/core/log.hpp"
#include "magex/exp/trial.hpp"
#include "magex/learn/trainer.hpp"
#include "magex/viz/plot.hpp"

namespace magex::cli {
namespace {

struct CurvesOptions {
  learn::TrainConfig config;
  exp::MapSource source;
  exp::SegmentationSettings segmentation;
  std::string agents = "1-10";
  std::string modes = "centralised,decentralised";
  std::string features = "paper";
  std::string reward = "distance";
  std::int64_t last = 100;
  std::string out;
};

constexpr const char* kHeader = "mode,agents,episodes,last,mean_distance,std_distance,coverage";

std::string fmt(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.6g", v);
  return buffer;
}

void run(CurvesOptions& o) {
  learn::TrainConfig& c = o.config;
  const auto [lo, hi] = parse_agent_range(o.agents);
  const learn::FeatureSet features = learn::parse_feature_set(o.features);
  c.network.feature_set = learn::feature_set_name(features);
  c.network.input_features = learn::feature_count(features);
  c.reward = learn::parse_reward(o.reward);
  std::vector<learn::TrainMode> modes;
  for (const std::string& m : split_list(o.modes))
    modes.push_back(learn::parse_train_mode(m));
  if (modes.empty())
    throw ConfigError("modes", o.modes, "must name at least one mode");
  if (o.last < 1 || o.last > c.episodes) {
    throw ConfigError("last", std::to_string(o.last), "must be in [1, episodes]");
  }
  c.agents_min = lo;
  c.agents_max = hi;
  c.validate();
  o.segmentation.validate();
  o.source.validate();
  const auto dir = prepare_out_dir(o.out, "learning-curves", /*allow_existing=*/true);
  const exp::PreparedMap prepared =
      exp::prepare(o.source, o.segmentation, c.sim.sensor_range_cells);
  const std::vector<learn::TrainingMap> maps = {{prepared.name, &prepared.map, &prepared.graph}};

  // Rows already written by an earlier, interrupted run are kept.
  const auto csv = dir / "figure5.csv";
  std::map<std::pair<std::string, int>, std::pair<double, double>> done;
  if (std::filesystem::exists(csv)) {
    std::istringstream in(read_file(csv));
    std::string line;
    std::getline(in, line);
    if (line != kHeader)
      throw InputError(csv.string(), "unexpected header, expected " + std::string(kHeader));
    while (std::getline(in, line)) {
      std::vector<std::string> f;
      std::stringstream ss(line);
      for (std::string item; std::getline(ss, item, ',');)
        f.push_back(item);
      if (f.size() != 7)
        continue;
      done[{f[0], std::stoi(f[1])}] = {std::stod(f[4]), std::stod(f[5])};
    }
  } else {
    write_file_atomic(csv, std::string(kHeader) + "\n");
  }
  for (learn::TrainMode mode : modes) {
    for (int n = lo; n <= hi; ++n) {
      if (done.count({learn::to_string(mode), n}))
        continue;
      const auto t0 = std::chrono::steady_clock::now();
      learn::TrainConfig tc = c;
      tc.mode = mode;
      tc.agents_min = tc.agents_max = n;
      learn::Trainer trainer(tc, maps);
      double sum = 0.0;
      double sum_sq = 0.0;
      double coverage = 0.0;
      while (trainer.episode() < tc.episodes) {
        const learn::EpisodeLog log = trainer.run_episode();
        if (log.episode >= tc.episodes - o.last) {
          sum += log.mean_distance;
          sum_sq += log.mean_distance * log.mean_distance;
          coverage += log.coverage;
        }
      }
      const auto k = static_cast<double>(o.last);
      const double mean = sum / k;
      const double sd = std::sqrt(std::max(sum_sq / k - mean * mean, 0.0));
      append_line_durable(csv, learn::to_string(mode) + "," + std::to_string(n) + "," +
                                   std::to_string(tc.episodes) + "," + std::to_string(o.last) +
                                   "," + fmt(mean) + "," + fmt(sd) + "," + fmt(coverage / k));
      done[{learn::to_string(mode), n}] = {mean, sd};
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      log_info(learn::to_string(mode) + " with " + std::to_string(n) + " agents: mean distance " +
               fmt(mean) + " over the last " + std::to_string(o.last) + " episodes (" + fmt(wall) +
               " s)");
    }
  }
  viz::LinePlot plot;
  plot.title = "MAG-DQN on " + prepared.name + ": mean distance of the last " +
               std::to_string(o.last) + " of " + std::to_string(c.episodes) + " episodes";
  plot.x_label = "agents";
  plot.y_label = "distance per agent (cells)";
  plot.y_includes_zero = true;
  for (learn::TrainMode mode : modes) {
    viz::Series s;
    s.name = learn::to_string(mode);
    std::vector<double> err;
    for (int n = lo; n <= hi; ++n) {
      const auto& v = done.at({s.name, n});
      s.xs.push_back(n);
      s.ys.push_back(v.first);
      err.push_back(v.second);
    }
    s.y_err = err;
    plot.series.push_back(std::move(s));
  }
  viz::render_line_plot(dir / "figure5.png", plot);
  std::printf("results in %s/{figure5.csv,figure5.png}\n", dir.string().c_str());
}

void add_learning_curves_command(CLI::App& parent) {
  auto o = std::make_shared<CurvesOptions>();
  CLI::App* app = parent.add_subcommand(
      "learning-curves",
      "the paper's Figure 5: centralised vs decentralised MAG-DQN training per team size");
  add_map_options(*app, o->source);
  add_sim_options(*app, o->config.sim);
  add_segmentation_options(*app, o->segmentation);
  add_planner_options(*app, o->config.planner);
  o->config.episodes = 800;
  app->add_option("--episodes", o->config.episodes, "training episodes per team size and mode")
      ->capture_default_str();
  app->add_option("--last", o->last, "episodes at the end whose mean distance is reported")
      ->capture_default_str();
  app->add_option("--agents", o->agents, "team sizes, N or MIN-MAX")->capture_default_str();
  app->add_option("--modes", o->modes, "comma-separated: centralised, decentralised")
      ->capture_default_str();
  app->add_option("--features", o->features, "node features: paper, paper+distance, extended")
      ->capture_default_str();
  app->add_option("--reward", o->reward, "reward: team, agent or distance")->capture_default_str();
  app->add_option("--max-decisions", o->config.max_decisions, "decision cap per episode")
      ->capture_default_str();
  app->add_option("--seed", o->config.seed, "root seed")->capture_default_str();
  app->add_option("--out", o->out,
                  "output folder; rerunning with it resumes (default runs/learning-curves-<utc>)")
      ->type_name("DIR");
  app->callback([o] { run(*o); });
}

const CommandRegistrar registrar("learning-curves", add_learning_curves_command);

}  // namespace
}  // namespace magex::cli
