// SPDX-License-Identifier: MIT
#include "magex/env/node_features.hpp"

#include <algorithm>
#include <cmath>

#include "magex/core/check.hpp"
#include "magex/core/error.hpp"

namespace magex::env {

std::string feature_set_name(FeatureSet set) {
  switch (set) {
    case FeatureSet::kPaper:
      return "paper";
    case FeatureSet::kPaperDistance:
      return "paper+distance";
    case FeatureSet::kExtended:
      return "extended";
    case FeatureSet::kPaperTerritory:
      return "paper+territory";
    case FeatureSet::kPaperTerritoryTeam:
      return "paper+territory+team";
    case FeatureSet::kPaperTerritoryFrontier:
      return "paper+territory+frontier";
    case FeatureSet::kPaperTerritoryScaled:
      return "paper+territory+scaled";
  }
  return "paper";
}

FeatureSet parse_feature_set(const std::string& name) {
  for (FeatureSet set : {FeatureSet::kPaper, FeatureSet::kPaperDistance, FeatureSet::kExtended,
                         FeatureSet::kPaperTerritory, FeatureSet::kPaperTerritoryTeam,
                         FeatureSet::kPaperTerritoryFrontier, FeatureSet::kPaperTerritoryScaled}) {
    if (feature_set_name(set) == name)
      return set;
  }
  throw ConfigError("feature_set", name, "must be one of: " + std::string(kFeatureSetNames));
}

bool has_territory_columns(FeatureSet set) {
  return set == FeatureSet::kPaperTerritory || set == FeatureSet::kPaperTerritoryTeam ||
         set == FeatureSet::kPaperTerritoryFrontier || set == FeatureSet::kPaperTerritoryScaled;
}

int distance_prior_column(FeatureSet set) {
  if (set == FeatureSet::kPaperTerritoryFrontier)
    return 6;
  return has_territory_columns(set) ? 4 : -1;
}

int feature_count(FeatureSet set) {
  switch (set) {
    case FeatureSet::kPaper:
      return 4;
    case FeatureSet::kPaperDistance:
      return 5;
    case FeatureSet::kExtended:
      return 7;
    case FeatureSet::kPaperTerritory:
      return 6;
    case FeatureSet::kPaperTerritoryTeam:
    case FeatureSet::kPaperTerritoryFrontier:
    case FeatureSet::kPaperTerritoryScaled:
      return 8;
  }
  return 4;
}

void fill_node_features(FeatureSet set, const NodeStateView& state, std::span<float> out) {
  const auto n = static_cast<int>(state.explored.size());
  const int width = feature_count(set);
  MAGEX_CHECK_EQ(out.size(), static_cast<std::size_t>(n) * static_cast<std::size_t>(width));
  std::fill(out.begin(), out.end(), 0.0f);
  const auto at = [&](int v, int column) -> float& {
    return out[static_cast<std::size_t>(v) * static_cast<std::size_t>(width) +
               static_cast<std::size_t>(column)];
  };
  const auto one_hot = [&](int v, int column) {
    for (int k = 0; k < 4; ++k)
      at(v, k) = 0.0f;
    at(v, column) = 1.0f;
  };
  for (int v = 0; v < n; ++v)
    at(v, state.explored[static_cast<std::size_t>(v)] != 0 ? 1 : 0) = 1.0f;
  for (int other : state.other_agent_nodes) {
    MAGEX_CHECK(other >= 0 && other < n);
    one_hot(other, 2);
  }
  if (state.own_node >= 0) {
    MAGEX_CHECK_LT(state.own_node, n);
    one_hot(state.own_node, 3);
  }
  if (set == FeatureSet::kPaper)
    return;
  if (has_territory_columns(set)) {
    MAGEX_CHECK_EQ(state.path_distance.size(), static_cast<std::size_t>(n));
    MAGEX_CHECK_EQ(state.other_distance.size(), static_cast<std::size_t>(n));
    MAGEX_CHECK(state.distance_unit > 0.0);
    const double scale = 1.0 / (kTerritoryUnits * state.distance_unit);
    const auto column = [&](double d) {
      MAGEX_CHECK(d >= 0.0);
      return static_cast<float>(std::isfinite(d) ? std::min(d * scale, kTerritoryCap)
                                                 : kTerritoryCap);
    };
    for (int v = 0; v < n; ++v) {
      at(v, 4) = column(state.path_distance[static_cast<std::size_t>(v)]);
      at(v, 5) = column(state.other_distance[static_cast<std::size_t>(v)]);
    }
    const auto team_column = [&] {
      MAGEX_CHECK(state.team_size >= 1);
      return static_cast<float>(
          std::min(static_cast<double>(state.team_size) / kTeamSizeScale, kTeamColumnCap));
    };
    if (set == FeatureSet::kPaperTerritoryScaled) {
      const float t = team_column();
      for (int v = 0; v < n; ++v) {
        at(v, 6) = t * at(v, 4);
        at(v, 7) = t * at(v, 5);
      }
    }
    if (set == FeatureSet::kPaperTerritoryTeam) {
      const auto unexplored = static_cast<int>(
          std::count(state.explored.begin(), state.explored.end(), std::uint8_t{0}));
      const float team = team_column();
      const float left = n > 0 ? static_cast<float>(unexplored) / static_cast<float>(n) : 0.0f;
      for (int v = 0; v < n; ++v) {
        at(v, 6) = team;
        at(v, 7) = left;
      }
    }
    if (set == FeatureSet::kPaperTerritoryFrontier) {
      MAGEX_CHECK_EQ(state.frontier_distance.size(), static_cast<std::size_t>(n));
      MAGEX_CHECK_EQ(state.other_frontier_distance.size(), static_cast<std::size_t>(n));
      for (int v = 0; v < n; ++v) {
        at(v, 6) = column(state.frontier_distance[static_cast<std::size_t>(v)]);
        at(v, 7) = column(state.other_frontier_distance[static_cast<std::size_t>(v)]);
      }
    }
    return;
  }

  MAGEX_CHECK_EQ(state.path_distance.size(), static_cast<std::size_t>(n));
  double max_distance = 0.0;
  for (double d : state.path_distance) {
    MAGEX_CHECK(d >= 0.0);
    if (std::isfinite(d))
      max_distance = std::max(max_distance, d);
  }
  for (int v = 0; v < n; ++v) {
    const double d = state.path_distance[static_cast<std::size_t>(v)];
    at(v, 4) = !std::isfinite(d)    ? 1.0f
               : max_distance > 0.0 ? static_cast<float>(d / max_distance)
                                    : 0.0f;
  }
  if (set == FeatureSet::kPaperDistance)
    return;

  MAGEX_CHECK_EQ(state.undetected_fraction.size(), static_cast<std::size_t>(n));
  MAGEX_CHECK_EQ(state.segment_cells.size(), static_cast<std::size_t>(n));
  double max_cells = 0.0;
  for (double c : state.segment_cells)
    max_cells = std::max(max_cells, c);
  for (int v = 0; v < n; ++v) {
    const auto k = static_cast<std::size_t>(v);
    const double u = state.undetected_fraction[k];
    MAGEX_CHECK(u >= 0.0 && u <= 1.0);
    at(v, 5) = static_cast<float>(u);
    at(v, 6) = max_cells > 0.0 ? static_cast<float>(state.segment_cells[k] / max_cells) : 0.0f;
  }
}

}  // namespace magex::env
