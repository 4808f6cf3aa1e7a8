// SPDX-License-Identifier: MIT
#pragma once

#include <chrono>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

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

/// A resumed run must continue with the options it started with: throws InputError naming
/// `manifest_path`, the first option whose value differs between the manifest's "config" and
/// `now`, and both values. An option set on one side only counts as a difference; the keys in
/// `ignored` do not count. Nothing to compare when the manifest does not exist.
void check_resumed_config(const std::filesystem::path& manifest_path, const nlohmann::json& now,
                          std::initializer_list<std::string_view> ignored);

}  // namespace magex::exp
