// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "magex/core/cell.hpp"
#include "magex/map/grid_map.hpp"

namespace magex::testing {

/// The shared dataset folder (../shared/maps relative to the source tree), or empty when absent.
std::optional<std::filesystem::path> shared_maps_dir();

/// A fresh empty folder under the system temp dir, unique per call.
std::filesystem::path make_temp_dir(const std::string& tag);

/// Runs a shell command; returns its exit status and captures stdout+stderr into `output`.
int run_command(const std::string& command, std::string* output = nullptr);

/// The magex command-line program built with the tests.
std::string cli_path();

/// What a run of the magex program gave: its exit code and its stdout and stderr together.
struct CliOutcome {
  int code = 0;
  std::string output;
};
/// Runs `magex ARGS` (arguments as one shell string).
CliOutcome run_cli(const std::string& args);

/// What a run of the magex program gave, with stdout and stderr apart. `code` is the exit code,
/// or -1 when the program did not exit normally (killed by a signal, e.g. a crash).
struct CliStreams {
  int code = 0;
  std::string out;
  std::string err;
};
/// Runs `magex ARGS` (arguments as one shell string) and captures stdout and stderr separately.
CliStreams run_cli_streams(const std::string& args);

/// Starts `magex ARGS` (arguments as one shell string) in the background with stdout and stderr
/// sent to /dev/null; returns its process id (the magex process itself, so a signal reaches it).
int spawn_cli(const std::string& args);

/// Waits for a process started by spawn_cli. Returns its exit code, or -(signal number) when a
/// signal ended it.
int wait_cli(int pid);

/// Sends SIGKILL to a process started by spawn_cli and reaps it. Returns true when the signal
/// ended it, false when it had already exited by itself.
bool kill_cli(int pid);

/// Whether a process started by spawn_cli is still running (not reaped, not a zombie).
bool is_running(int pid);

/// Path distances from `from` under the simulator's motion rule (8-connected, sqrt 2 diagonals
/// that need both side cells free), by a plain Dijkstra written for the tests, independent of
/// the library's search; +infinity where unreachable.
std::vector<double> distances_from(const map::GridMap& m, Cell from);

}  // namespace magex::testing

/// Skips the current test with a message when the shared maps are absent.
#define MAGEX_REQUIRE_SHARED_MAPS(var)                                              \
  const auto var##_opt = ::magex::testing::shared_maps_dir();                       \
  if (!var##_opt) GTEST_SKIP() << "shared maps folder not found (../shared/maps)"; \
  const std::filesystem::path var = *var##_opt
