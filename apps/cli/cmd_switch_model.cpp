// SPDX-License-Identifier: MIT
// `magex switch-model`: two trained model files as one switched model (learn::SwitchedModel):
// the first decides in sparse teams, the second from --threshold agents per region-graph node.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "magex/core/error.hpp"
#include "magex/learn/model_file.hpp"

namespace magex::cli {
namespace {

struct SwitchOptions {
  std::string sparse;
  std::string crowded;
  double threshold = 0.0;
  std::string out;
};

void run(const SwitchOptions& o) {
  if (!(o.threshold > 0.0) || !std::isfinite(o.threshold)) {
    throw ConfigError("threshold", std::to_string(o.threshold),
                      "must be a finite number of agents per node > 0");
  }
  learn::SwitchedModel model{learn::load_model(o.sparse), learn::load_model(o.crowded),
                             o.threshold};
  learn::check_switched_model(model, o.sparse + " and " + o.crowded);
  learn::save_switched_model(o.out, model);
  std::printf("switched model in %s: %s below %g agents per node, %s from there on\n",
              o.out.c_str(), o.sparse.c_str(), o.threshold, o.crowded.c_str());
}

void add_switch_model_command(CLI::App& parent) {
  auto o = std::make_shared<SwitchOptions>();
  CLI::App* app = parent.add_subcommand(
      "switch-model",
      "join two MAG-DQN models into one that picks by team crowding (agents per region node)");
  app->add_option("--sparse", o->sparse, "model file that decides below the threshold")
      ->required()
      ->type_name("FILE");
  app->add_option("--crowded", o->crowded, "model file that decides from the threshold on")
      ->required()
      ->type_name("FILE");
  app->add_option("--threshold", o->threshold,
                  "agents per region-graph node from which the crowded model decides")
      ->required();
  app->add_option("--out", o->out, "the switched model file to write")
      ->required()
      ->type_name("FILE");
  app->callback([o] { run(*o); });
}

const CommandRegistrar registrar("switch-model", add_switch_model_command);

}  // namespace
}  // namespace magex::cli
