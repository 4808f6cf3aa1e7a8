// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace magex::env {

/// Which node features the network sees.
enum class FeatureSet {
  kPaper,          ///< "paper": one-hot {unexplored, explored, other agent, this agent} (4)
  kPaperDistance,  ///< "paper+distance": the one-hot plus the normalised path distance (5)
  kExtended,       ///< "extended": paper+distance plus undetected fraction and segment size (7)
  /// "paper+territory": the one-hot, this agent's grid path distance and the nearest other
  /// agent's, both in units of 10 mean region-graph edges, capped at 5 (6)
  kPaperTerritory,
  /// "paper+territory+team": paper+territory plus two columns the whole graph shares: the team
  /// size / kTeamSizeScale (capped at kTeamColumnCap) and the fraction of nodes still
  /// unexplored, so that one network can tell a crowded end game from an open start (8)
  kPaperTerritoryTeam,
  /// "paper+territory+frontier": paper+territory plus the grid path distance from this agent to
  /// the nearest undetected cell of each node's segment and the same from the nearest other
  /// agent, in the territory unit and cap: what a node costs until it is seen, rather than until
  /// its centre is reached (8)
  kPaperTerritoryFrontier,
  /// "paper+territory+scaled": paper+territory plus its two distance columns times the team
  /// column of paper+territory+team (team size / kTeamSizeScale, capped), so that a network's
  /// use of the distances, its own node's and, with K >= 2, its neighbours', can grow or shrink
  /// with the team instead of only shifting with it (8)
  kPaperTerritoryScaled,
};

/// The feature-set names, for error messages and option help.
inline constexpr const char* kFeatureSetNames =
    "paper, paper+distance, extended, paper+territory, paper+territory+team, "
    "paper+territory+frontier, paper+territory+scaled";

/// The name recorded in model files ("paper", "paper+distance", "extended", "paper+territory",
/// "paper+territory+team", "paper+territory+frontier", "paper+territory+scaled").
std::string feature_set_name(FeatureSet set);
/// Parses a name; throws ConfigError naming the key 'feature_set' and the known names.
FeatureSet parse_feature_set(const std::string& name);
/// Features per node: paper 4, paper+distance 5, extended 7, paper+territory 6, the three sets
/// built on it 8.
int feature_count(FeatureSet set);
/// Whether the set has the territory distance columns 4 and 5 (paper+territory and the three sets
/// built on it), which need the grid path distances and allow a distance prior.
bool has_territory_columns(FeatureSet set);
/// The column the distance prior weighs: 4 (this agent's distance to the centre) for
/// paper+territory, paper+territory+team and paper+territory+scaled, 6 (its distance to the nearest
/// undetected cell of the segment) for paper+territory+frontier, -1 for sets without a distance in
/// the territory unit.
int distance_prior_column(FeatureSet set);

/// What one agent knows about each node, as plain arrays (no simulator types).
struct NodeStateView {
  std::span<const std::uint8_t> explored;  ///< n flags, 1 = explored
  std::span<const int> other_agent_nodes;  ///< nodes occupied or targeted by other agents
  int own_node = -1;                       ///< node this agent occupies, or -1 for none
  /// Path distance from this agent to each node (any unit, >= 0; +inf = unreachable). Needed by
  /// paper+distance and extended.
  std::span<const double> path_distance;
  std::span<const double> undetected_fraction;  ///< per node in [0, 1]; needed by extended
  std::span<const double> segment_cells;        ///< segment size per node (> 0); by extended
  /// Path distance from the nearest other agent to each node (+inf = none or unreachable), in
  /// the unit of path_distance; needed by paper+territory.
  std::span<const double> other_distance;
  /// The map's distance unit (mean region-graph edge length, > 0); needed by paper+territory.
  double distance_unit = 0.0;
  /// The number of agents in the team (>= 1); needed by paper+territory+team and +scaled.
  int team_size = 0;
  /// Path distance from this agent to the nearest undetected cell of each node's segment, and
  /// the least of the same from the other agents (+inf = none), in the unit of path_distance;
  /// needed by paper+territory+frontier.
  std::span<const double> frontier_distance;
  std::span<const double> other_frontier_distance;
};

/// Distances in "paper+territory" are divided by this many distance units, then capped.
inline constexpr double kTerritoryUnits = 10.0;
/// The cap of a "paper+territory" distance column (also the value for +inf).
inline constexpr double kTerritoryCap = 5.0;
/// "paper+territory+team" column 6 is the team size divided by this...
inline constexpr double kTeamSizeScale = 10.0;
/// ...capped at this (teams above 20 agents look like 20).
inline constexpr double kTeamColumnCap = 2.0;

/// Fills `out`, n x feature_count(set) floats in row-major order (row v = node v, the layout of a
/// C-contiguous numpy array of that shape). Columns 0-3 are the paper's one-hot with the
/// priority this agent > another agent > explored > unexplored, so each row has exactly one 1.
/// Column 4: distance / max finite distance (0 when that max is 0, 1 when unreachable). Column 5:
/// undetected fraction. Column 6: segment size / largest segment size. paper+territory: column
/// 4 = min(path_distance / (kTerritoryUnits distance_unit), kTerritoryCap), column 5 the same of
/// other_distance. paper+territory+team: those six, then in every row column 6 =
/// min(team_size / kTeamSizeScale, kTeamColumnCap) and column 7 = unexplored nodes / n.
/// paper+territory+frontier: the six, then columns 6 and 7 = frontier_distance and
/// other_frontier_distance scaled and capped as columns 4 and 5. paper+territory+scaled: the six,
/// then column 6 = t x column 4 and column 7 = t x column 5, t = min(team_size / kTeamSizeScale,
/// kTeamColumnCap).
/// Preconditions (checked): array sizes n, node ids in range, out.size() == n x the count.
void fill_node_features(FeatureSet set, const NodeStateView& state, std::span<float> out);

}  // namespace magex::env
