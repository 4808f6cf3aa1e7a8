// SPDX-License-Identifier: MIT
// `magex trace`: the paper's Figure 4, the motion traces of a team from one start, one panel per
// planner, plus each planner's trace.csv.
#include <cstdio>

#include "commands.hpp"

namespace magex::cli {
namespace {

void add_trace_command(CLI::App& parent) {
  auto o = std::make_shared<TraceOptions>();
  CLI::App* app = parent.add_subcommand(
      "trace", "draw the agents' motion traces from one start, one panel per planner (Figure 4)");
  add_trace_options(*app, *o, "trace");
  app->callback([o, app] {
    const TraceRun run = run_traces(*o, "trace", *app);
    std::printf("output in %s/{traces.png,trials.csv,trace_<planner>.csv,map.pgm}\n",
                run.dir.string().c_str());
  });
}

const CommandRegistrar registrar("trace", add_trace_command);

}  // namespace
}  // namespace magex::cli
