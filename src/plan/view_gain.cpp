// SPDX-License-Identifier: MIT
#include "magex/plan/view_gain.hpp"

#include "magex/core/check.hpp"

namespace magex::plan {

void ViewGain::reset(const seg::RegionGraph& graph) {
  graph_ = &graph;
  initialised_ = false;
  cursor_ = 0;
  gain_.clear();
  cells_.assign(graph.nodes.size(), {});
}

void ViewGain::update(const sim::World& world) {
  MAGEX_CHECK(graph_ != nullptr);
  const std::span<const std::uint32_t> log = world.detection_log();
  const sim::MapContext& context = world.context();
  if (!initialised_ || cursor_ > log.size()) {
    // First call, or another World than the one followed so far: count afresh.
    initialised_ = true;
    const std::size_t size = world.map().size();
    if (reverse_ == nullptr || reverse_->context != &context ||
        reverse_->offset.size() != size + 1) {
      auto r = std::make_shared<Reverse>();
      r->context = &context;
      r->offset.assign(size + 1, 0);
      for (std::size_t c = 0; c < size; ++c) {
        if (world.is_reachable(c))
          context.for_each_visible(c, [&](std::size_t u) { ++r->offset[u + 1]; });
      }
      for (std::size_t u = 0; u < size; ++u)
        r->offset[u + 1] += r->offset[u];
      r->seen_by.resize(r->offset[size]);
      std::vector<std::uint32_t> next(r->offset.begin(), r->offset.end() - 1);
      for (std::size_t c = 0; c < size; ++c) {
        if (world.is_reachable(c)) {
          context.for_each_visible(
              c, [&](std::size_t u) { r->seen_by[next[u]++] = static_cast<std::uint32_t>(c); });
        }
      }
      reverse_ = std::move(r);
    }
    gain_.assign(size, 0);
    for (auto& c : cells_)
      c.clear();
    const int n = static_cast<int>(cells_.size());
    for (std::size_t c = 0; c < size; ++c) {
      if (!world.is_reachable(c))
        continue;
      std::int32_t g = 0;
      context.for_each_visible(c, [&](std::size_t u) { g += world.is_detected(u) ? 0 : 1; });
      gain_[c] = g;
      const int s = graph_->labels[c];
      if (s >= 0 && s < n)
        cells_[static_cast<std::size_t>(s)].push_back(static_cast<std::uint32_t>(c));
    }
    cursor_ = log.size();
    return;
  }
  // Each cell enters the log once, when it is first detected: every cell that sees it loses one.
  const Reverse& r = *reverse_;
  for (; cursor_ < log.size(); ++cursor_) {
    const std::uint32_t u = log[cursor_];
    for (std::uint32_t k = r.offset[u]; k < r.offset[u + 1]; ++k)
      --gain_[r.seen_by[k]];
  }
}

void ViewGain::best(const map::DistanceField& field, std::span<const int> nodes,
                    std::vector<UndetectedCells::Nearest>& out) const {
  out.resize(cells_.size());
  for (int node : nodes) {
    UndetectedCells::Nearest best;
    std::int32_t best_gain = 0;
    for (std::uint32_t c : cells_[static_cast<std::size_t>(node)]) {
      const std::int32_t g = gain_[c];
      if (g <= 0)
        continue;
      const double d = field.distance(static_cast<std::size_t>(c));
      if (d >= map::kUnreachable)
        continue;
      // g / (1 + d) > best_gain / (1 + best.distance), cross-multiplied (no division).
      const double lhs = static_cast<double>(g) * (1.0 + best.distance);
      const double rhs = static_cast<double>(best_gain) * (1.0 + d);
      const bool better =
          best_gain == 0 || lhs > rhs ||
          (lhs == rhs && (d < best.distance || (d == best.distance && c < best.cell)));
      if (better) {
        best.distance = d;
        best.cell = c;
        best_gain = g;
      }
    }
    out[static_cast<std::size_t>(node)] = best;
  }
}

}  // namespace magex::plan
