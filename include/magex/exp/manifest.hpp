// SPDX-License-Identifier: MIT
#pragma once

#include <chrono>
#include <filesystem>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "magex/core/params.hpp"

namespace magex::exp {

/// The provenance of a run, written as manifest.json: what was run, with which settings and
/// seeds, by which build on which machine, and how long it took.
struct Manifest {
  std::string command;         ///< the subcommand, e.g. "run"
  std::string command_line;    ///< the full command line as typed
  nlohmann::json config;       ///< every setting, including defaults
  std::string started_utc;     ///< ISO 8601
  std::string finished_utc;    ///< ISO 8601, empty while running
  double wall_s = 0.0;
  nlohmann::json stages = nlohmann::json::object();  ///< per-stage wall times, s
  /// Warnings the run gave (also on stderr unless -q), kept so that a quiet run still shows
  /// them afterwards; written only when there is one.
  std::vector<std::string> warnings;
};

/// Build and machine facts: version, git commit, build type, compiler, host, library versions.
nlohmann::json build_info();
/// The current UTC time as ISO 8601 (seconds).
std::string utc_now_iso8601();
/// The current UTC time as a folder-name stamp, e.g. 20261213-051500.
std::string utc_now_stamp();
/// Writes DIR/manifest.json atomically.
void write_manifest(const std::filesystem::path& dir, const Manifest& manifest);

/// An option table's value as JSON: a number, a bool or a string.
nlohmann::json to_json(const params::Value& value);

/// Adds (key, value) settings from an option table (params::Table::values or identity) to the
/// object `out`. With `if_absent`, keys `out` already holds are left as they are.
void add_settings(nlohmann::json& out,
                  const std::vector<std::pair<std::string, params::Value>>& settings,
                  bool if_absent = false);

/// The command-line option that a manifest key records: the option of the simulator's and the
/// planners' tables whose record key it is, a few training keys named otherwise (lr_end ->
/// --lr-end, layer_widths -> --widths), else "--" + the key with '-' for '_'. Inside `section`
/// "segmentation" the key is one of exp::segmentation_params() ("seed" -> --seg-seed), inside
/// "maps" one of exp::map_params() ("path" -> --map); the map table's keys are known outside too.
std::string option_of_key(const std::string& key, std::string_view section = {});

/// The first setting that differs between two recorded configs, by its option.
struct SettingDifference {
  std::string option;                    ///< "--seg-density"
  std::optional<nlohmann::json> before;  ///< empty: not set before
  std::optional<nlohmann::json> now;     ///< empty: not set now
};

/// The first difference between `before` and `now` (keys of `now` in order, then those only in
/// `before`), skipping the keys in `ignored`. Objects (the "segmentation") and lists of objects
/// of one length (the "maps") are compared inside, so that the option named is the one that
/// changed (--seg-density, --downsample), not the section. nullopt when they are equal.
std::optional<SettingDifference> first_difference(
    const nlohmann::json& before, const nlohmann::json& now,
    std::initializer_list<std::string_view> ignored = {}, std::string_view section = {});

/// A resumed run must continue with the options it started with: throws InputError naming
/// `manifest_path`, the first option whose value differs between the manifest's "config" and
/// `now` (by option_of_key), and both values: "the run was started with --coverage 1, the
/// options give 0.95; resume with the options it started with". An option set on one side only
/// counts as a difference; the keys in `ignored` do not count. A key of `defaults` missing on one
/// side stands for that default value (settings recorded only when not the default). Nothing to
/// compare when the manifest does not exist.
void check_resumed_config(const std::filesystem::path& manifest_path, const nlohmann::json& now,
                          std::initializer_list<std::string_view> ignored,
                          const nlohmann::json& defaults = nlohmann::json::object());

}  // namespace magex::exp
