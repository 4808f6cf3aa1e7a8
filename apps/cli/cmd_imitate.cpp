// SPDX-License-Identifier: MIT
// `magex imitate`: supervised training of the MAG-DQN network on a teacher's demonstrations
// (learn::ImitationTrainer); the model file it writes is read by the magdqn planner and by
// `magex train --model` (DQN fine-tuning).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "magex/core/log.hpp"
#include "magex/exp/training_run.hpp"
#include "magex/learn/imitation.hpp"
#include "magex/learn/model_file.hpp"
#include "magex/learn/node_features.hpp"

namespace magex::cli {
namespace {

namespace fs = std::filesystem;

struct ImitateOptions {
  learn::ImitationConfig config;
  std::string demos;
  std::string validation_demos;
  std::vector<int> widths{32, 32};
  double distance_prior = 0.0;
  std::string decision;  ///< empty: the demonstrations'
  std::string value_loss = "huber";
  std::string model;
  int checkpoint_every = 1;
  bool resume = false;
  std::string out;
};

std::string number(double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.9g", x);
  return buffer;
}

void run(ImitateOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  learn::Demonstrations read = learn::read_demonstrations(o.demos);
  if (read.episodes.empty())
    throw InputError(o.demos, "holds no finished episode to learn from");
  std::optional<std::vector<bool>> held_out;
  if (!o.validation_demos.empty()) {
    auto [merged, flags] = learn::merge_demonstrations(
        std::move(read), learn::read_demonstrations(o.validation_demos), o.validation_demos);
    read = std::move(merged);
    held_out = std::move(flags);
  }
  auto demos = std::make_shared<const learn::Demonstrations>(std::move(read));
  const double read_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  learn::ImitationConfig& c = o.config;
  const learn::FeatureSet features = learn::parse_feature_set(demos->header.feature_set);
  c.network.feature_set = demos->header.feature_set;
  c.network.input_features = demos->header.features;
  c.network.layer_widths = o.widths;
  c.network.input_prior = learn::distance_prior(features, o.distance_prior);
  c.network.decision = o.decision.empty() ? demos->header.decision : o.decision;
  c.network.graph_target = demos->header.graph_target;  // what the teacher's episodes played
  c.network.graph_redecide = demos->header.graph_redecide;
  c.network.explored_rule = demos->header.explored_rule;
  c.value_loss = learn::parse_value_loss(o.value_loss);
  c.validate();
  if (o.checkpoint_every < 1)
    throw ConfigError("checkpoint_every", std::to_string(o.checkpoint_every), "must be >= 1");
  std::optional<learn::ChebGcn> initial;
  if (!o.model.empty())
    initial = learn::load_model(o.model, c.network);

  const auto dir = prepare_out_dir(o.out, "imitate", /*allow_existing=*/o.resume);
  const fs::path checkpoint = dir / "checkpoint.bin";
  const fs::path csv = dir / "imitate.csv";
  constexpr const char* kHeader =
      "epoch,train_loss,validation_loss,validation_agreement,train_rows,validation_rows";
  learn::ImitationTrainer trainer(c, demos, std::move(initial), held_out);
  if (o.resume && fs::exists(checkpoint)) {
    trainer.load_checkpoint(checkpoint);
    log_info("resuming after epoch " + std::to_string(trainer.epoch()));
  }
  exp::truncate_training_log(csv, kHeader, trainer.epoch() + 1);
  nlohmann::json manifest = {{"command", command_line()},
                             {"demos", o.demos},
                             {"validation_demos", o.validation_demos},
                             {"teacher", demos->header.teacher},
                             {"episodes", demos->episodes.size()},
                             {"train_rows", trainer.train_samples().size()},
                             {"validation_rows", trainer.validation_samples().size()},
                             {"features", c.network.feature_set},
                             {"layer_widths", c.network.layer_widths},
                             {"chebyshev_order", c.network.chebyshev_order},
                             {"decision", c.network.decision},
                             {"learned_prior", c.network.learned_prior},
                             {"state_value", c.network.state_value},
                             {"epochs", c.epochs},
                             {"seed", c.seed}};
  if (c.network.graph_target != "centre") {
    manifest["graph_target"] = c.network.graph_target;
    manifest["graph_redecide"] = c.network.graph_redecide;
  }
  write_file_atomic(dir / "manifest.json", manifest.dump(2) + "\n");
  log_info(std::to_string(trainer.train_samples().size()) + " training rows, " +
           std::to_string(trainer.validation_samples().size()) + " held-out rows from " +
           std::to_string(demos->episodes.size()) + " episodes");
  const auto t1 = std::chrono::steady_clock::now();
  learn::ImitationEpoch last = trainer.evaluate();
  while (trainer.epoch() < c.epochs) {
    last = trainer.run_epoch();
    append_line_durable(
        csv, std::to_string(last.epoch) + "," + number(last.train_loss) + "," +
                 number(last.validation_loss) + "," + number(last.validation_agreement) + "," +
                 std::to_string(last.train_rows) + "," + std::to_string(last.validation_rows));
    log_info("epoch " + std::to_string(last.epoch) + ": train loss " + number(last.train_loss) +
             ", held-out loss " + number(last.validation_loss) + ", agreement " +
             number(last.validation_agreement));
    if (last.epoch % o.checkpoint_every == 0 || last.epoch == c.epochs) {
      learn::save_model(dir / "model.json", trainer.network());
      trainer.save_checkpoint(checkpoint);
    }
  }
  if (!fs::exists(dir / "model.json"))
    learn::save_model(dir / "model.json", trainer.network());
  const double train_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  std::printf(
      "imitated %s to epoch %d: held-out loss %s, agreement %s; model in %s (read %.1f s, "
      "trained %.1f s)\n",
      demos->header.teacher.c_str(), trainer.epoch(), number(last.validation_loss).c_str(),
      number(last.validation_agreement).c_str(), (dir / "model.json").string().c_str(), read_s,
      train_s);
}

void add_imitate_command(CLI::App& parent) {
  auto o = std::make_shared<ImitateOptions>();
  learn::ImitationConfig& c = o->config;
  CLI::App* app = parent.add_subcommand(
      "imitate",
      "train a MAG-DQN network to imitate a teacher's demonstrations (magex demonstrate); the "
      "model file feeds the magdqn planner and `magex train --model` (docs/learning.md)");
  app->add_option("--demos", o->demos, "the demonstration folder (or its demos.bin)")
      ->required()
      ->type_name("DIR");
  app->add_option("--validation-demos", o->validation_demos,
                  "hold out these demonstrations (e.g. on validation-split maps) for the "
                  "held-out loss and agreement, instead of --validation-fraction of --demos")
      ->type_name("DIR");
  app->add_option("--widths", o->widths, "Chebyshev layer widths")->capture_default_str();
  app->add_option("--chebyshev-order", c.network.chebyshev_order, "K")->capture_default_str();
  app->add_option("--distance-prior", o->distance_prior,
                  "add -W x (path distance in mean edge lengths) to every Q-value (a "
                  "paper+territory feature set); 0 = none")
      ->capture_default_str();
  app->add_flag("--learned-prior", c.network.learned_prior,
                "make the prior's weights parameters of the network, started from "
                "--distance-prior (zero without it) and trained with the rest");
  app->add_flag("--state-value", c.network.state_value, "learn a state value V(s) (dueling)");
  app->add_option("--decision", o->decision,
                  "decision rule recorded in the model (default: the demonstrations')")
      ->check(CLI::IsMember({"sequential", "joint", "team"}));
  app->add_option("--epochs", c.epochs, "passes over the training rows")->capture_default_str();
  app->add_option("--batch", c.batch_size, "rows per minibatch")->capture_default_str();
  app->add_option("--lr", c.adam.learning_rate, "Adam learning rate")->capture_default_str();
  app->add_option("--max-grad-norm", c.adam.max_grad_norm, "clip the gradient norm; 0 = off")
      ->capture_default_str();
  app->add_option("--temperature", c.temperature, "softmax temperature T of the choice losses")
      ->capture_default_str();
  app->add_option("--choice-weight", c.choice_weight,
                  "weight of the cross-entropy of the teacher's choice")
      ->capture_default_str();
  app->add_option("--value-weight", c.value_weight,
                  "weight of the regression of Q on the teacher's values (when recorded)")
      ->capture_default_str();
  app->add_option("--value-loss", o->value_loss, "squared or huber")->capture_default_str();
  app->add_option("--listwise-weight", c.listwise_weight,
                  "weight of the listwise softmax loss on the teacher's values")
      ->capture_default_str();
  app->add_option("--validation-fraction", c.validation_fraction,
                  "share of the episodes held out for the validation loss and agreement")
      ->capture_default_str();
  app->add_option("--seed", c.seed, "root seed (initial weights, order, held-out episodes)")
      ->capture_default_str();
  app->add_option("--model", o->model, "start from this model file (same shape)")
      ->type_name("FILE");
  app->add_option("--checkpoint-every", o->checkpoint_every, "epochs between checkpoints")
      ->capture_default_str();
  app->add_flag("--resume", o->resume, "continue from DIR/checkpoint.bin");
  app->add_option("--out", o->out, "output folder (default runs/imitate-<utc>)")->type_name("DIR");
  app->callback([o] { run(*o); });
}

const CommandRegistrar registrar("imitate", add_imitate_command);

}  // namespace
}  // namespace magex::cli
