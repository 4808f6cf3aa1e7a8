// SPDX-License-Identifier: MIT
#pragma once

#include <utility>
#include <vector>

#include "magex/seg/region_graph.hpp"
#include "magex/viz/colour.hpp"

namespace magex::viz {

/// Picks a palette index (into segment_colour) for every node of `graph` so that segments that
/// touch on the grid (8-neighbouring cells with different labels) or share a graph edge get
/// different colours whenever the palette allows: a greedy colouring in order of decreasing
/// degree (Welsh and Powell 1967) that takes, among the colours no neighbour has yet, the one
/// used least so far, so the palette is spread. Deterministic. With more than
/// kNumSegmentColours neighbours a node takes its neighbours' least used colour.
/// Precondition: labels has width*height entries, each -1 or a node id. O(cells + edges).
std::vector<int> assign_segment_colours(const seg::RegionGraph& graph);

/// The pairs {a, b} (a < b) of segments that touch on the grid, 8-connected, sorted.
std::vector<std::pair<int, int>> touching_segments(const seg::RegionGraph& graph);

}  // namespace magex::viz
