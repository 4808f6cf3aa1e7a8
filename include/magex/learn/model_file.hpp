// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <optional>

#include "magex/learn/cheb_gcn.hpp"

namespace magex::learn {

/// Version of the model file format written by save_model.
inline constexpr int kModelFormatVersion = 1;

/// Writes a network as one self-describing JSON document (format "magex-chebgcn", version,
/// feature set name and count, K, layer widths, parameter count, then the parameters as numbers
/// that read back to the same floats), atomically: a crash leaves the old file or the new one.
/// Throws InputError when the file cannot be written.
void save_model(const std::filesystem::path& path, const ChebGcn& network);

/// Reads a model file written by save_model. When `expected` is given, the file must have been
/// built for exactly that shape (feature set, feature count, K, layer widths). Throws one
/// InputError naming the path for a missing, unreadable, truncated, malformed or mismatched file,
/// e.g. "model.json: built for 6 input features (feature set 'paper+distance'), the options ask
/// for 4 (feature set 'paper')".
ChebGcn load_model(const std::filesystem::path& path,
                   const std::optional<ChebGcnConfig>& expected = std::nullopt);

}  // namespace magex::learn
