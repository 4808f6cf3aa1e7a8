// SPDX-License-Identifier: MIT
#include "magex/env/observation_builder.hpp"

#include <algorithm>
#include <limits>

#include "magex/map/distance_field.hpp"

namespace magex::env {

double mean_edge_length(const seg::RegionGraph& graph) {
  double sum = 0.0;
  for (const seg::RegionEdge& e : graph.edges)
    sum += e.distance;
  const double mean = graph.edges.empty() ? 1.0 : sum / static_cast<double>(graph.edges.size());
  return std::max(mean, 1.0);
}

void ObservationBuilder::reset(const seg::RegionGraph& graph) {
  distance_unit_ = mean_edge_length(graph);
  frontier_stamp_.reset();
}

void ObservationBuilder::build(const sim::World& world, const plan::NodeTracker& t,
                               std::span<const int> targets, int agent,
                               std::span<const int> pending, std::span<float> out) {
  const seg::RegionGraph& g = t.graph();
  const int n = t.num_nodes();
  explored_.assign(static_cast<std::size_t>(n), 0);
  undetected_.assign(static_cast<std::size_t>(n), 0.0);
  segment_cells_.assign(static_cast<std::size_t>(n), 1.0);
  for (int v = 0; v < n; ++v) {
    const auto k = static_cast<std::size_t>(v);
    explored_[k] = t.is_explored(v) ? 1 : 0;
    const int total = t.segment_cells(v);
    segment_cells_[k] = std::max(total, 1);
    undetected_[k] =
        total > 0 ? 1.0 - static_cast<double>(t.detected_cells(v)) / static_cast<double>(total)
                  : 0.0;
  }
  others_.clear();
  for (int j = 0; j < world.num_agents(); ++j) {
    if (j == agent)
      continue;
    const int here = g.label(world.agent(j).position);
    if (here >= 0)
      others_.push_back(here);
    const int target = targets[static_cast<std::size_t>(j)];
    if (target >= 0)
      others_.push_back(target);
  }
  others_.insert(others_.end(), pending.begin(), pending.end());
  const int own = g.label(world.agent(agent).position);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  distance_.assign(static_cast<std::size_t>(n), kInf);
  if (has_territory_columns(set_)) {
    // Grid path distances, as Hungarian's costs: from the cell an agent stands in, or enters
    // next when moving, to each node's centre (fields from the centres stay in the cache).
    const auto from = [&](int j) { return world.agent(j).planning_cell(); };
    other_distance_.assign(static_cast<std::size_t>(n), kInf);
    for (int v = 0; v < n; ++v) {
      const map::DistanceField& field = world.distances().field(t.centre(v));
      const auto k = static_cast<std::size_t>(v);
      if (field.reachable(from(agent)))
        distance_[k] = field.distance(from(agent));
      for (int j = 0; j < world.num_agents(); ++j) {
        if (j == agent)
          continue;
        if (field.reachable(from(j)))
          other_distance_[k] = std::min(other_distance_[k], field.distance(from(j)));
      }
    }
  } else if (own >= 0) {
    for (int v = 0; v < n; ++v)
      distance_[static_cast<std::size_t>(v)] = g.distance(own, v);
  }
  if (set_ == FeatureSet::kPaperTerritoryFrontier) {
    update_frontier_distances(world, t);
    other_frontier_.assign(static_cast<std::size_t>(n), kInf);
    for (int j = 0; j < world.num_agents(); ++j) {
      if (j == agent)
        continue;
      const std::vector<double>& theirs = agent_frontier_[static_cast<std::size_t>(j)];
      for (std::size_t k = 0; k < other_frontier_.size(); ++k)
        other_frontier_[k] = std::min(other_frontier_[k], theirs[k]);
    }
  }
  NodeStateView view;
  view.explored = explored_;
  view.other_agent_nodes = others_;
  view.own_node = own;
  view.path_distance = distance_;
  view.undetected_fraction = undetected_;
  view.segment_cells = segment_cells_;
  view.other_distance = other_distance_;
  view.distance_unit = distance_unit_;
  view.team_size = world.num_agents();
  if (set_ == FeatureSet::kPaperTerritoryFrontier)
    view.frontier_distance = agent_frontier_[static_cast<std::size_t>(agent)];
  view.other_frontier_distance = other_frontier_;
  fill_node_features(set_, view, out);
}

void ObservationBuilder::update_frontier_distances(const sim::World& world,
                                                   const plan::NodeTracker& tracker) {
  // One field per agent and decision event, shared by every agent's state (the agents' cells
  // would only churn the world's cache of centre fields).
  if (frontier_stamp_ && frontier_stamp_->first == world.time() &&
      frontier_stamp_->second == world.detected_count())
    return;
  frontier_stamp_.emplace(world.time(), world.detected_count());
  const seg::RegionGraph& g = tracker.graph();
  const int n = tracker.num_nodes();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  agent_frontier_.resize(static_cast<std::size_t>(world.num_agents()));
  for (int j = 0; j < world.num_agents(); ++j) {
    std::vector<double>& nearest = agent_frontier_[static_cast<std::size_t>(j)];
    nearest.assign(static_cast<std::size_t>(n), kInf);
    const map::DistanceField field(world.map(), world.agent(j).planning_cell());
    for (std::size_t i = 0; i < g.labels.size(); ++i) {
      const int v = g.labels[i];
      if (v >= 0 && !world.is_detected(i))
        nearest[static_cast<std::size_t>(v)] =
            std::min(nearest[static_cast<std::size_t>(v)], field.distance(i));
    }
  }
}

}  // namespace magex::env
