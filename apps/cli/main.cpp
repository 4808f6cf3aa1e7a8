// SPDX-License-Identifier: MIT
// The magex command-line program: parses, validates, calls the library, reports. Exit codes:
// 0 success, 1 unexpected failure, 2 usage or configuration error, 3 input error.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <optional>
#include <string>
#include <utility>

#include "commands.hpp"
#include "magex/core/error.hpp"
#include "magex/core/log.hpp"
#include "magex/core/version.hpp"
#include "magex/dist/communicator.hpp"
#include "params_cli.hpp"

namespace {
std::string g_command_line;

// An error while MPI ranks depend on each other ends them all, so that none is left waiting
// (docs/distributed.md); otherwise the exit code as usual.
int failed(int code) {
  if (magex::dist::is_interdependent()) magex::dist::abort_all(code);
  return code;
}

// Configuration fields whose option is not the field with '-' for '_'.
constexpr std::pair<const char*, const char*> kOptionOfField[] = {
    {"learning_rate", "--lr"},
    {"learning_rate_end", "--lr-end"},
    {"batch_size", "--batch"},
    {"layer_widths", "--widths"},
    {"feature_set", "--features"},
    {"discount", "--gamma"},
    {"replay_capacity", "--replay"},
    {"target_sync_updates", "--target-sync"},
    {"sensor_range_cells", "--sensor-range"},
    {"coverage_target", "--coverage"},
    {"sampling_density", "--seg-density"},
    {"lower_vigilance", "--seg-lower-vigilance"},
    {"upper_vigilance", "--seg-upper-vigilance"},
    {"vigilance_scale_cells", "--seg-scale"},
    {"distance_threshold", "--graph-threshold"},
    {"width_cells", "--map-size"},
    {"height_cells", "--map-size"},
    {"num_agents", "--agents"},
};

// The message of a ConfigError raised while parsing: the option of the running subcommand that
// set the field when there is one (`option '--lr-end' = 0: ...`), the field's name otherwise
// (fields that no option sets, such as a model file's).
std::string config_message(const CLI::App& app, const magex::ConfigError& e) {
  if (e.key().empty()) return e.what();
  std::string option = "--" + e.key();
  for (char& c : option) c = c == '_' ? '-' : c;
  for (const auto& [field, name] : kOptionOfField) {
    if (e.key() == field) option = name;
  }
  for (const CLI::App* sub : app.get_subcommands()) {
    // Options from an option table (params_cli.hpp) know their field.
    const std::string tabled = magex::cli::option_of_field(*sub, e.key());
    if (!tabled.empty())
      return "option '" + tabled + "' = " + e.value() + ": " + e.expectation();
  }
  for (const CLI::App* sub : app.get_subcommands()) {
    // A field checked one item at a time may come from a list option (mode from --modes).
    for (const std::string& name : {option, option + "s"}) {
      if (sub->get_option_no_throw(name) != nullptr) {
        return "option '" + name + "' = " + e.value() + ": " + e.expectation();
      }
    }
  }
  return e.what();
}
}  // namespace

namespace magex::cli {
const std::string& command_line() { return g_command_line; }
}  // namespace magex::cli

int main(int argc, char** argv) {
  // MPI when started by mpirun (magex::dist); nothing at all otherwise.
  std::optional<magex::dist::MpiRuntime> mpi;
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
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    sub->footer(
        "Each option's unit, range and default come from its component's option table; "
        "a resumed run refuses any changed option (docs/cli.md).");
  }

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
    std::fprintf(stderr, "error: %s\n", config_message(app, e).c_str());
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
