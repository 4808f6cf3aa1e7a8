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
  centre_graph_ = nullptr;
  centre_from_.clear();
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
    update_centre_distances(world, t);
    const auto row = [&](int j) {
      return centre_distance_.begin() +
             static_cast<std::ptrdiff_t>(j) * static_cast<std::ptrdiff_t>(n);
    };
    std::copy(row(agent), row(agent) + n, distance_.begin());
    other_distance_.assign(static_cast<std::size_t>(n), kInf);
    for (int j = 0; j < world.num_agents(); ++j) {
      if (j == agent)
        continue;
      const auto theirs = row(j);
      for (int v = 0; v < n; ++v) {
        const auto k = static_cast<std::size_t>(v);
        other_distance_[k] = std::min(other_distance_[k], theirs[v]);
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

void ObservationBuilder::update_centre_distances(const sim::World& world,
                                                 const plan::NodeTracker& tracker) {
  // A pure function of the agents' planning cells and the node centres: computed once for every
  // agent's observation of a decision event (each node's field looked up once, not once per
  // observing agent), recomputed whenever a planning cell differs.
  const int n = tracker.num_nodes();
  const int agents = world.num_agents();
  bool same = centre_graph_ == &tracker.graph() && centre_nodes_ == n &&
              static_cast<int>(centre_from_.size()) == agents;
  for (int j = 0; j < agents && same; ++j)
    same = centre_from_[static_cast<std::size_t>(j)] == world.agent(j).planning_cell();
  if (same)
    return;
  centre_graph_ = &tracker.graph();
  centre_nodes_ = n;
  centre_from_.resize(static_cast<std::size_t>(agents));
  for (int j = 0; j < agents; ++j)
    centre_from_[static_cast<std::size_t>(j)] = world.agent(j).planning_cell();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  centre_distance_.assign(static_cast<std::size_t>(agents) * static_cast<std::size_t>(n), kInf);
  for (int v = 0; v < n; ++v) {
    const map::DistanceField& field = world.distances().field(tracker.centre(v));
    for (int j = 0; j < agents; ++j) {
      const Cell from = centre_from_[static_cast<std::size_t>(j)];
      if (field.reachable(from))
        centre_distance_[static_cast<std::size_t>(j) * static_cast<std::size_t>(n) +
                         static_cast<std::size_t>(v)] = field.distance(from);
    }
  }
}

void ObservationBuilder::update_frontier_distances(const sim::World& world,
                                                   const plan::NodeTracker& tracker) {
  // One field per agent and decision event, shared by every agent's state: the world's cached
  // field from the agent's planning cell, the one frontier targets (GraphTarget::kFrontier)
  // plan and walk on, so under that semantics the features cost no search of their own.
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
    const map::DistanceField& field = world.distances().field(world.agent(j).planning_cell());
    for (std::size_t i = 0; i < g.labels.size(); ++i) {
      const int v = g.labels[i];
      if (v >= 0 && !world.is_detected(i))
        nearest[static_cast<std::size_t>(v)] =
            std::min(nearest[static_cast<std::size_t>(v)], field.distance(i));
    }
  }
}

}  // namespace magex::env
