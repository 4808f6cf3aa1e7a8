// SPDX-License-Identifier: MIT
#include "commands.hpp"

#include <algorithm>
#include <memory>
#include <regex>

#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "magex/core/folder_lock.hpp"
#include "magex/exp/manifest.hpp"
#include "magex/exp/trial.hpp"
#include "params_cli.hpp"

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
    // Several files, each its own MapSource sharing the other rows (map_sources).
    app.add_option("--map", *many,
                   "map files: PNG, PGM or ROS map_server YAML (default: a generated office floor "
                   "plan)")
        ->type_name("PATH...");
    add_params(app, exp::map_params(), source,
               ParamFilter{.reader = "", .only = {}, .except = {"map"}});
    return;
  }
  // --map, --downsample, --crop, --free-threshold, --map-seed, --map-size (exp::map_params()).
  add_params(app, exp::map_params(), source);
  app.get_option("--map")->type_name("PATH");
}

void add_sim_options(CLI::App& app, sim::SimConfig& config) {
  add_params(app, sim::sim_params(), config);
}

std::filesystem::path prepare_out_dir(const std::string& out, const std::string& command,
                                      bool allow_existing) {
  namespace fs = std::filesystem;
  // Held until the process exits (static destruction, also after an error line).
  static std::vector<std::unique_ptr<FolderLock>> held;
  const fs::path dir = out.empty() ? fs::path("runs") / (command + "-" + exp::utc_now_stamp())
                                   : fs::path(out);
  std::error_code ec;
  const bool existed = fs::exists(dir, ec) && fs::is_directory(dir, ec);
  ensure_directory(dir);
  // The lock first, so that a folder another process is writing is refused with its pid.
  auto lock = std::make_unique<FolderLock>(dir);
  if (existed && !allow_existing) {
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      if (entry.path().filename() == FolderLock::kFileName)
        continue;
      throw InputError(dir.string(),
                       "output folder already holds files; give a new --out so that earlier "
                       "results are not overwritten");
    }
  }
  held.push_back(std::move(lock));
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
  // --segmenter, --seg-*, --graph-threshold (exp::segmentation_params()).
  add_params(app, exp::segmentation_params(), settings);
}

void add_planner_options(CLI::App& app, plan::PlannerConfig& config, const ParamFilter& filter) {
  add_params(app, plan::planner_params(), config, filter);
}

std::pair<int, int> parse_agent_range(const std::string& text) {
  static const std::regex single(R"(\s*(\d{1,4})\s*)");
  static const std::regex range(R"(\s*(-?\d{1,4})\s*-\s*(-?\d{1,4})\s*)");
  std::smatch m;
  if (std::regex_match(text, m, single)) return {std::stoi(m[1]), std::stoi(m[1])};
  if (std::regex_match(text, m, range)) return {std::stoi(m[1]), std::stoi(m[2])};
  throw ConfigError("agents", "'" + text + "'", "expected N or MIN-MAX, e.g. 1-10");
}

TeamSizes parse_team_sizes(const std::string& text) {
  if (text.find(',') == std::string::npos) {
    const auto [lo, hi] = parse_agent_range(text);
    return {lo, hi, {}};
  }
  std::vector<int> sizes;
  for (const std::string& item : split_list(text)) {
    const auto [lo, hi] = parse_agent_range(item);
    if (lo < 1 || hi < lo) {
      throw ConfigError(
          "agents", text,
          "each item must be N or MIN-MAX with 1 <= MIN <= MAX, found '" + item + "'");
    }
    for (int k = lo; k <= hi; ++k) {
      if (std::find(sizes.begin(), sizes.end(), k) != sizes.end()) {
        throw ConfigError("agents", text, "lists team size " + std::to_string(k) + " twice");
      }
      sizes.push_back(k);
    }
  }
  if (sizes.empty())
    throw ConfigError("agents", "'" + text + "'", "expected team sizes, e.g. 1-3,5,8");
  std::sort(sizes.begin(), sizes.end());
  TeamSizes out{sizes.front(), sizes.back(), {}};
  if (sizes.back() - sizes.front() + 1 != static_cast<int>(sizes.size()))
    out.list = sizes;
  return out;
}

std::filesystem::path default_split_file() {
  namespace fs = std::filesystem;
  std::vector<fs::path> candidates;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && !self.empty()) {
    candidates.push_back(self.parent_path().parent_path() / "share" / "magex" / "configs" /
                         "splits.json");
  }
#ifdef MAGEX_SOURCE_DIR
  candidates.push_back(fs::path(MAGEX_SOURCE_DIR) / "configs" / "splits.json");
#endif
  for (const auto& p : candidates) {
    if (fs::is_regular_file(p, ec))
      return p;
  }
  return {};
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

namespace magex::cli {

void add_planner_options(CLI::App& app, plan::PlannerConfig& config) {
  add_planner_options(app, config, ParamFilter{});
}

}  // namespace magex::cli
