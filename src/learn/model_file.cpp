// SPDX-License-Identifier: MIT
#include "magex/learn/model_file.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "magex/core/error.hpp"
#include "magex/core/files.hpp"

namespace magex::learn {
namespace {

constexpr const char* kFormatName = "magex-chebgcn";
constexpr const char* kSwitchFormatName = "magex-chebgcn-switch";

std::string widths_text(const std::vector<int>& widths) {
  std::ostringstream out;
  out << '[';
  for (std::size_t i = 0; i < widths.size(); ++i) out << (i == 0 ? "" : ", ") << widths[i];
  out << ']';
  return out.str();
}

/// An integer JSON value as T. nlohmann's get<int> converts a float such as 1e30 with a plain
/// cast (undefined behaviour) and wraps out-of-range integers, so both are refused here.
template <typename T>
T integer_value(const nlohmann::json& value, const std::string& path, const std::string& what) {
  static_assert(std::is_integral_v<T>);
  if (!value.is_number_integer()) {
    throw InputError(path, what + " has the wrong type: " + value.dump() + ", expected an integer");
  }
  const bool in_range =
      value.is_number_unsigned()
          ? value.get<std::uint64_t>() <= static_cast<std::uint64_t>(std::numeric_limits<T>::max())
          : std::in_range<T>(value.get<std::int64_t>());
  if (!in_range) {
    throw InputError(path, what + " is " + value.dump() + ", expected an integer in " +
                               std::to_string(std::numeric_limits<T>::min()) + ".." +
                               std::to_string(std::numeric_limits<T>::max()));
  }
  return value.is_number_unsigned() ? static_cast<T>(value.get<std::uint64_t>())
                                    : static_cast<T>(value.get<std::int64_t>());
}

template <typename T>
T field(const nlohmann::json& doc, const std::string& path, const char* key) {
  const auto it = doc.find(key);
  if (it == doc.end()) throw InputError(path, std::string("missing field '") + key + "'");
  const std::string what = std::string("field '") + key + "'";
  if constexpr (std::is_integral_v<T>) {
    return integer_value<T>(*it, path, what);
  } else if constexpr (std::is_same_v<T, std::vector<int>>) {
    if (!it->is_array()) {
      throw InputError(path, what + " has the wrong type: " + it->dump() + ", expected a list");
    }
    std::vector<int> out;
    for (std::size_t i = 0; i < it->size(); ++i) {
      const std::string element = std::string("field '") + key + "[" + std::to_string(i) + "]'";
      out.push_back(integer_value<int>((*it)[i], path, element));
    }
    return out;
  } else {
    try {
      return it->get<T>();
    } catch (const nlohmann::json::exception&) {
      throw InputError(path, what + " has the wrong type: " + it->dump());
    }
  }
}

// The document's "format" must be `name` and its "format_version" this build's.
void check_format(const nlohmann::json& doc, const std::string& where, const char* name) {
  const auto format = field<std::string>(doc, where, "format");
  if (format != name)
    throw InputError(where, "format '" + format + "', expected '" + name + "'");
  const int version = field<int>(doc, where, "format_version");
  if (version != kModelFormatVersion) {
    throw InputError(where, "format version " + std::to_string(version) + ", this build reads " +
                                std::to_string(kModelFormatVersion));
  }
}

nlohmann::json read_model_json(const std::filesystem::path& path) {
  const std::string where = path.string();
  const std::string text = read_file(path);
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for 1e999
    throw InputError(where, std::string("truncated or malformed model file (") + e.what() + ")");
  }
  if (!doc.is_object())
    throw InputError(where, "expected a JSON object, found " + std::string(doc.type_name()));
  return doc;
}

nlohmann::json network_json(const ChebGcn& network) {
  const ChebGcnConfig& config = network.config();
  nlohmann::json doc;
  doc["format"] = kFormatName;
  doc["format_version"] = kModelFormatVersion;
  doc["feature_set"] = config.feature_set;
  doc["input_features"] = config.input_features;
  doc["chebyshev_order"] = config.chebyshev_order;
  doc["layer_widths"] = config.layer_widths;
  if (!config.input_prior.empty()) doc["input_prior"] = config.input_prior;
  if (config.decision != kSequentialDecision)
    doc["decision"] = config.decision;
  if (config.state_value) doc["state_value"] = true;
  if (config.learned_prior)
    doc["learned_prior"] = true;
  // The target semantics only when not the paper's, so that centre-target files stay as they were.
  if (config.graph_target != "centre" || config.graph_redecide != "seen") {
    doc["graph_target"] = config.graph_target;
    doc["graph_redecide"] = config.graph_redecide;
  }
  if (!config.explored_rule.empty())
    doc["explored_rule"] = config.explored_rule;
  doc["parameter_count"] = network.parameter_count();
  nlohmann::json params = nlohmann::json::array();
  for (float p : network.parameters()) params.push_back(p);
  doc["parameters"] = std::move(params);
  return doc;
}

// One network's document (a model file's, or one half of a switched model's); `where` names it
// in errors.
ChebGcn network_from_json(const nlohmann::json& doc, const std::string& where,
                          const std::optional<ChebGcnConfig>& expected) {
  if (!doc.is_object()) throw InputError(where, "expected a JSON object, found " + std::string(doc.type_name()));
  const auto format = field<std::string>(doc, where, "format");
  if (format == kSwitchFormatName) {
    throw InputError(where, "a switched model (two networks, " + std::string(kSwitchFormatName) +
                                "), which the magdqn planner reads, expected one network ('" +
                                kFormatName + "'), e.g. one of its halves");
  }
  check_format(doc, where, kFormatName);
  ChebGcnConfig config;
  config.feature_set = field<std::string>(doc, where, "feature_set");
  config.input_features = field<int>(doc, where, "input_features");
  config.chebyshev_order = field<int>(doc, where, "chebyshev_order");
  config.layer_widths = field<std::vector<int>>(doc, where, "layer_widths");
  if (doc.contains("input_prior"))
    config.input_prior = field<std::vector<float>>(doc, where, "input_prior");
  if (doc.contains("decision"))
    config.decision = field<std::string>(doc, where, "decision");
  if (const auto it = doc.find("state_value"); it != doc.end()) {
    if (!it->is_boolean()) {
      throw InputError(where, "field 'state_value' has the wrong type: " + it->dump() +
                                  ", expected true or false");
    }
    config.state_value = it->get<bool>();
  }
  if (const auto it = doc.find("learned_prior"); it != doc.end()) {
    if (!it->is_boolean()) {
      throw InputError(where, "field 'learned_prior' has the wrong type: " + it->dump() +
                                  ", expected true or false");
    }
    config.learned_prior = it->get<bool>();
  }
  // Absent in files written before the semantics was recorded: those were trained under centre.
  if (doc.contains("graph_target"))
    config.graph_target = field<std::string>(doc, where, "graph_target");
  if (doc.contains("graph_redecide"))
    config.graph_redecide = field<std::string>(doc, where, "graph_redecide");
  if (doc.contains("explored_rule"))
    config.explored_rule = field<std::string>(doc, where, "explored_rule");
  try {
    config.validate();
  } catch (const ConfigError& e) {
    throw InputError(where, std::string("invalid network shape: ") + e.what());
  }
  if (expected) {
    if (config.input_features != expected->input_features ||
        config.feature_set != expected->feature_set) {
      throw InputError(where, "built for " + std::to_string(config.input_features) +
                                  " input features (feature set '" + config.feature_set +
                                  "'), the options ask for " +
                                  std::to_string(expected->input_features) + " (feature set '" +
                                  expected->feature_set + "')");
    }
    if (config.chebyshev_order != expected->chebyshev_order) {
      throw InputError(where, "built for Chebyshev order K = " +
                                  std::to_string(config.chebyshev_order) +
                                  ", the options ask for K = " +
                                  std::to_string(expected->chebyshev_order));
    }
    if (config.layer_widths != expected->layer_widths) {
      throw InputError(where, "built with layer widths " + widths_text(config.layer_widths) +
                                  ", the options ask for " + widths_text(expected->layer_widths));
    }
    if (config.input_prior != expected->input_prior) {
      const auto prior_text = [](const std::vector<float>& w) {
        return w.empty() ? std::string("none") : nlohmann::json(w).dump();
      };
      throw InputError(where, "built with input prior " + prior_text(config.input_prior) +
                                  ", the options ask for " + prior_text(expected->input_prior) +
                                  " (--distance-prior)");
    }
    if (config.state_value != expected->state_value) {
      const auto with = [](bool on) { return on ? std::string("with") : std::string("without"); };
      throw InputError(where, "built " + with(config.state_value) +
                                  " a state value, the options ask for a network " +
                                  with(expected->state_value) + " one (--state-value)");
    }
    if (config.learned_prior != expected->learned_prior) {
      const auto with = [](bool on) { return on ? std::string("with") : std::string("without"); };
      throw InputError(where, "built " + with(config.learned_prior) +
                                  " a learned prior, the options ask for a network " +
                                  with(expected->learned_prior) + " one (--learned-prior)");
    }
    if (config.decision != expected->decision) {
      throw InputError(where, "built for decision rule '" + config.decision +
                                  "', the options ask for '" + expected->decision +
                                  "' (--decision)");
    }
    if (config.graph_target != expected->graph_target ||
        config.graph_redecide != expected->graph_redecide ||
        config.explored_rule != expected->explored_rule) {
      throw InputError(where, "trained under " + semantics_text(config) + ", the options ask for " +
                                  semantics_text(*expected));
    }
  }
  const auto declared = field<std::size_t>(doc, where, "parameter_count");
  if (declared != config.parameter_count()) {
    throw InputError(where, "declares " + std::to_string(declared) + " parameters, the shape needs " +
                                std::to_string(config.parameter_count()));
  }
  const auto params = doc.find("parameters");
  if (params == doc.end() || !params->is_array()) {
    throw InputError(where, "missing parameter array 'parameters'");
  }
  if (params->size() != declared) {
    throw InputError(where, "holds " + std::to_string(params->size()) + " parameters, expected " +
                                std::to_string(declared));
  }
  ChebGcn network(config, 0);
  auto out = network.parameters();
  for (std::size_t i = 0; i < declared; ++i) {
    const nlohmann::json& value = (*params)[i];
    if (!value.is_number() || !std::isfinite(value.get<double>())) {
      throw InputError(where, "parameter " + std::to_string(i) + " is not a finite number: " +
                                  value.dump());
    }
    out[i] = value.get<float>();
  }
  return network;
}

// A switched model's document; `where` names it in errors.
SwitchedModel switched_from_json(const nlohmann::json& doc, const std::string& where) {
  check_format(doc, where, kSwitchFormatName);
  const auto rule = field<std::string>(doc, where, "switch");
  if (rule != "agents_per_node") {
    throw InputError(where, "switch '" + rule + "', expected 'agents_per_node'");
  }
  const auto threshold = field<double>(doc, where, "threshold");
  for (const char* half : {"sparse", "crowded"}) {
    if (!doc.contains(half))
      throw InputError(where, std::string("missing field '") + half + "'");
  }
  SwitchedModel model{network_from_json(doc.at("sparse"), where + " (\"sparse\")", std::nullopt),
                      network_from_json(doc.at("crowded"), where + " (\"crowded\")", std::nullopt),
                      threshold};
  check_switched_model(model, where);
  return model;
}

}  // namespace

std::string semantics_text(const ChebGcnConfig& config) {
  std::string text = "--graph-target " + config.graph_target;
  if (config.graph_target != "centre")
    text += " --graph-redecide " + config.graph_redecide;
  if (!config.explored_rule.empty())
    text += " --explored-rule " + config.explored_rule;
  return text;
}

void save_model(const std::filesystem::path& path, const ChebGcn& network) {
  write_file_atomic(path, network_json(network).dump() + "\n");
}

ChebGcn load_model(const std::filesystem::path& path,
                   const std::optional<ChebGcnConfig>& expected) {
  return network_from_json(read_model_json(path), path.string(), expected);
}

void save_switched_model(const std::filesystem::path& path, const SwitchedModel& model) {
  check_switched_model(model, path.string());
  nlohmann::json doc;
  doc["format"] = kSwitchFormatName;
  doc["format_version"] = kModelFormatVersion;
  doc["switch"] = "agents_per_node";
  doc["threshold"] = model.threshold;
  doc["sparse"] = network_json(model.sparse);
  doc["crowded"] = network_json(model.crowded);
  write_file_atomic(path, doc.dump() + "\n");
}

std::variant<ChebGcn, SwitchedModel> load_any_model(const std::filesystem::path& path,
                                                    const std::optional<ChebGcnConfig>& expected) {
  const std::string where = path.string();
  const nlohmann::json doc = read_model_json(path);
  const auto it = doc.find("format");
  if (it == doc.end() || !it->is_string() || it->get<std::string>() != kSwitchFormatName)
    return network_from_json(doc, where, expected);
  if (expected) {
    throw InputError(where,
                     "a switched model (two networks), expected one network of the "
                     "options' shape");
  }
  return switched_from_json(doc, where);
}

SwitchedModel load_switched_model(const std::filesystem::path& path) {
  return switched_from_json(read_model_json(path), path.string());
}

void check_switched_model(const SwitchedModel& model, const std::string& where) {
  if (!std::isfinite(model.threshold) || model.threshold <= 0.0) {
    throw InputError(where, "switch threshold " + std::to_string(model.threshold) +
                                ", expected a finite number of agents per node > 0");
  }
  const ChebGcnConfig& a = model.sparse.config();
  const ChebGcnConfig& b = model.crowded.config();
  const auto differ = [&](const std::string& what, const std::string& x, const std::string& y) {
    throw InputError(where, "the two networks differ in " + what + " ('" + x + "' and '" + y +
                                "'), expected the same: they read one state and act by one rule");
  };
  if (a.feature_set != b.feature_set)
    differ("feature set", a.feature_set, b.feature_set);
  if (a.decision != b.decision)
    differ("decision rule", a.decision, b.decision);
  if (a.input_prior != b.input_prior) {
    differ("input prior", nlohmann::json(a.input_prior).dump(),
           nlohmann::json(b.input_prior).dump());
  }
  if (a.graph_target != b.graph_target)
    differ("graph target", a.graph_target, b.graph_target);
  if (a.graph_redecide != b.graph_redecide)
    differ("graph redecide", a.graph_redecide, b.graph_redecide);
  if (a.explored_rule != b.explored_rule)
    differ("explored rule", a.explored_rule, b.explored_rule);
}

}  // namespace magex::learn
