// SPDX-License-Identifier: MIT
// `magex compare`: per-map and per-team-size ratios of planners to a baseline from the trials.csv
// files of `magex eval` (exp::compare_trials), pooled over the files, with standard errors and,
// with --limit, the count of cells above a ratio; --metric makespan divides makespans instead.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "magex/exp/compare.hpp"

namespace magex::cli {
namespace {

struct CompareOptions {
  std::vector<std::string> inputs;
  std::string baseline = "hungarian";
  std::string planners;
  std::string limit;
  std::string metric = "mean-distance";
};

void run(const CompareOptions& o) {
  std::vector<exp::CompareInput> inputs;
  for (const std::string& text : o.inputs)
    inputs.push_back(exp::parse_compare_input(text));
  const std::vector<exp::RatioLimit> limits =
      o.limit.empty() ? std::vector<exp::RatioLimit>{} : exp::parse_ratio_limits(o.limit);
  const exp::Comparison comparison = exp::compare_trials(
      inputs, o.baseline, split_list(o.planners), limits, exp::parse_compare_metric(o.metric));
  const std::string text = exp::comparison_markdown(comparison);
  std::fwrite(text.data(), 1, text.size(), stdout);
}

void add_compare_command(CLI::App& parent) {
  auto o = std::make_shared<CompareOptions>();
  CLI::App* app = parent.add_subcommand(
      "compare",
      "ratios of planners to a baseline per map and team size, pooled over trials.csv files");
  app->add_option("inputs", o->inputs,
                  "trials.csv files or eval folders; LABEL=PATH names that file's non-baseline "
                  "trials LABEL (two models of one planner)")
      ->required()
      ->type_name("[LABEL=]PATH");
  app->add_option("--baseline", o->baseline, "the planner every other is divided by")
      ->capture_default_str();
  app->add_option("--planners", o->planners,
                  "comma-separated planners or labels to compare (default: all but the baseline)");
  app->add_option("--limit", o->limit,
                  "mark and count the per-map cells above a ratio: RATIO, or AGENTS:RATIO items "
                  "such as 1-3:1.05,4-10:1");
  app->add_option("--metric", o->metric,
                  "what is divided: mean-distance (per agent) or makespan, in cells")
      ->capture_default_str();
  app->callback([o] { run(*o); });
}

const CommandRegistrar registrar("compare", add_compare_command);

}  // namespace
}  // namespace magex::cli
