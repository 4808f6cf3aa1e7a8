// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "magex/map/distance_field.hpp"
#include "magex/seg/region_graph.hpp"
#include "magex/sim/world.hpp"

namespace magex::plan {

/// Per region-graph node, the reachable cells of its segment that are still undetected, kept
/// incrementally from the World's detection log (a detected cell leaves its node's list in O(1)),
/// so that the frontier target semantics (GraphTarget::kFrontier) costs a pass over the
/// undetected cells, not over the map. Copyable (a copy follows a copied World: rollouts). Not
/// thread-safe: one per trial.
class UndetectedCells {
 public:
  /// A node's nearest undetected cell as seen from some source cell.
  struct Nearest {
    double distance = map::kUnreachable;  ///< path distance; kUnreachable when none
    std::uint32_t cell = kNone;           ///< row-major index, kNone when none
  };
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;

  /// Starts an episode on `graph` (its labels give each cell's node).
  void reset(const seg::RegionGraph& graph);
  /// Takes in the cells detected since the last call (the first call lists every reachable,
  /// undetected cell of every node).
  void update(const sim::World& world);
  /// Undetected reachable cells of `node`, in no particular order.
  std::span<const std::uint32_t> cells(int node) const {
    return cells_[static_cast<std::size_t>(node)];
  }
  int count(int node) const {
    return static_cast<int>(cells_[static_cast<std::size_t>(node)].size());
  }
  int num_nodes() const { return static_cast<int>(cells_.size()); }
  /// For each node in `nodes`, its undetected cell nearest to the field's source by path distance,
  /// ties to the lowest row-major index (the simulator's fixed order); written to out[node]
  /// (out is resized to num_nodes(); other entries are left as they were or none).
  void nearest(const map::DistanceField& field, std::span<const int> nodes,
               std::vector<Nearest>& out) const;

 private:
  const seg::RegionGraph* graph_ = nullptr;
  bool initialised_ = false;
  std::size_t cursor_ = 0;                         // detection-log entries taken in
  std::vector<std::vector<std::uint32_t>> cells_;  // per node
  std::vector<std::int32_t> slot_;                 // per map cell: position in its list, or -1
};

}  // namespace magex::plan
