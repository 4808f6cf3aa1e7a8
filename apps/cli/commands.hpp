// SPDX-License-Identifier: MIT
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "magex/exp/map_source.hpp"
#include "magex/exp/segmentation_settings.hpp"
#include "magex/exp/trial.hpp"
#include "magex/learn/trainer.hpp"
#include "magex/plan/planner.hpp"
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
/// subcommand, filling `source`. With `many`, --map takes several paths into it instead.
void add_map_options(CLI::App& app, exp::MapSource& source,
                     std::vector<std::filesystem::path>* many = nullptr);

/// The map sources of a command that takes several --map paths: one per path sharing the other
/// map options, or the generated default when none is given.
std::vector<exp::MapSource> map_sources(const exp::MapSource& shared,
                                        const std::vector<std::filesystem::path>& paths);

/// Adds the segmentation and graph options (--segmenter, --seg-*, --graph-threshold).
void add_segmentation_options(CLI::App& app, exp::SegmentationSettings& settings);

struct ParamFilter;

/// Adds the rows of plan::planner_params() that `filter` accepts (default: all of them):
/// --explored-rule, --explored-fraction, --frontier-*, --hungarian-idle-only, --mtsp-*, --model.
void add_planner_options(CLI::App& app, plan::PlannerConfig& config, const ParamFilter& filter);
/// Every planner option.
void add_planner_options(CLI::App& app, plan::PlannerConfig& config);

/// Adds the options of one MAG-DQN training, shared by `train` and `learning-curves`: the rows
/// of exp::training_params() but --episodes and --min-agents-per-node (the network: --features,
/// --distance-prior, --widths, --chebyshev-order, --decision, --train-decision; the reward and
/// discount; the DQN: --lr, --lr-end, --batch, --target-sync, --replay, --loss, --double-dqn,
/// --no-mask, --n-step, --updates-per-transition; exploration, --max-decisions and --seed),
/// filling `config`.
void add_learning_options(CLI::App& app, learn::TrainConfig& config);

/// Parses a team-size range "N" or "MIN-MAX"; throws ConfigError otherwise.
std::pair<int, int> parse_agent_range(const std::string& text);

/// Team sizes as typed: "N", "MIN-MAX" or a comma-separated list of them ("1-3,5,8").
struct TeamSizes {
  int min = 1;
  int max = 1;
  std::vector<int> list;  ///< the sizes, ascending, when they are not the whole range min..max
};

/// Parses team sizes. A single item is returned as parse_agent_range gives it (unchecked, for
/// the config's own message); a list must hold sizes >= 1 once each (ConfigError otherwise).
TeamSizes parse_team_sizes(const std::string& text);

/// The registered planner names, comma-separated, for help texts.
std::string known_planners();

/// Splits a comma-separated list, dropping empty items.
std::vector<std::string> split_list(const std::string& text);

/// Adds the command-line rows of sim::sim_params() (--sensor-range, --coverage), filling
/// `config`.
void add_sim_options(CLI::App& app, sim::SimConfig& config);

/// The options `trace` and `view` share: the map, simulation, segmentation and planner options,
/// the planners, the team and its start (drawn by --seed and --trial as in eval, or --start).
struct TraceOptions {
  exp::MapSource source;
  sim::SimConfig sim;
  exp::SegmentationSettings segmentation;
  plan::PlannerConfig planner;
  std::string planners = "graph-frontier,hungarian,mtsp";
  int agents = 4;
  int trial = 0;
  std::uint64_t seed = 0;
  std::vector<int> start;  ///< X Y, or empty
  std::string out;
};

/// Adds TraceOptions' options to a subcommand (--out's help names runs/<command>-<utc>).
void add_trace_options(CLI::App& app, TraceOptions& options, const std::string& command);

/// The episodes of a trace run.
struct TraceRun {
  exp::PreparedMap prepared;
  std::filesystem::path dir;
  Cell start;
  std::vector<std::string> planners;
  std::vector<sim::EpisodeResult> episodes;  ///< in planner order
};

/// Checks the options (then calls `check_more` with the planner names, for the caller's own
/// options), prepares the map, makes the output folder and runs every planner from one start
/// through exp::render_trace_figure: writes traces.png, trials.csv, trace_<planner>.csv and
/// map.pgm there and prints one line per planner. Refuses (ConfigError) an option given on
/// `app`'s command line that the run would not read: a planner option none of the planners reads,
/// --map-seed or --map-size with --map.
TraceRun run_traces(const TraceOptions& options, const std::string& command, const CLI::App& app,
                    const std::function<void(const std::vector<std::string>&)>& check_more = {});

/// The map split file (docs/protocol.md): share/magex/configs/splits.json beside the binary's
/// installation, else configs/splits.json of the source tree; empty when neither exists.
std::filesystem::path default_split_file();

/// The output folder: `out` when given, else runs/<command>-<utc time>. Refuses (InputError) an
/// existing folder that already holds files, so earlier results are never overwritten, unless
/// `allow_existing` (commands that resume). Takes the folder's FolderLock for the rest of the
/// process: a folder another magex process is writing is refused with that process's id.
std::filesystem::path prepare_out_dir(const std::string& out, const std::string& command,
                                      bool allow_existing = false);

}  // namespace magex::cli
