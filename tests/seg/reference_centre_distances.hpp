// SPDX-License-Identifier: MIT
// The centre-to-centre search as the region graph builder implemented it before it moved to the
// map's motion grid and two FIFO queues: compact neighbour lists and a four-bucket ring, kept
// verbatim so that tests can check the builder's distances bit for bit against it.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "magex/map/grid_map.hpp"
#include "magex/seg/segmentation.hpp"

namespace magex::seg::reference {

inline constexpr double kSqrt2 = 1.4142135623730951;

// The free cells of a map as a compact graph: neighbour lists with the motion rule applied once,
// so the many centre-to-centre searches touch only free cells and never test bounds. Slots 0-3
// are straight steps, 4-7 diagonal; -1 marks no neighbour.
struct CompactGrid {
  std::vector<std::int32_t> id;          // per map cell: compact id or -1
  std::vector<std::int32_t> neighbours;  // 8 per compact cell

  explicit CompactGrid(const map::GridMap& map) : id(map.size(), -1) {
    std::int32_t next = 0;
    for (std::size_t i = 0; i < map.size(); ++i) {
      if (map.is_free(i))
        id[i] = next++;
    }
    neighbours.assign(static_cast<std::size_t>(next) * 8, -1);
    const int w = map.width();
    const int h = map.height();
    for (std::size_t i = 0; i < map.size(); ++i) {
      if (id[i] < 0)
        continue;
      const Cell c = map.cell(i);
      auto at = [&](int dx, int dy) -> std::int32_t {
        const Cell n{c.x + dx, c.y + dy};
        if (n.x < 0 || n.y < 0 || n.x >= w || n.y >= h)
          return -1;
        return id[map.index(n)];
      };
      std::int32_t* out = &neighbours[static_cast<std::size_t>(id[i]) * 8];
      out[0] = at(-1, 0);
      out[1] = at(1, 0);
      out[2] = at(0, -1);
      out[3] = at(0, 1);
      out[4] = out[0] >= 0 && out[2] >= 0 ? at(-1, -1) : -1;
      out[5] = out[1] >= 0 && out[2] >= 0 ? at(1, -1) : -1;
      out[6] = out[0] >= 0 && out[3] >= 0 ? at(-1, 1) : -1;
      out[7] = out[1] >= 0 && out[3] >= 0 ? at(1, 1) : -1;
    }
  }
  std::size_t size() const { return neighbours.size() / 8; }
};

// Single-source search on a CompactGrid with width-1 buckets (exact, as detail::GridSearch),
// stopping once every cell flagged in `is_target` is settled (`targets` of them).
class CompactSearch {
 public:
  explicit CompactSearch(const CompactGrid& grid)
      : grid_(grid), distance_(grid.size()), settled_(grid.size(), 0), buckets_(4) {}

  const std::vector<double>& run(std::int32_t source, const std::vector<std::uint8_t>& is_target,
                                 int targets) {
    std::fill(distance_.begin(), distance_.end(), std::numeric_limits<double>::infinity());
    ++epoch_;
    for (auto& b : buckets_)
      b.clear();
    distance_[static_cast<std::size_t>(source)] = 0.0;
    buckets_[0].push_back(source);
    std::size_t pending = 1;
    int remaining = targets;
    for (std::size_t k = 0; pending > 0 && remaining > 0; ++k) {
      std::vector<std::int32_t>& bucket = buckets_[k % 4];
      for (std::size_t q = 0; q < bucket.size() && remaining > 0; ++q) {
        const auto u = static_cast<std::size_t>(bucket[q]);
        --pending;
        if (settled_[u] == epoch_ || static_cast<std::size_t>(distance_[u]) != k)
          continue;
        settled_[u] = epoch_;
        if (is_target[u] != 0)
          --remaining;
        const double du = distance_[u];
        const std::int32_t* nb = &grid_.neighbours[u * 8];
        for (int s = 0; s < 8; ++s) {
          if (nb[s] < 0)
            continue;
          const auto v = static_cast<std::size_t>(nb[s]);
          const double d = du + (s < 4 ? 1.0 : kSqrt2);
          if (d < distance_[v]) {
            distance_[v] = d;
            buckets_[static_cast<std::size_t>(d) % 4].push_back(nb[s]);
            ++pending;
          }
        }
      }
      bucket.clear();
    }
    return distance_;
  }

 private:
  const CompactGrid& grid_;
  std::vector<double> distance_;
  std::vector<std::uint32_t> settled_;
  std::uint32_t epoch_ = 0;
  std::vector<std::vector<std::int32_t>> buckets_;
};

/// The all-pairs centre distance matrix (row-major k x k) the old builder computed.
inline std::vector<double> centre_distances(const map::GridMap& map,
                                            const Segmentation& segmentation) {
  const std::size_t ku = segmentation.centres.size();
  std::vector<double> out(ku * ku, std::numeric_limits<double>::infinity());
  const CompactGrid grid(map);
  CompactSearch search(grid);
  std::vector<std::int32_t> centre_id(ku);
  for (std::size_t i = 0; i < ku; ++i)
    centre_id[i] = grid.id[map.index(segmentation.centres[i])];
  std::vector<std::uint8_t> is_target(grid.size(), 0);
  for (std::size_t i = 0; i < ku; ++i)
    is_target[static_cast<std::size_t>(centre_id[i])] = 1;
  for (std::size_t i = 0; i < ku; ++i) {
    out[i * ku + i] = 0.0;
    is_target[static_cast<std::size_t>(centre_id[i])] = 0;
    if (i + 1 == ku)
      break;
    const std::vector<double>& d =
        search.run(centre_id[i], is_target, static_cast<int>(ku - i - 1));
    for (std::size_t j = i + 1; j < ku; ++j) {
      out[i * ku + j] = out[j * ku + i] = d[static_cast<std::size_t>(centre_id[j])];
    }
  }
  return out;
}

}  // namespace magex::seg::reference
