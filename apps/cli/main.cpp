// SPDX-License-Identifier: MIT
// The magex command-line program: parses, validates, calls the library, reports. Exit codes:
// 0 success, 1 unexpected failure, 2 usage or configuration error, 3 input error.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <optional>
#include <string>

#include "commands.hpp"
#include "magex/core/error.hpp"
#include "magex/core/log.hpp"
#include "magex/core/version.hpp"
#include "magex/dist/communicator.hpp"

namespace {
std::string g_command_line;

// An error while MPI ranks depend on each other ends them all, so that none is left waiting
// (docs/dist.md); otherwise the exit code as usual.
int failed(int code) {
  if (magex::dist::is_interdependent()) magex::dist::abort_all(code);
  return code;
}
}  // namespace

namespace magex::cli {
const std::string& command_line() { return g_command_line; }
}  // namespace magex::cli

int main(int argc, char** argv) {
  // MPI when started by mpirun (magex::dist); nothing at all otherwise.
  std::optional<magex::dist::Session> mpi;
  try {
    mpi.emplace(argc, argv);
  } catch (const magex::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  for (int i = 0; i < argc; ++i) {
    if (i > 0) g_command_line += ' ';
    g_command_line += argv[i];
  }
  CLI::App app{"magex: multi-agent collaborative exploration of indoor maps (MAG-DQN and "
               "baselines)"};
  app.set_version_flag("--version", magex::version());
  app.require_subcommand(1);
  app.fallthrough();  // -q and -v may follow the subcommand
  bool quiet = false;
  bool verbose = false;
  app.add_flag("-q,--quiet", quiet, "print errors only");
  app.add_flag("-v,--verbose", verbose, "print debug messages");
  app.parse_complete_callback([&] {
    if (quiet) magex::set_log_level(magex::LogLevel::kError);
    if (verbose) magex::set_log_level(magex::LogLevel::kDebug);
  });
  for (const auto& command : magex::cli::commands()) command.add(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "error: %s (see 'magex --help')\n", e.what());
    return failed(2);
  } catch (const magex::ConfigError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return failed(2);
  } catch (const magex::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return failed(3);
  } catch (const magex::PlanningError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return failed(3);
  } catch (const magex::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return failed(1);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: unexpected failure: %s\n", e.what());
    return failed(1);
  }
  return 0;
}
