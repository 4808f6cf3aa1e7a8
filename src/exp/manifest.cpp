// SPDX-License-Identifier: MIT
#include "magex/exp/manifest.hpp"

#include <Eigen/Core>
#include <png.h>

#include <algorithm>
#include <ctime>
#include <vector>

#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "magex/core/version.hpp"

namespace magex::exp {
namespace {

std::string format_utc(const char* format) {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[64];
  std::strftime(buffer, sizeof(buffer), format, &tm);
  return buffer;
}

}  // namespace

nlohmann::json build_info() {
  nlohmann::json info;
  info["magex_version"] = version();
  info["git_commit"] = git_commit();
  info["build_type"] = build_type();
#if defined(__clang__)
  info["compiler"] = std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
  info["compiler"] = std::string("gcc ") + __VERSION__;
#endif
  info["host"] = host_description();
  info["libraries"] = {
      {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
                    "." + std::to_string(EIGEN_MINOR_VERSION)},
      {"libpng", PNG_LIBPNG_VER_STRING},
      {"nlohmann_json", std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                            std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                            std::to_string(NLOHMANN_JSON_VERSION_PATCH)},
  };
  return info;
}

std::string utc_now_iso8601() { return format_utc("%Y-%m-%dT%H:%M:%SZ"); }
std::string utc_now_stamp() { return format_utc("%Y%m%d-%H%M%S"); }

void write_manifest(const std::filesystem::path& dir, const Manifest& manifest) {
  nlohmann::json j;
  j["command"] = manifest.command;
  j["command_line"] = manifest.command_line;
  j["config"] = manifest.config;
  j["started_utc"] = manifest.started_utc;
  j["finished_utc"] = manifest.finished_utc;
  j["wall_s"] = manifest.wall_s;
  j["stages"] = manifest.stages;
  if (!manifest.warnings.empty())
    j["warnings"] = manifest.warnings;
  j["build"] = build_info();
  write_file_atomic(dir / "manifest.json", j.dump(2) + "\n");
}

void check_resumed_config(const std::filesystem::path& manifest_path, const nlohmann::json& now,
                          std::initializer_list<std::string_view> ignored) {
  if (!std::filesystem::exists(manifest_path))
    return;  // e.g. a checkpoint without a manifest: nothing to compare
  nlohmann::json before;
  try {
    before = nlohmann::json::parse(read_file(manifest_path)).at("config");
  } catch (const nlohmann::json::exception& e) {
    throw InputError(manifest_path.string(), std::string("not a readable manifest (") + e.what() +
                                                 "), expected the run's own with its \"config\"");
  }
  if (!before.is_object())
    throw InputError(manifest_path.string(), "\"config\" is not an object, expected the options");
  const auto shown = [](const nlohmann::json& j, const std::string& key) {
    return j.contains(key) ? j.at(key).dump() : std::string("(unset)");
  };
  std::vector<std::string> keys;
  for (const auto& [key, value] : now.items())
    keys.push_back(key);
  for (const auto& [key, value] : before.items()) {
    if (!now.contains(key))
      keys.push_back(key);
  }
  for (const std::string& key : keys) {
    if (std::find(ignored.begin(), ignored.end(), key) != ignored.end())
      continue;
    if (!before.contains(key) || !now.contains(key) || before.at(key) != now.at(key)) {
      throw InputError(manifest_path.string(),
                       "the run was started with " + key + " = " + shown(before, key) +
                           ", the options give " + shown(now, key) +
                           "; resume with the options it started with");
    }
  }
}

}  // namespace magex::exp
