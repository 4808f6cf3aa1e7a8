// SPDX-License-Identifier: MIT
#pragma once

namespace magex::learn {

/// Adds the learned planners ("magdqn") to plan::PlannerRegistry. Without a model path in its
/// config, "magdqn" loads the product model (product_model_path()). Idempotent and thread-safe
/// (the registry locks); call once before creating planners by name.
void register_planners();

}  // namespace magex::learn
