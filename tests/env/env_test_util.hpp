// SPDX-License-Identifier: MIT
// Shared fixtures of the env tests: a hand-made corridor whose episodes can be worked out by hand.
#pragma once

#include <cstdlib>
#include <vector>

#include "magex/env/environment.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/seg/region_graph.hpp"

namespace magex::env::testutil {

/// A 13-cell corridor cut into four segments: A = x 0-2 (centre 1), B = 3-5 (4), C = 6-8 (7),
/// D = 9-12 (11). Edges A-B 3, B-C 3, C-D 4 cells: mean edge length 10/3, mean segment 13/4.
struct Corridor {
  map::GridMap map = map::GridMap::from_ascii(".............\n");
  seg::RegionGraph graph;
  Corridor() {
    graph.width = 13;
    graph.height = 1;
    graph.labels = {0, 0, 0, 1, 1, 1, 2, 2, 2, 3, 3, 3, 3};
    const int centres[] = {1, 4, 7, 11};
    const int cells[] = {3, 3, 3, 4};
    for (int v = 0; v < 4; ++v)
      graph.nodes.push_back({v, Cell{centres[v], 0}, cells[v]});
    graph.edges = {{0, 1, 3.0, 1.0}, {1, 2, 3.0, 1.0}, {2, 3, 4.0, 1.0}};
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j)
        graph.centre_distance.push_back(std::abs(centres[i] - centres[j]));
    }
  }
  EnvMap env_map() const { return {"corridor", &map, &graph}; }
};

}  // namespace magex::env::testutil
