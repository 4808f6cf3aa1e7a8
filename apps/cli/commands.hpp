// SPDX-License-Identifier: MIT
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "magex/exp/map_source.hpp"
#include "magex/sim/sim_config.hpp"

namespace magex::cli {

/// A subcommand: its name, a one-line description, and a function that adds it to the app.
/// Each cmd_<name>.cpp registers one with a static `CommandRegistrar`.
struct Command {
  std::string name;
  std::function<void(CLI::App& parent)> add;
};

/// All registered subcommands, sorted by name.
std::vector<Command>& commands();

struct CommandRegistrar {
  CommandRegistrar(std::string name, std::function<void(CLI::App&)> add);
};

/// The full command line as typed, for the manifest.
const std::string& command_line();

/// Adds --map, --downsample, --crop, --free-threshold, --map-seed and --map-size to a
/// subcommand, filling `source`.
void add_map_options(CLI::App& app, exp::MapSource& source);

/// Adds --sensor-range and --coverage to a subcommand, filling `config`.
void add_sim_options(CLI::App& app, sim::SimConfig& config);

/// The output folder: `out` when given, else runs/<command>-<utc time>. Refuses (InputError) an
/// existing folder that already holds files, so earlier results are never overwritten, unless
/// `allow_existing` (commands that resume).
std::filesystem::path prepare_out_dir(const std::string& out, const std::string& command,
                                      bool allow_existing = false);

}  // namespace magex::cli
