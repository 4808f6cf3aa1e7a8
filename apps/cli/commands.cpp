// SPDX-License-Identifier: MIT
#include "commands.hpp"

#include <algorithm>
#include <regex>

#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "magex/exp/manifest.hpp"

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

void add_map_options(CLI::App& app, exp::MapSource& source) {
  app.add_option_function<std::string>(
         "--map", [&source](const std::string& path) { source.path = path; },
         "map file: PNG, PGM or ROS map_server YAML (default: a generated office floor plan)")
      ->type_name("PATH");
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
