// SPDX-License-Identifier: MIT
#pragma once

#include "magex/graph/graph.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/seg/region_graph.hpp"
#include "magex/seg/segmentation.hpp"

namespace magex::seg {

/// How the region graph's edges are chosen and weighted.
struct GraphConfig {
  /// Sparsity threshold on the normalised centre distance (d - d_min) / (d_max - d_min): pairs
  /// at or below it get an edge. The paper prints 0.15 in Section II-B (and 0.8 in Section IV);
  /// >= 0.
  double distance_threshold = 0.15;
  /// Least weight of an edge added only to keep the graph connected (its formula weight can be
  /// 0 for the farthest pair), [0, 1].
  double min_rejoin_weight = 0.01;
  /// Throws ConfigError naming the field.
  void validate() const;
};

/// Builds the region graph of a segmentation: nodes at the centres with their cell counts,
/// all-pairs path distances between centres on the grid (8-connected, octile costs, the motion
/// rule), edges for pairs whose normalised distance is within the threshold, weighted
/// W_ij = (d_max - d_ij) / (d_max - d_min) (the paper's formula read so that nearer means larger,
/// NOTES.md; 1 when all distances are equal). When the cut splits a free-space component, the
/// shortest pairs that rejoin it are added (Kruskal order, ties by node ids), so graph components
/// equal free-space components. Pairs in different components have distance +inf and no edge.
/// Precondition: `segmentation` came from `map`. O(segments x cells).
RegionGraph build_region_graph(const map::GridMap& map, const Segmentation& segmentation,
                               const GraphConfig& config = {});

/// The weighted graph of a region graph's nodes and edges, for the Laplacian.
graph::Graph to_graph(const RegionGraph& region_graph);

/// The segmentation a region graph was built from (labels and centres).
Segmentation to_segmentation(const RegionGraph& region_graph);

}  // namespace magex::seg
