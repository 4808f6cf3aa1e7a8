// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <variant>

#include "magex/learn/cheb_gcn.hpp"

namespace magex::learn {

/// Version of the model file format written by save_model.
inline constexpr int kModelFormatVersion = 1;

/// Writes a network as one self-describing JSON document (format "magex-chebgcn", version,
/// feature set name and count, K, layer widths, the target semantics when not centre
/// ("graph_target", "graph_redecide"), parameter count, then the parameters as numbers that read
/// back to the same floats), atomically: a crash leaves the old file or the new one.
/// Throws InputError when the file cannot be written.
void save_model(const std::filesystem::path& path, const ChebGcn& network);

/// The target semantics a network was trained under, as options: "--graph-target centre" or
/// "--graph-target frontier --graph-redecide seen".
std::string semantics_text(const ChebGcnConfig& config);

/// Reads a model file written by save_model. When `expected` is given, the file must have been
/// built for exactly that shape (feature set, feature count, K, layer widths) and trained under
/// its target semantics (a file without them was trained under centre). Throws one
/// InputError naming the path for a missing, unreadable, truncated, malformed or mismatched file,
/// e.g. "model.json: built for 6 input features (feature set 'paper+distance'), the options ask
/// for 4 (feature set 'paper')".
ChebGcn load_model(const std::filesystem::path& path,
                   const std::optional<ChebGcnConfig>& expected = std::nullopt);

/// Two networks for two regimes of crowding: `sparse` decides while the team has fewer than
/// `threshold` agents per region-graph node, `crowded` from there on. Both read the same state
/// (feature set and input prior) and act by the same decision rule; their K, widths and state
/// value may differ.
struct SwitchedModel {
  ChebGcn sparse;
  ChebGcn crowded;
  double threshold = 0.0;
};

/// Writes a switched model (format "magex-chebgcn-switch": "switch": "agents_per_node",
/// "threshold", and the two networks' documents as save_model writes them under "sparse" and
/// "crowded"), atomically. Throws InputError naming the path if check_switched_model fails.
void save_switched_model(const std::filesystem::path& path, const SwitchedModel& model);
/// A model file of either format, read once: one network (as load_model, `expected` included)
/// or a switched model (as load_switched_model; refused with one InputError when `expected` is
/// given, since a switched model has no one shape).
std::variant<ChebGcn, SwitchedModel> load_any_model(
    const std::filesystem::path& path, const std::optional<ChebGcnConfig>& expected = std::nullopt);
/// Reads a switched model; one InputError naming the path (and the half) for anything wrong.
SwitchedModel load_switched_model(const std::filesystem::path& path);
/// Throws InputError (naming `where`) unless the threshold is finite and > 0 and the networks
/// share feature set, decision rule and input prior.
void check_switched_model(const SwitchedModel& model, const std::string& where);

}  // namespace magex::learn
