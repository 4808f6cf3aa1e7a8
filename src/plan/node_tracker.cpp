// SPDX-License-Identifier: MIT
#include "magex/plan/node_tracker.hpp"

#include <algorithm>
#include <string>

#include "magex/core/check.hpp"
#include "magex/core/error.hpp"
#include "magex/core/log.hpp"

namespace magex::plan {

void NodeTracker::reset(const map::GridMap& map, const seg::RegionGraph& graph, ExploredRule rule,
                        double explored_fraction) {
  if (graph.width != map.width() || graph.height != map.height() ||
      graph.labels.size() != map.size()) {
    throw PlanningError("region graph is " + std::to_string(graph.width) + " x " +
                        std::to_string(graph.height) + " cells, expected the map's " +
                        std::to_string(map.width()) + " x " + std::to_string(map.height()));
  }
  const std::size_t n = graph.nodes.size();
  if (graph.centre_distance.size() != n * n) {
    throw PlanningError("region graph has " + std::to_string(graph.centre_distance.size()) +
                        " centre distances, expected " + std::to_string(n * n));
  }
  map_ = &map;
  graph_ = &graph;
  rule_ = rule;
  fraction_ = explored_fraction;
  initialised_ = false;
  centre_node_.assign(map.size(), -1);
  counted_.assign(map.size(), 0);
  counted_total_ = 0;
  detected_.assign(n, 0);
  total_.assign(n, 0);
  visited_.assign(n, 0);
  explored_.assign(n, 0);
  num_unexplored_ = static_cast<int>(n);
  last_position_.clear();
}

void NodeTracker::initialise(const sim::World& world) {
  initialised_ = true;
  std::string unusable;
  for (std::size_t k = 0; k < graph_->nodes.size(); ++k) {
    const Cell c = graph_->nodes[k].centre;
    if (map_->is_free(c) && world.is_reachable(map_->index(c))) {
      std::int32_t& slot = centre_node_[map_->index(c)];
      if (slot < 0)
        slot = static_cast<std::int32_t>(k);
    } else {
      unusable += (unusable.empty() ? "" : ", ") + std::to_string(k);
    }
  }
  for (std::size_t i = 0; i < map_->size(); ++i) {
    const int s = graph_->labels[i];
    if (s >= 0 && s < static_cast<int>(total_.size()) && world.is_reachable(i)) {
      ++total_[static_cast<std::size_t>(s)];
    }
  }
  if (!unusable.empty()) {
    log_warning("region graph nodes " + unusable +
                " have a centre that is not a reachable free cell; they count as explored");
  }
  for (int k = 0; k < num_nodes(); ++k)
    refresh(k);
  last_position_.assign(static_cast<std::size_t>(world.num_agents()), Cell{-1, -1});
}

void NodeTracker::count_cell(std::size_t index) {
  counted_[index] = 1;
  ++counted_total_;
  const int s = graph_->labels[index];
  if (s >= 0 && s < num_nodes()) {
    ++detected_[static_cast<std::size_t>(s)];
    refresh(s);
  }
}

void NodeTracker::refresh(int node) {
  const auto k = static_cast<std::size_t>(node);
  if (explored_[k])
    return;  // explored never reverts: detection and visits only accumulate
  const Cell c = graph_->nodes[k].centre;
  const bool usable = map_->is_free(c) && centre_node_[map_->index(c)] >= 0;
  bool done = !usable || visited_[k] != 0;
  if (!done && rule_ == ExploredRule::kSegmentDetected) {
    done = static_cast<double>(detected_[k]) >= fraction_ * static_cast<double>(total_[k]);
  }
  if (done) {
    explored_[k] = 1;
    --num_unexplored_;
  }
}

void NodeTracker::recount(const sim::World& world) {
  for (std::size_t i = 0; i < map_->size(); ++i) {
    if (counted_[i] == 0 && world.is_detected(i))
      count_cell(i);
  }
}

void NodeTracker::update(const sim::World& world) {
  MAGEX_CHECK(graph_ != nullptr);
  if (!initialised_)
    initialise(world);
  const int r = world.lidar().range_cells();
  const int w = map_->width();
  const int h = map_->height();
  for (int a = 0; a < world.num_agents(); ++a) {
    const Cell p = world.agent(a).position;
    Cell& last = last_position_[static_cast<std::size_t>(a)];
    if (p == last)
      continue;
    last = p;
    const std::int32_t at = centre_node_[map_->index(p)];
    if (at >= 0) {
      // Every node sharing this centre cell is visited (normally just one).
      for (int k = at; k < num_nodes(); ++k) {
        if (graph_->nodes[static_cast<std::size_t>(k)].centre == p) {
          visited_[static_cast<std::size_t>(k)] = 1;
          refresh(k);
        }
      }
    }
    if (counted_total_ == world.detected_count())
      continue;
    const int x0 = std::max(0, p.x - r);
    const int x1 = std::min(w - 1, p.x + r);
    const int y0 = std::max(0, p.y - r);
    const int y1 = std::min(h - 1, p.y + r);
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const std::size_t i = map_->index(Cell{x, y});
        if (counted_[i] == 0 && world.is_detected(i))
          count_cell(i);
      }
    }
  }
  if (counted_total_ != world.detected_count())
    recount(world);
}

std::vector<int> NodeTracker::unexplored_nodes() const {
  std::vector<int> out;
  out.reserve(static_cast<std::size_t>(num_unexplored_));
  for (int k = 0; k < num_nodes(); ++k) {
    if (!is_explored(k))
      out.push_back(k);
  }
  return out;
}

int NodeTracker::node_at_centre(Cell c) const {
  if (!map_->in_bounds(c))
    return -1;
  return centre_node_[map_->index(c)];
}

}  // namespace magex::plan
