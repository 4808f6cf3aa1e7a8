// SPDX-License-Identifier: MIT
// `magex view`: the episodes of `trace` (one team from one start, one per planner) as a
// self-contained animated page, index.html, and optionally one of them as an animated GIF.
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "commands.hpp"
#include "magex/core/error.hpp"
#include "magex/viz/episode_gif.hpp"
#include "magex/viz/html_view.hpp"

namespace magex::cli {
namespace {

struct ViewOptions {
  TraceOptions trace;
  bool gif = false;
  std::string gif_planner;  // empty: the first of --planners
  viz::GifOptions gif_options;
};

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names)
    out += (out.empty() ? "" : ", ") + n;
  return out;
}

void run(const ViewOptions& o, const CLI::App& app) {
  std::string gif_planner;
  const TraceRun run = run_traces(o.trace, "view", app, [&](const std::vector<std::string>& names) {
    if (!o.gif_planner.empty() &&
        std::find(names.begin(), names.end(), o.gif_planner) == names.end()) {
      throw ConfigError("gif-planner", o.gif_planner,
                        "expected one of the --planners (" + joined(names) + ")");
    }
    if (!o.gif_planner.empty() && !o.gif) {
      throw ConfigError("gif-planner", o.gif_planner, "needs --gif");
    }
    // The GIF's options are read only with --gif.
    for (const char* option : {"--gif-frames", "--gif-scale"}) {
      const CLI::Option* given = app.get_option_no_throw(option);
      if (!o.gif && given != nullptr && given->count() > 0) {
        throw ConfigError(std::string(option).substr(2), given->as<std::string>(), "needs --gif");
      }
    }
    o.gif_options.validate();
    gif_planner = o.gif_planner.empty() ? names.front() : o.gif_planner;
  });
  const exp::PreparedMap& prepared = run.prepared;
  const int agents = o.trace.agents;
  const std::string team = std::to_string(agents) + (agents == 1 ? " agent" : " agents");

  viz::HtmlView view;
  view.title = prepared.name + ", " + team + " from (" + std::to_string(run.start.x) + ", " +
               std::to_string(run.start.y) + "), sensor range " +
               std::to_string(o.trace.sim.sensor_range_cells) + " cells";
  view.map = &prepared.map;
  view.graph = &prepared.graph;
  view.start = run.start;
  view.num_agents = agents;
  for (std::size_t i = 0; i < run.planners.size(); ++i) {
    view.episodes.push_back({run.planners[i], &run.episodes[i]});
  }
  const auto page = run.dir / "index.html";
  viz::write_html_view(page, view);
  std::printf("index.html       %ju bytes\n",
              static_cast<std::uintmax_t>(std::filesystem::file_size(page)));

  if (o.gif) {
    const auto at = std::find(run.planners.begin(), run.planners.end(), gif_planner);
    const auto& episode = run.episodes[static_cast<std::size_t>(at - run.planners.begin())];
    viz::GifOptions options = o.gif_options;
    options.title = prepared.name + ": " + gif_planner + ", " + team;
    const viz::GifInfo info = viz::write_episode_gif(run.dir / "episode.gif", prepared.map, episode,
                                                     agents, run.start, options);
    std::printf("episode.gif      %ju bytes, %d x %d px, %d frames (%s)\n", info.bytes,
                info.width_px, info.height_px, info.frames, gif_planner.c_str());
  }
  std::printf("output in %s/{index.html,%straces.png,trials.csv,trace_<planner>.csv,map.pgm}\n",
              run.dir.string().c_str(), o.gif ? "episode.gif," : "");
}

void add_view_command(CLI::App& parent) {
  auto o = std::make_shared<ViewOptions>();
  CLI::App* app = parent.add_subcommand(
      "view",
      "animate the episodes of trace (one team, one start, one per planner) in one "
      "self-contained page, DIR/index.html, and optionally as an animated GIF");
  add_trace_options(*app, o->trace, "view");
  app->add_flag("--gif", o->gif, "also write DIR/episode.gif, one planner's episode animated");
  app->add_option("--gif-planner", o->gif_planner,
                  "the planner the GIF shows (default: the first of --planners)")
      ->type_name("NAME");
  app->add_option("--gif-frames", o->gif_options.frames, "GIF frames, evenly spaced in time")
      ->check(CLI::Range(2, 10000))
      ->capture_default_str();
  app->add_option("--gif-scale", o->gif_options.pixels_per_cell,
                  "GIF pixels per cell (0: the largest integer scale that fits 480 x 480 px)")
      ->check(CLI::Range(0.0, 64.0))
      ->capture_default_str();
  app->callback([o, app] { run(*o, *app); });
}

const CommandRegistrar registrar("view", add_view_command);

}  // namespace
}  // namespace magex::cli
