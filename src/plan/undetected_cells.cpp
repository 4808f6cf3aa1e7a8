// SPDX-License-Identifier: MIT
#include "magex/plan/undetected_cells.hpp"

#include "magex/core/check.hpp"

namespace magex::plan {

void UndetectedCells::reset(const seg::RegionGraph& graph) {
  graph_ = &graph;
  initialised_ = false;
  cursor_ = 0;
  cells_.assign(graph.nodes.size(), {});
  slot_.clear();
}

void UndetectedCells::update(const sim::World& world) {
  MAGEX_CHECK(graph_ != nullptr);
  const std::span<const std::uint32_t> log = world.detection_log();
  if (!initialised_ || cursor_ > log.size()) {
    // First call, or another World than the one followed so far: list afresh.
    initialised_ = true;
    const std::size_t size = world.map().size();
    slot_.assign(size, -1);
    for (auto& c : cells_)
      c.clear();
    const int n = num_nodes();
    for (std::size_t i = 0; i < size; ++i) {
      const int s = graph_->labels[i];
      if (s < 0 || s >= n || !world.is_reachable(i) || world.is_detected(i))
        continue;
      std::vector<std::uint32_t>& list = cells_[static_cast<std::size_t>(s)];
      slot_[i] = static_cast<std::int32_t>(list.size());
      list.push_back(static_cast<std::uint32_t>(i));
    }
    cursor_ = log.size();
    return;
  }
  for (; cursor_ < log.size(); ++cursor_) {
    const std::uint32_t c = log[cursor_];
    const std::int32_t k = slot_[c];
    if (k < 0)
      continue;
    std::vector<std::uint32_t>& list = cells_[static_cast<std::size_t>(graph_->labels[c])];
    const std::uint32_t last = list.back();
    list[static_cast<std::size_t>(k)] = last;
    slot_[last] = k;
    list.pop_back();
    slot_[c] = -1;
  }
}

void UndetectedCells::nearest(const map::DistanceField& field, std::span<const int> nodes,
                              std::vector<Nearest>& out) const {
  out.resize(cells_.size());
  for (int node : nodes) {
    Nearest best;
    for (std::uint32_t c : cells_[static_cast<std::size_t>(node)]) {
      const double d = field.distance(static_cast<std::size_t>(c));
      // Exact step counts give bit-identical doubles for equal lengths, so ties are exact.
      if (d < best.distance || (d == best.distance && d < map::kUnreachable && c < best.cell)) {
        best.distance = d;
        best.cell = c;
      }
    }
    out[static_cast<std::size_t>(node)] = best;
  }
}

}  // namespace magex::plan
