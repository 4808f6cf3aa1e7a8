// SPDX-License-Identifier: MIT
// `magex extend-model`: a trained model as a network of a higher Chebyshev order that decides
// identically (learn::with_chebyshev_order), the start of a fine-tuning at that order.
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "magex/learn/cheb_gcn.hpp"
#include "magex/learn/model_file.hpp"

namespace magex::cli {
namespace {

struct ExtendOptions {
  std::string model;
  int order = 2;
  std::string out;
};

void run(const ExtendOptions& o) {
  const learn::ChebGcn from = learn::load_model(o.model);
  const learn::ChebGcn to = learn::with_chebyshev_order(from, o.order);
  learn::save_model(o.out, to);
  std::printf("%s: K = %d model of %s (the weights of the added orders zero: it decides alike)\n",
              o.out.c_str(), o.order, o.model.c_str());
}

void add_extend_model_command(CLI::App& parent) {
  auto o = std::make_shared<ExtendOptions>();
  CLI::App* app = parent.add_subcommand(
      "extend-model",
      "write a MAG-DQN model as a network of a higher Chebyshev order K that decides identically "
      "(the added orders' weights zero), to fine-tune with `magex train --model`");
  app->add_option("--model", o->model, "the model file to extend (one network)")
      ->required()
      ->type_name("FILE");
  app->add_option("--chebyshev-order", o->order, "K of the written network, >= the model's")
      ->required();
  app->add_option("--out", o->out, "the model file to write")->required()->type_name("FILE");
  app->callback([o] { run(*o); });
}

const CommandRegistrar registrar("extend-model", add_extend_model_command);

}  // namespace
}  // namespace magex::cli
