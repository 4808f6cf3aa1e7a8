// SPDX-License-Identifier: MIT
// `magex learning-curves`: the paper's Figure 5, centralised against decentralised training: for
// each team size, train from scratch on one map and report the mean distance per agent of the
// last episodes.
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "magex/exp/learning_curves.hpp"
#include "magex/learn/trainer.hpp"
#include "params_cli.hpp"

namespace magex::cli {
namespace {

struct CurvesOptions {
  learn::TrainConfig config;
  exp::MapSource source;
  exp::SegmentationSettings segmentation;
  std::string agents = "1-10";
  std::string modes = "centralised,decentralised";
  std::int64_t last = 100;
  int threads = 1;
  std::string out;
};

void run(CurvesOptions& o) {
  exp::LearningCurvesConfig curves;
  learn::TrainConfig& c = o.config;
  const auto [lo, hi] = parse_agent_range(o.agents);
  curves.modes.clear();
  for (const std::string& m : split_list(o.modes))
    curves.modes.push_back(learn::parse_train_mode(m));
  curves.train = c;
  curves.map = o.source;
  curves.segmentation = o.segmentation;
  curves.agents_min = lo;
  curves.agents_max = hi;
  curves.last = o.last;
  curves.threads = o.threads;
  curves.validate();
  const auto dir = prepare_out_dir(o.out, "learning-curves", /*allow_existing=*/true);
  exp::run_learning_curves(curves, dir, command_line());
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
  // Only the planner options training reads (the magdqn rows: the explored rule, the model).
  add_planner_options(*app, o->config.planner,
                      ParamFilter{.reader = "magdqn", .only = {}, .except = {}});
  o->config.episodes = 800;
  app->add_option("--episodes", o->config.episodes, "training episodes per team size and mode")
      ->capture_default_str();
  app->add_option("--last", o->last, "episodes at the end whose mean distance is reported")
      ->capture_default_str();
  app->add_option("--agents", o->agents, "team sizes, N or MIN-MAX")->capture_default_str();
  app->add_option("--modes", o->modes, "comma-separated: centralised, decentralised")
      ->capture_default_str();
  add_learning_options(*app, o->config);
  app->add_option("--threads", o->threads,
                  "trainings at once; 0 = all cores (the numbers do not depend on it)")
      ->capture_default_str();
  app->add_option("--out", o->out,
                  "output folder; rerunning with it resumes (default runs/learning-curves-<utc>)")
      ->type_name("DIR");
  app->callback([o] { run(*o); });
}

const CommandRegistrar registrar("learning-curves", add_learning_curves_command);

}  // namespace
}  // namespace magex::cli
