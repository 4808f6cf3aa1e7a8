// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "magex/env/node_features.hpp"
#include "magex/plan/node_tracker.hpp"
#include "magex/seg/region_graph.hpp"
#include "magex/sim/world.hpp"

namespace magex::env {

/// The mean region-graph edge length (cells, at least 1): the distance unit of the rewards and of
/// the paper+territory features.
double mean_edge_length(const seg::RegionGraph& graph);

/// What one agent observes at a decision: per region-graph node, the FeatureSet's features
/// (fill_node_features) from the episode's state. The node one-hot comes from the tracker (explored
/// or not), the nodes the other agents stand in and head for, and this agent's node; path
/// distances are the region graph's centre-to-centre distances from this agent's node
/// (paper+distance, extended), or grid path distances from the cell an agent stands in, or
/// enters next when moving, to each node's centre, as the Hungarian baseline's costs
/// (paper+territory and the sets built on it, which also take the nearest other agent's).
/// paper+territory+frontier adds the grid path distance from each agent to each segment's
/// nearest undetected cell, computed once per decision event. A value type; one per episode.
class ObservationBuilder {
 public:
  explicit ObservationBuilder(FeatureSet set) : set_(set) {}
  FeatureSet feature_set() const { return set_; }
  /// Features per node.
  int width() const { return feature_count(set_); }
  /// Starts an episode on `graph`: its distance unit (mean_edge_length), no cached distances.
  void reset(const seg::RegionGraph& graph);
  /// Fills `out` (tracker.num_nodes() x width() floats, row-major) with `agent`'s observation.
  /// `targets`: per agent, the node it heads for as others see it, or -1; `pending`: nodes
  /// counting as targeted by another agent besides those (choices earlier in this event). Call
  /// with the tracker up to date.
  void build(const sim::World& world, const plan::NodeTracker& tracker,
             std::span<const int> targets, int agent, std::span<const int> pending,
             std::span<float> out);

 private:
  void update_frontier_distances(const sim::World& world, const plan::NodeTracker& tracker);
  void update_centre_distances(const sim::World& world, const plan::NodeTracker& tracker);

  FeatureSet set_;
  double distance_unit_ = 1.0;
  // Reused buffers.
  std::vector<std::uint8_t> explored_;
  std::vector<int> others_;
  std::vector<double> distance_;
  std::vector<double> other_distance_;
  std::vector<double> undetected_;
  std::vector<double> segment_cells_;
  // paper+territory+frontier: per agent, the distance to each node's nearest undetected cell,
  // computed once per decision event (world time, detected count).
  std::optional<std::pair<double, std::size_t>> frontier_stamp_;
  std::vector<std::vector<double>> agent_frontier_;
  std::vector<double> other_frontier_;
  // paper+territory and the sets built on it: agent j's path distance to node v's centre at
  // [j * nodes + v] (infinity when unreachable), for the planning cells centre_from_ on
  // centre_graph_.
  const seg::RegionGraph* centre_graph_ = nullptr;
  int centre_nodes_ = 0;
  std::vector<Cell> centre_from_;
  std::vector<double> centre_distance_;
};

}  // namespace magex::env
