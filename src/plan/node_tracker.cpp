// SPDX-License-Identifier: MIT
#include "magex/plan/node_tracker.hpp"

#include <algorithm>
#include <memory>
#include <span>
#include <string>
#include <utility>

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
  centre_node_.reset();
  log_cursor_ = 0;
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
  auto centre_node = std::make_shared<std::vector<std::int32_t>>(map_->size(), -1);
  for (std::size_t k = 0; k < graph_->nodes.size(); ++k) {
    const Cell c = graph_->nodes[k].centre;
    if (map_->is_free(c) && world.is_reachable(map_->index(c))) {
      std::int32_t& slot = (*centre_node)[map_->index(c)];
      if (slot < 0)
        slot = static_cast<std::int32_t>(k);
    } else {
      unusable += (unusable.empty() ? "" : ", ") + std::to_string(k);
    }
  }
  centre_node_ = std::move(centre_node);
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
  const bool usable = map_->is_free(c) && (*centre_node_)[map_->index(c)] >= 0;
  bool done = !usable || (rule_ != ExploredRule::kCellsDetected && visited_[k] != 0);
  if (!done && rule_ != ExploredRule::kCentreVisited) {
    done = static_cast<double>(detected_[k]) >= fraction_ * static_cast<double>(total_[k]);
  }
  if (done) {
    explored_[k] = 1;
    --num_unexplored_;
  }
}

void NodeTracker::update(const sim::World& world) {
  MAGEX_CHECK(graph_ != nullptr);
  if (!initialised_)
    initialise(world);
  const std::vector<std::int32_t>& centre_node = *centre_node_;
  for (int a = 0; a < world.num_agents(); ++a) {
    const Cell p = world.agent(a).position;
    Cell& last = last_position_[static_cast<std::size_t>(a)];
    if (p == last)
      continue;
    last = p;
    const std::int32_t at = centre_node[map_->index(p)];
    if (at >= 0) {
      // Every node sharing this centre cell is visited (normally just one).
      for (int k = at; k < num_nodes(); ++k) {
        if (graph_->nodes[static_cast<std::size_t>(k)].centre == p) {
          visited_[static_cast<std::size_t>(k)] = 1;
          refresh(k);
        }
      }
    }
  }
  // Explored only accumulates, so the order in which detections are counted does not matter.
  const std::span<const std::uint32_t> log = world.detection_log();
  if (log_cursor_ > log.size()) {
    // Another World than the one counted so far (a planner not reset between episodes): count
    // its detections afresh.
    std::fill(detected_.begin(), detected_.end(), 0);
    log_cursor_ = 0;
  }
  for (; log_cursor_ < log.size(); ++log_cursor_)
    count_cell(log[log_cursor_]);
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
  if (!map_->in_bounds(c) || centre_node_ == nullptr)
    return -1;
  return (*centre_node_)[map_->index(c)];
}

}  // namespace magex::plan
