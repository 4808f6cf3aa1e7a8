// SPDX-License-Identifier: MIT
#include "params_cli.hpp"

#include <algorithm>
#include <map>
#include <mutex>

namespace magex::cli {
namespace {

std::map<const CLI::App*, std::map<std::string, std::string>>& fields_of_app() {
  static std::map<const CLI::App*, std::map<std::string, std::string>> fields;
  return fields;
}

}  // namespace

void note_option_of_field(const CLI::App& app, const std::string& field,
                          const std::string& option) {
  fields_of_app()[&app][field] = option;
}

std::string option_of_field(const CLI::App& app, const std::string& field) {
  const auto& fields = fields_of_app();
  const auto it = fields.find(&app);
  if (it == fields.end())
    return "";
  const auto f = it->second.find(field);
  return f == it->second.end() ? "" : f->second;
}

std::string param_help(const params::Spec& spec, params::Kind kind) {
  std::string help = spec.help;
  std::string tail;
  if (kind == params::Kind::kInteger || kind == params::Kind::kReal)
    tail = spec.range.describe();
  if (kind == params::Kind::kIntegers && !spec.range.describe().empty())
    tail = "each " + spec.range.describe();
  if (kind == params::Kind::kWord) {
    for (const auto& w : spec.words)
      tail += (tail.empty() ? "one of " : ", ") + w;
  }
  if (!spec.unit.empty())
    tail = spec.unit + (tail.empty() ? "" : ", " + tail);
  if (!tail.empty())
    help += "; " + tail;
  return help;
}

bool ParamFilter::accepts(const params::Spec& spec) const {
  if (!reader.empty() && !spec.read_by(reader))
    return false;
  if (!only.empty() && std::find(only.begin(), only.end(), spec.option) == only.end())
    return false;
  if (std::find(except.begin(), except.end(), spec.option) != except.end())
    return false;
  return true;
}

}  // namespace magex::cli
