// SPDX-License-Identifier: MIT
#include "magex/learn/node_features.hpp"

#include <algorithm>
#include <cmath>

#include "magex/core/check.hpp"
#include "magex/core/error.hpp"

namespace magex::learn {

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
    if (feature_set_name(set) == name) return set;
  }
  throw ConfigError("feature_set", name, "must be one of: " + std::string(kFeatureSetNames));
}

bool has_territory_columns(FeatureSet set) {
  return set == FeatureSet::kPaperTerritory || set == FeatureSet::kPaperTerritoryTeam ||
         set == FeatureSet::kPaperTerritoryFrontier || set == FeatureSet::kPaperTerritoryScaled;
}

int distance_prior_column(FeatureSet set) {
  if (set == FeatureSet::kPaperTerritoryFrontier) return 6;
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

void fill_node_features(FeatureSet set, const NodeStateView& state, FeatureMatrix& out) {
  const auto n = static_cast<int>(state.explored.size());
  out.setZero(n, feature_count(set));
  for (int v = 0; v < n; ++v) out(v, state.explored[v] != 0 ? 1 : 0) = 1.0f;
  for (int other : state.other_agent_nodes) {
    MAGEX_CHECK(other >= 0 && other < n);
    out.row(other).head(4).setZero();
    out(other, 2) = 1.0f;
  }
  if (state.own_node >= 0) {
    MAGEX_CHECK_LT(state.own_node, n);
    out.row(state.own_node).head(4).setZero();
    out(state.own_node, 3) = 1.0f;
  }
  if (set == FeatureSet::kPaper) return;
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
      out(v, 4) = column(state.path_distance[static_cast<std::size_t>(v)]);
      out(v, 5) = column(state.other_distance[static_cast<std::size_t>(v)]);
    }
    const auto team_column = [&] {
      MAGEX_CHECK(state.team_size >= 1);
      return static_cast<float>(
          std::min(static_cast<double>(state.team_size) / kTeamSizeScale, kTeamColumnCap));
    };
    if (set == FeatureSet::kPaperTerritoryScaled) {
      const float t = team_column();
      out.col(6) = t * out.col(4);
      out.col(7) = t * out.col(5);
    }
    if (set == FeatureSet::kPaperTerritoryTeam) {
      const auto unexplored = static_cast<int>(
          std::count(state.explored.begin(), state.explored.end(), std::uint8_t{0}));
      out.col(6).setConstant(team_column());
      out.col(7).setConstant(n > 0 ? static_cast<float>(unexplored) / static_cast<float>(n)
                                   : 0.0f);
    }
    if (set == FeatureSet::kPaperTerritoryFrontier) {
      MAGEX_CHECK_EQ(state.frontier_distance.size(), static_cast<std::size_t>(n));
      MAGEX_CHECK_EQ(state.other_frontier_distance.size(), static_cast<std::size_t>(n));
      for (int v = 0; v < n; ++v) {
        out(v, 6) = column(state.frontier_distance[static_cast<std::size_t>(v)]);
        out(v, 7) = column(state.other_frontier_distance[static_cast<std::size_t>(v)]);
      }
    }
    return;
  }

  MAGEX_CHECK_EQ(state.path_distance.size(), static_cast<std::size_t>(n));
  double max_distance = 0.0;
  for (double d : state.path_distance) {
    MAGEX_CHECK(d >= 0.0);
    if (std::isfinite(d)) max_distance = std::max(max_distance, d);
  }
  for (int v = 0; v < n; ++v) {
    const double d = state.path_distance[v];
    out(v, 4) = !std::isfinite(d) ? 1.0f
                : max_distance > 0.0 ? static_cast<float>(d / max_distance)
                                     : 0.0f;
  }
  if (set == FeatureSet::kPaperDistance) return;

  MAGEX_CHECK_EQ(state.undetected_fraction.size(), static_cast<std::size_t>(n));
  MAGEX_CHECK_EQ(state.segment_cells.size(), static_cast<std::size_t>(n));
  double max_cells = 0.0;
  for (double c : state.segment_cells) max_cells = std::max(max_cells, c);
  for (int v = 0; v < n; ++v) {
    const double u = state.undetected_fraction[v];
    MAGEX_CHECK(u >= 0.0 && u <= 1.0);
    out(v, 5) = static_cast<float>(u);
    out(v, 6) = max_cells > 0.0 ? static_cast<float>(state.segment_cells[v] / max_cells) : 0.0f;
  }
}

}  // namespace magex::learn
