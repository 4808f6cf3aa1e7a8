// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "magex/core/cell.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/seg/segmentation.hpp"
#include "grid_search.hpp"

namespace magex::seg::detail {

/// Free-cell mask of a map (1 free, 0 obstacle).
std::vector<std::uint8_t> free_mask(const map::GridMap& map);

/// Assigns every free cell to a seed label by path distance and finishes the segmentation.
/// `sources` carry labels 0..centroids.size()-1 (several cells may share a label). With a
/// `door_mask` (non-empty), segments first grow with door cells closed, then the cells left over
/// (doors, areas no seed reached) take the label of the nearest grown cell. Free components no
/// seed reaches get one segment each (centroid: their mean). Empty labels are dropped and the rest
/// renumbered in label order. Centres: each centroid (or, with centre_at_mean, the segment's
/// mean) snapped to the nearest cell of its own segment (ties: lowest row-major index).
Segmentation assign_segments(const map::GridMap& map, std::vector<Source> sources,
                             std::vector<Point> centroids, std::span<const std::uint8_t> door_mask,
                             bool centre_at_mean);

/// The cell of segment `id` nearest to `target` (ties: lowest index). Precondition: non-empty.
Cell snap_into_segment(const Segmentation& s, int id, Point target);

/// Number of cells of segment `id` visible from `from` within `range_cells` (FORMATS.md rule).
int visible_cells(const map::GridMap& map, const Segmentation& s, int id, Cell from,
                  int range_cells);

/// Splits segments while less than `min_fraction` of them is visible from their centre: the
/// farthest invisible cell (path distance within the segment) becomes a second seed, the
/// segment's cells go to the nearer seed, and both parts are re-centred at their means.
void resplit_by_visibility(const map::GridMap& map, Segmentation& s, double min_fraction,
                           int range_cells);

}  // namespace magex::seg::detail
