// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "magex/core/cell.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/plan/planner.hpp"
#include "magex/seg/region_graph.hpp"
#include "magex/sim/world.hpp"

namespace magex::plan {

/// Tracks which region-graph nodes count as explored under the shared ExploredRule, for every
/// graph planner (and MAG-DQN). A node is explored when an agent has entered its centre, or, under
/// kSegmentDetected, when at least `explored_fraction` of its segment's reachable cells have been
/// detected; under kCellsDetected only the latter counts (entering the centre does not). A node
/// whose centre is not a reachable free cell cannot be targeted and counts as explored from the
/// start (a warning names it).
///
/// Detected counts per segment are kept incrementally from the World's detection log: update()
/// reads only the cells detected since its last call. Centre visits are taken from the agents'
/// cells at each update(), so update() must see every entered cell for them to be exact: call it
/// after every agent step and before every decision, as the graph planners do. Copyable (a copy
/// follows a copied World: rollouts). Not thread-safe: one per trial.
class NodeTracker {
 public:
  NodeTracker() = default;
  /// Starts an episode. Throws PlanningError when the graph's size differs from the map's.
  void reset(const map::GridMap& map, const seg::RegionGraph& graph, ExploredRule rule,
             double explored_fraction);
  /// Takes in the agents' new cells and the cells detected since the last call.
  void update(const sim::World& world);

  int num_nodes() const { return static_cast<int>(explored_.size()); }
  bool is_explored(int node) const { return explored_[static_cast<std::size_t>(node)] != 0; }
  bool all_explored() const { return num_unexplored_ == 0; }
  int num_unexplored() const { return num_unexplored_; }
  /// Unexplored node ids, ascending.
  std::vector<int> unexplored_nodes() const;
  /// The node whose centre is cell c, or -1 (the lowest id if several share a centre).
  int node_at_centre(Cell c) const;
  bool is_centre_visited(int node) const { return visited_[static_cast<std::size_t>(node)] != 0; }
  /// Detected reachable cells of the node's segment.
  int detected_cells(int node) const { return detected_[static_cast<std::size_t>(node)]; }
  /// Reachable cells of the node's segment (known after the first update()).
  int segment_cells(int node) const { return total_[static_cast<std::size_t>(node)]; }
  Cell centre(int node) const { return graph_->nodes[static_cast<std::size_t>(node)].centre; }
  const seg::RegionGraph& graph() const { return *graph_; }

 private:
  void initialise(const sim::World& world);
  void count_cell(std::size_t index);
  void refresh(int node);

  const map::GridMap* map_ = nullptr;
  const seg::RegionGraph* graph_ = nullptr;
  ExploredRule rule_ = ExploredRule::kSegmentDetected;
  double fraction_ = 1.0;
  bool initialised_ = false;
  // per cell: node with that centre, or -1; fixed once initialised, so copies share it
  std::shared_ptr<const std::vector<std::int32_t>> centre_node_;
  std::size_t log_cursor_ = 0;  // detection-log entries counted so far
  std::vector<int> detected_;
  std::vector<int> total_;
  std::vector<std::uint8_t> visited_;
  std::vector<std::uint8_t> explored_;
  int num_unexplored_ = 0;
  std::vector<Cell> last_position_;  // per agent, at the last update
};

}  // namespace magex::plan
