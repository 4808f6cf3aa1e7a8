// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <span>
#include <vector>

namespace magex::learn {

/// Where the product model, models/magdqn.json, may be, in the order they are tried: the
/// running program's install tree (<prefix>/share/magex/models beside <prefix>/bin/magex), the
/// folder of the program itself (models/ beside it), and the source tree magex was built from.
/// Never the current directory: the model a run uses must not depend on where it is started.
std::vector<std::filesystem::path> product_model_candidates();

/// The first of `candidates` that is a file. Throws ConfigError naming the model and every
/// place it looked when none is.
std::filesystem::path find_product_model(std::span<const std::filesystem::path> candidates);

/// The product model the magdqn planner loads when no --model is given:
/// find_product_model(product_model_candidates()).
std::filesystem::path product_model_path();

}  // namespace magex::learn
