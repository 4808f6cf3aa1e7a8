// SPDX-License-Identifier: MIT
// The options of one MAG-DQN training, shared by `magex train` and `magex learning-curves`.
#include <string>

#include "commands.hpp"
#include "magex/exp/training_run.hpp"
#include "params_cli.hpp"

namespace magex::cli {

void add_learning_options(CLI::App& app, learn::TrainConfig& config) {
  // The table's settings (--features, --widths, --reward, --discount, --loss and --decision among
  // them); the commands declare --agents, --mode and --episodes themselves (train from the
  // table, learning-curves per curve).
  add_params(app, exp::training_params(), config,
             ParamFilter{.reader = "",
                         .only = {},
                         .except = {"agents", "mode", "episodes", "min-agents-per-node"}});
}

}  // namespace magex::cli
