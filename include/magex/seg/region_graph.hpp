// SPDX-License-Identifier: MIT
#pragma once

#include <map>
#include <string>
#include <vector>

#include "magex/core/cell.hpp"

namespace magex::seg {

/// A segment of the free space: a graph node.
struct RegionNode {
  int id = 0;       ///< segment id (index in RegionGraph::nodes)
  Cell centre;      ///< a free cell inside the segment
  int cells = 0;    ///< number of cells in the segment
};

/// An edge between two segment centres.
struct RegionEdge {
  int source = 0;
  int target = 0;
  double distance = 0.0;  ///< path distance between the centres on the grid, cells
  double weight = 0.0;    ///< in [0, 1]; nearer means larger
};

/// The region graph the graph planners and MAG-DQN act on: a label per map cell, a node per
/// segment, weighted sparse edges, and the path distance between every pair of centres.
/// Value type. Built by seg::build_region_graph (region_graph_builder.hpp).
struct RegionGraph {
  int width = 0;                  ///< map width, cells
  int height = 0;                 ///< map height, cells
  std::vector<int> labels;        ///< per row-major cell: segment id, or -1 (obstacle/unreachable)
  std::vector<RegionNode> nodes;
  std::vector<RegionEdge> edges;
  /// All-pairs path distance between centres, row-major num_nodes x num_nodes, cells.
  std::vector<double> centre_distance;
  /// Name of the segmenter that produced the labels ("art", "distance"), empty when unknown.
  std::string segmenter;
  /// Numeric parameters the graph was built with (written to graph.json "params").
  std::map<std::string, double> params;

  int num_nodes() const { return static_cast<int>(nodes.size()); }
  int label(Cell c) const {
    return labels[static_cast<std::size_t>(c.y) * static_cast<std::size_t>(width) +
                  static_cast<std::size_t>(c.x)];
  }
  double distance(int i, int j) const {
    return centre_distance[static_cast<std::size_t>(i) * nodes.size() + static_cast<std::size_t>(j)];
  }
};

}  // namespace magex::seg
