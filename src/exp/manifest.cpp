// SPDX-License-Identifier: MIT
#include "magex/exp/manifest.hpp"

#include <png.h>

#include <Eigen/Core>
#include <algorithm>
#include <ctime>
#include <vector>

#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "magex/core/version.hpp"
#include "magex/exp/map_source.hpp"
#include "magex/exp/segmentation_settings.hpp"
#include "magex/plan/planner.hpp"
#include "magex/sim/sim_config.hpp"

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

nlohmann::json to_json(const params::Value& value) {
  if (const auto* i = std::get_if<std::int64_t>(&value))
    return *i;
  if (const auto* d = std::get_if<double>(&value))
    return *d;
  if (const auto* b = std::get_if<bool>(&value))
    return *b;
  if (const auto* list = std::get_if<params::Integers>(&value))
    return *list;
  if (std::holds_alternative<std::monostate>(value))
    return nullptr;
  return std::get<std::string>(value);
}

void add_settings(nlohmann::json& out,
                  const std::vector<std::pair<std::string, params::Value>>& settings,
                  bool if_absent) {
  for (const auto& [key, value] : settings) {
    if (if_absent && out.contains(key))
      continue;
    out[key] = to_json(value);
  }
}

std::string option_of_key(const std::string& key, std::string_view section) {
  if (section == "segmentation") {
    for (const auto& p : segmentation_params().params()) {
      if (p.spec.record_key() == key)
        return "--" + p.spec.option;
    }
  }
  if (section == "maps" && key == "path")
    return "--map";
  for (const auto& p : map_params().params()) {
    if (p.spec.record_key() == key && p.spec.cli)
      return "--" + p.spec.option;
  }
  for (const auto& p : sim::sim_params().params()) {
    if (p.spec.record_key() == key && p.spec.cli)
      return "--" + p.spec.option;
  }
  for (const auto& p : plan::planner_params().params()) {
    if (p.spec.record_key() == key && p.spec.cli)
      return "--" + p.spec.option;
  }
  // Training identity keys (exp::training_identity) that are not their option's name.
  static const std::pair<const char*, const char*> kTrainingKeys[] = {
      {"input_prior", "--distance-prior"},
      {"layer_widths", "--widths"},
      {"discount_mode", "--discount"},
      {"target_sync_updates", "--target-sync"},
      {"mask", "--no-mask"},
      {"distance_prior", "--distance-prior"},
  };
  for (const auto& [k, option] : kTrainingKeys) {
    if (key == k)
      return option;
  }
  std::string option = "--" + key;
  for (char& c : option)
    c = c == '_' ? '-' : c;
  return option;
}

std::optional<SettingDifference> first_difference(const nlohmann::json& before,
                                                  const nlohmann::json& now,
                                                  std::initializer_list<std::string_view> ignored,
                                                  std::string_view section) {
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
    const bool was = before.contains(key);
    const bool is = now.contains(key);
    if (was && is && before.at(key) == now.at(key))
      continue;
    if (was && is) {
      const nlohmann::json& b = before.at(key);
      const nlohmann::json& n = now.at(key);
      // Compared inside: the segmentation's settings, each map's.
      if (b.is_object() && n.is_object()) {
        if (auto inner = first_difference(b, n, {}, key))
          return inner;
      }
      if (b.is_array() && n.is_array() && b.size() == n.size()) {
        bool objects = true;
        for (std::size_t i = 0; i < b.size(); ++i)
          objects = objects && b[i].is_object() && n[i].is_object();
        if (objects) {
          for (std::size_t i = 0; i < b.size(); ++i) {
            if (auto inner = first_difference(b[i], n[i], {}, key))
              return inner;
          }
        }
      }
    }
    SettingDifference d;
    d.option = option_of_key(key, section);
    if (was)
      d.before = before.at(key);
    if (is)
      d.now = now.at(key);
    return d;
  }
  return std::nullopt;
}

void check_resumed_config(const std::filesystem::path& manifest_path,
                          const nlohmann::json& now_given,
                          std::initializer_list<std::string_view> ignored,
                          const nlohmann::json& defaults) {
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
  nlohmann::json now = now_given;
  for (const auto& [key, value] : defaults.items()) {
    if (!before.contains(key))
      before[key] = value;
    if (!now.contains(key))
      now[key] = value;
  }
  if (const auto d = first_difference(before, now, ignored)) {
    const auto shown = [](const std::optional<nlohmann::json>& v) {
      return v ? v->dump() : std::string("(unset)");
    };
    throw InputError(manifest_path.string(), "the run was started with " + d->option + " " +
                                                 shown(d->before) + ", the options give " +
                                                 shown(d->now) +
                                                 "; resume with the options it started with");
  }
}

}  // namespace magex::exp
