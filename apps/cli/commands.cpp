// SPDX-License-Identifier: MIT
#include "commands.hpp"

#include <algorithm>
#include <regex>

#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "magex/exp/manifest.hpp"
#include "magex/exp/trial.hpp"

namespace magex::cli {

std::vector<Command>& commands() {
  static std::vector<Command> registry;
  return registry;
}

CommandRegistrar::CommandRegistrar(std::string name, std::function<void(CLI::App&)> add) {
  auto& registry = commands();
  registry.push_back({std::move(name), std::move(add)});
  std::sort(registry.begin(), registry.end(),
            [](const Command& a, const Command& b) { return a.name < b.name; });
}

void add_map_options(CLI::App& app, exp::MapSource& source,
                     std::vector<std::filesystem::path>* many) {
  if (many != nullptr) {
    app.add_option("--map", *many,
                   "map files: PNG, PGM or ROS map_server YAML (default: a generated office floor "
                   "plan)")
        ->type_name("PATH...");
  } else {
    app.add_option_function<std::string>(
           "--map", [&source](const std::string& path) { source.path = path; },
           "map file: PNG, PGM or ROS map_server YAML (default: a generated office floor plan)")
        ->type_name("PATH");
  }
  app.add_option("--downsample", source.prepare.downsample,
                 "integer factor, min-pooled: a cell is an obstacle if any of its pixels is")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_flag("--crop", source.prepare.crop, "crop to the free space's bounding box first");
  app.add_option("--free-threshold", source.read.free_threshold,
                 "gray level at or above which a pixel is free (PNG/PGM)")
      ->check(CLI::Range(1, 255))
      ->capture_default_str();
  app.add_option("--map-seed", source.floorplan_seed, "seed of the generated floor plan")
      ->capture_default_str();
  app.add_option_function<std::string>(
         "--map-size",
         [&source](const std::string& text) {
           static const std::regex pattern(R"((\d{1,4})x(\d{1,4}))");
           std::smatch m;
           if (!std::regex_match(text, m, pattern)) {
             throw ConfigError("map-size", text, "expected WIDTHxHEIGHT in cells, e.g. 120x100");
           }
           source.floorplan.width_cells = std::stoi(m[1]);
           source.floorplan.height_cells = std::stoi(m[2]);
         },
         "size of the generated floor plan, WIDTHxHEIGHT cells (default 120x100)")
      ->type_name("WxH");
}

void add_sim_options(CLI::App& app, sim::SimConfig& config) {
  app.add_option("--sensor-range", config.sensor_range_cells, "lidar radius, cells")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  app.add_option("--coverage", config.coverage_target,
                 "the episode ends when this share of reachable free cells is detected")
      ->check(CLI::Range(1e-9, 1.0))
      ->capture_default_str();
}

std::filesystem::path prepare_out_dir(const std::string& out, const std::string& command,
                                      bool allow_existing) {
  namespace fs = std::filesystem;
  const fs::path dir = out.empty() ? fs::path("runs") / (command + "-" + exp::utc_now_stamp())
                                   : fs::path(out);
  std::error_code ec;
  if (fs::exists(dir, ec) && fs::is_directory(dir, ec) && !allow_existing &&
      !fs::is_empty(dir, ec)) {
    throw InputError(dir.string(),
                     "output folder already holds files; give a new --out so that earlier "
                     "results are not overwritten");
  }
  ensure_directory(dir);
  return dir;
}

}  // namespace magex::cli

namespace magex::cli {

std::vector<exp::MapSource> map_sources(const exp::MapSource& shared,
                                        const std::vector<std::filesystem::path>& paths) {
  std::vector<exp::MapSource> out;
  if (paths.empty()) out.push_back(shared);
  for (const auto& p : paths) {
    exp::MapSource s = shared;
    s.path = p;
    out.push_back(s);
  }
  return out;
}

void add_segmentation_options(CLI::App& app, exp::SegmentationSettings& settings) {
  auto& c = settings.segmenter_config;
  app.add_option("--segmenter", settings.segmenter, "segmenter: art (the paper's) or distance")
      ->capture_default_str();
  app.add_option("--seg-density", c.sampling_density,
                 "sigma: share of free cells sampled as dots, (0, 1]")
      ->capture_default_str();
  app.add_option("--seg-lower-vigilance", c.lower_vigilance, "lambda: lower ART vigilance, (0, 1)")
      ->capture_default_str();
  app.add_option("--seg-upper-vigilance", c.upper_vigilance, "gamma: upper ART vigilance, (0, 1)")
      ->capture_default_str();
  app.add_option("--seg-scale", c.vigilance_scale_cells,
                 "distance at which an ART match value reaches 0, cells")
      ->capture_default_str();
  app.add_option("--seg-seed", c.seed, "seed of the dot sampling")->capture_default_str();
  app.add_option("--seg-resplit", c.resplit_min_visible_fraction,
                 "split segments less visible than this from their centre, [0, 1]; 0 = off")
      ->capture_default_str();
  app.add_option("--graph-threshold", settings.graph.distance_threshold,
                 "edge sparsity threshold on the normalised centre distance, >= 0")
      ->capture_default_str();
}

void add_planner_options(CLI::App& app, plan::PlannerConfig& config) {
  app.add_option_function<std::string>(
         "--explored-rule",
         [&config](const std::string& text) { config.explored_rule = plan::parse_explored_rule(text); },
         "when a node counts as explored: centre (an agent entered its centre) or segment (its "
         "centre was entered or --explored-fraction of its cells were detected); default segment")
      ->type_name("RULE");
  app.add_option("--explored-fraction", config.explored_fraction,
                 "detected share of a segment that makes its node explored, (0, 1]")
      ->capture_default_str();
  app.add_option("--frontier-beta", config.frontier_beta,
                 "frontier: weight of the normalised path cost against the utility, >= 0")
      ->capture_default_str();
  app.add_option("--frontier-radius", config.frontier_discount_radius_cells,
                 "frontier: utility discount radius around chosen targets, cells")
      ->capture_default_str();
  app.add_flag_function(
      "--hungarian-idle-only",
      [&config](std::int64_t) { config.hungarian_reassign_all = false; },
      "hungarian: assign only idle agents at each event (default: re-solve for the whole team)");
  app.add_option("--mtsp-iterations", config.mtsp_iterations,
                 "mtsp: local-search move attempts per replanning")
      ->capture_default_str();
  app.add_option("--model", config.model_path, "learned planners: the model file")
      ->type_name("FILE");
  app.add_option_function<std::string>(
         "--graph-target",
         [&config](const std::string& text) {
           config.graph_target = plan::parse_graph_target(text);
         },
         "graph planners: what an assigned node means, centre (walk to its centre; default) or "
         "frontier (its nearest undetected cell, retargeted when seen)")
      ->type_name("TARGET");
  app.add_option_function<std::string>(
         "--graph-redecide",
         [&config](const std::string& text) {
           config.graph_redecide = plan::parse_graph_redecide(text);
         },
         "graph planners under --graph-target frontier: seen (decide again whenever a target "
         "cell is seen; default) or explored (keep the region until it counts explored)")
      ->type_name("RULE");
  app.add_option("--rollout-base", config.rollout_base, "rollout: the base planner")
      ->capture_default_str();
  app.add_option("--rollout-candidates", config.rollout_candidates,
                 "rollout: next-best nodes tried per deciding agent, >= 0")
      ->capture_default_str();
  app.add_flag("--rollout-stop", config.rollout_stop,
               "rollout: also try 'this agent stops here' for each deciding agent");
  app.add_option("--rollout-makespan-weight", config.rollout_makespan_weight,
                 "rollout: cost = mean distance per agent + weight x makespan, >= 0")
      ->capture_default_str();
}

std::pair<int, int> parse_agent_range(const std::string& text) {
  static const std::regex single(R"(\s*(\d{1,4})\s*)");
  static const std::regex range(R"(\s*(-?\d{1,4})\s*-\s*(-?\d{1,4})\s*)");
  std::smatch m;
  if (std::regex_match(text, m, single)) return {std::stoi(m[1]), std::stoi(m[1])};
  if (std::regex_match(text, m, range)) return {std::stoi(m[1]), std::stoi(m[2])};
  throw ConfigError("agents", "'" + text + "'", "expected N or MIN-MAX, e.g. 1-10");
}

std::string known_planners() {
  std::string out;
  for (const auto& name : exp::planner_registry().names()) out += (out.empty() ? "" : ", ") + name;
  return out;
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::string item;
  for (char c : text + ",") {
    if (c == ',') {
      if (!item.empty()) out.push_back(item);
      item.clear();
    } else if (c != ' ') {
      item += c;
    }
  }
  return out;
}

}  // namespace magex::cli
