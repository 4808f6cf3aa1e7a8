// SPDX-License-Identifier: MIT
// The options of one MAG-DQN training, shared by `magex train` and `magex learning-curves`.
#include <cstdint>
#include <string>

#include "commands.hpp"
#include "magex/learn/cheb_gcn.hpp"
#include "magex/learn/node_features.hpp"
#include "magex/learn/td_loss.hpp"

namespace magex::cli {

void add_learning_options(CLI::App& app, learn::TrainConfig& config, LearningOptions& names) {
  app.add_option("--features", names.features,
                 std::string("node features: ") + learn::kFeatureSetNames)
      ->capture_default_str();
  app.add_option("--widths", names.widths, "Chebyshev layer widths")->capture_default_str();
  app.add_option("--chebyshev-order", config.network.chebyshev_order, "K")->capture_default_str();
  app.add_option("--distance-prior", names.distance_prior,
                 "add -W x (path distance in mean edge lengths) to every Q-value, a fixed prior "
                 "the network corrects (with +frontier: the distance to the node's nearest "
                 "undetected cell); needs a paper+territory feature set; 0 = none")
      ->capture_default_str();
  app.add_flag("--state-value", config.network.state_value,
               "learn a state value V(s) from the mean node features beside the per-node "
               "advantages (dueling); decisions use the advantages, recorded in the model file");
  app.add_flag("--learned-prior", config.network.learned_prior,
               "make the distance prior's weights parameters of the network, started from "
               "--distance-prior and trained with the rest; recorded in the model file");
  app.add_option("--decision", config.network.decision,
                 "how Q-values become targets: sequential (the paper's: idle agents in index "
                 "order), joint (the idle agents together, maximising their summed Q) or team "
                 "(re-assign the whole team at every event, maximising the summed Q); recorded "
                 "in the model file")
      ->check(
          CLI::IsMember({learn::kSequentialDecision, learn::kJointDecision, learn::kTeamDecision}))
      ->capture_default_str();
  app.add_option("--train-decision", config.train_decision,
                 "decision rule of the training episodes, if not --decision's (the model acts "
                 "with --decision)")
      ->check(
          CLI::IsMember({learn::kSequentialDecision, learn::kJointDecision, learn::kTeamDecision}));
  app.add_option("--reward", names.reward,
                 "reward: team, agent, distance, team-distance or team-mean-distance "
                 "(docs/learning.md)")
      ->capture_default_str();
  app.add_option("--coverage-weight", config.coverage_weight, "beta of the reward")
      ->capture_default_str();
  app.add_option("--terminal-bonus", config.terminal_bonus,
                 "reward added when every node is explored")
      ->capture_default_str();
  app.add_option("--discount", names.discount, "decision (gamma per decision) or elapsed")
      ->capture_default_str();
  app.add_option("--gamma", config.dqn.discount, "discount factor")->capture_default_str();
  app.add_option("--lr", config.dqn.adam.learning_rate, "Adam learning rate")
      ->capture_default_str();
  app.add_option("--lr-end", config.learning_rate_end,
                 "learning rate at the last episode, falling linearly from --lr (default: "
                 "constant --lr)");
  app.add_option("--batch", config.dqn.batch_size, "batch size")->capture_default_str();
  app.add_option("--target-sync", config.dqn.target_sync_updates,
                 "updates between target-network copies")
      ->capture_default_str();
  app.add_option("--replay", config.dqn.replay_capacity, "replay memory, transitions")
      ->capture_default_str();
  app.add_option("--loss", names.loss, "squared or huber")->capture_default_str();
  app.add_flag("--double-dqn", config.dqn.double_dqn, "Double DQN targets");
  app.add_flag_function(
      "--no-mask", [&config](std::int64_t) { config.dqn.mask_invalid_actions = false; },
      "take max over every node of s' in the TD target, not only the valid ones");
  app.add_option("--epsilon-start", config.epsilon_start, "exploration at episode 0")
      ->capture_default_str();
  app.add_option("--epsilon-end", config.epsilon_end, "exploration at the last episode")
      ->capture_default_str();
  app.add_option("--max-decisions", config.max_decisions,
                 "decision cap per episode (the paper's 100); 0 = none")
      ->capture_default_str();
  app.add_option("--updates-per-transition", config.updates_per_transition,
                 "gradient steps per stored transition")
      ->capture_default_str();
  app.add_option("--n-step", config.n_step,
                 "transitions per stored return: 1 = one-step TD, n = n-step returns, 0 = the "
                 "return to the episode's end (Monte Carlo)")
      ->capture_default_str();
  app.add_option("--seed", config.seed, "root seed")->capture_default_str();
}

void apply_learning_options(const LearningOptions& names, learn::TrainConfig& config) {
  config.reward = learn::parse_reward(names.reward);
  config.discount_mode = learn::parse_discount_mode(names.discount);
  const learn::FeatureSet features = learn::parse_feature_set(names.features);
  config.network.feature_set = learn::feature_set_name(features);
  config.network.input_features = learn::feature_count(features);
  config.network.input_prior = learn::distance_prior(features, names.distance_prior);
  config.network.layer_widths = names.widths;
  config.dqn.loss = learn::parse_td_loss(names.loss);
}

}  // namespace magex::cli
