// SPDX-License-Identifier: MIT
#pragma once

#include <vector>

#include "magex/env/node_features.hpp"

namespace magex::learn {

// The environment's node feature sets (env/node_features.hpp), under the names the learning code
// and its options use.
using env::distance_prior_column;
using env::feature_count;
using env::feature_set_name;
using env::FeatureSet;
using env::has_territory_columns;
using env::kFeatureSetNames;
using env::kTeamColumnCap;
using env::kTeamSizeScale;
using env::kTerritoryCap;
using env::kTerritoryUnits;
using env::parse_feature_set;

/// The ChebGcnConfig::input_prior that adds -weight x (path distance in mean edge lengths, on
/// distance_prior_column) to every Q(s, v): weight 1 is the distance reward of walking to v.
/// Empty for weight 0. Throws ConfigError (key 'distance_prior') for a negative weight or a set
/// without that column.
std::vector<float> distance_prior(FeatureSet set, double weight);

}  // namespace magex::learn
