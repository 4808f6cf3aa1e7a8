// SPDX-License-Identifier: MIT
#include "magex/learn/node_features.hpp"

#include <cmath>
#include <string>

#include "magex/core/error.hpp"

namespace magex::learn {

std::vector<float> distance_prior(FeatureSet set, double weight) {
  if (!(weight >= 0.0) || !std::isfinite(weight)) {
    throw ConfigError("distance_prior", std::to_string(weight), "must be a finite weight >= 0");
  }
  if (weight == 0.0) return {};
  const int column = distance_prior_column(set);
  if (column < 0) {
    throw ConfigError("distance_prior", std::to_string(weight),
                      "needs a paper+territory feature set, not " + feature_set_name(set));
  }
  std::vector<float> prior(static_cast<std::size_t>(feature_count(set)), 0.0f);
  prior[static_cast<std::size_t>(column)] = static_cast<float>(-weight * kTerritoryUnits);
  return prior;
}

}  // namespace magex::learn
