// SPDX-License-Identifier: MIT
// The options of one MAG-DQN training, shared by `magex train` and `magex learning-curves`.
#include <cstdint>
#include <string>

#include "commands.hpp"
#include "magex/exp/training_run.hpp"
#include "magex/learn/cheb_gcn.hpp"
#include "magex/learn/node_features.hpp"
#include "magex/learn/td_loss.hpp"
#include "params_cli.hpp"

namespace magex::cli {

void add_learning_options(CLI::App& app, learn::TrainConfig& config, LearningOptions& names) {
  // The table's settings (--reward, --discount, --loss and --decision among them); the commands
  // declare --episodes themselves.
  add_params(app, exp::training_params(), config,
             ParamFilter{.reader = "", .only = {}, .except = {"episodes", "min-agents-per-node"}});
  app.add_option("--features", names.features,
                 std::string("node features: ") + learn::kFeatureSetNames)
      ->capture_default_str();
  app.add_option("--widths", names.widths, "Chebyshev layer widths")->capture_default_str();
  app.add_option("--distance-prior", names.distance_prior,
                 "add -W x (path distance in mean edge lengths) to every Q-value, a fixed prior "
                 "the network corrects (with +frontier: the distance to the node's nearest "
                 "undetected cell); needs a paper+territory feature set; 0 = none")
      ->capture_default_str();
  app.add_option("--train-decision", config.train_decision,
                 "decision rule of the training episodes, if not --decision's (the model acts "
                 "with --decision)")
      ->check(
          CLI::IsMember({learn::kSequentialDecision, learn::kJointDecision, learn::kTeamDecision}));
  app.add_option("--lr-end", config.learning_rate_end,
                 "learning rate at the last episode, falling linearly from --lr (default: "
                 "constant --lr)");
}

void apply_learning_options(const LearningOptions& names, learn::TrainConfig& config) {
  const learn::FeatureSet features = learn::parse_feature_set(names.features);
  config.network.feature_set = learn::feature_set_name(features);
  config.network.input_features = learn::feature_count(features);
  config.network.input_prior = learn::distance_prior(features, names.distance_prior);
  config.network.layer_widths = names.widths;
}

}  // namespace magex::cli
