// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "magex/map/distance_field.hpp"
#include "magex/plan/undetected_cells.hpp"
#include "magex/seg/region_graph.hpp"
#include "magex/sim/world.hpp"

namespace magex::plan {

/// Per reachable cell, its view gain: how many still undetected cells the lidar would see from
/// it (sim::MapContext::for_each_visible, the cell's own component), kept incrementally from the
/// World's detection log through the reverse visible sets (for each cell, the cells that see it),
/// so that a detected cell costs one pass over the cells that see it. Serves the view target
/// semantics (GraphTarget::kView): a region's target is the cell of it with the most view gain
/// per unit of path distance, the information-gain-per-cost rule of frontier exploration
/// (Gonzalez-Banos and Latombe 2002; Burgard et al. 2005 trade utility against cost likewise).
/// Copyable (a copy follows a copied World: rollouts); the reverse sets are shared read-only
/// between copies. Not thread-safe: one per trial.
class ViewGain {
 public:
  /// Starts an episode on `graph` (its labels give each cell's node).
  void reset(const seg::RegionGraph& graph);
  /// Takes in the cells detected since the last call (the first call counts every reachable
  /// cell's undetected visible cells).
  void update(const sim::World& world);
  /// The view gain of a map cell (row-major index); 0 for cells that are not reachable.
  int gain(std::size_t index) const { return gain_[index]; }
  /// For each node in `nodes`, its reachable cell c with gain(c) > 0 that maximises
  /// gain(c) / (1 + d(c)), d the path distance from the field's source (ties to the smaller d,
  /// then the lowest row-major index); written to out[node] as {d, c} (out is resized to the
  /// number of nodes; other entries are left as they were or none). A node with an undetected
  /// reachable cell always has one (an undetected cell sees itself).
  void best(const map::DistanceField& field, std::span<const int> nodes,
            std::vector<UndetectedCells::Nearest>& out) const;

 private:
  // The reverse visible sets of one map, in compressed rows: the cells that see cell u are
  // seen_by[offset[u] .. offset[u + 1]).
  struct Reverse {
    const void* context = nullptr;  // the MapContext they were built from
    std::vector<std::uint32_t> offset;
    std::vector<std::uint32_t> seen_by;
  };
  const seg::RegionGraph* graph_ = nullptr;
  bool initialised_ = false;
  std::size_t cursor_ = 0;                         // detection-log entries taken in
  std::shared_ptr<const Reverse> reverse_;         // kept across episodes on the same map
  std::vector<std::int32_t> gain_;                 // per map cell
  std::vector<std::vector<std::uint32_t>> cells_;  // per node: its reachable cells
};

}  // namespace magex::plan
