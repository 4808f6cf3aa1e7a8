// SPDX-License-Identifier: MIT
#include "seg/detail/assign.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "magex/core/bresenham.hpp"
#include "magex/core/check.hpp"

namespace magex::seg::detail {

std::vector<std::uint8_t> free_mask(const map::GridMap& map) {
  std::vector<std::uint8_t> mask(map.size());
  for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = map.is_free(i) ? 1 : 0;
  return mask;
}

namespace {

// Labels the motion-connected component of `start` (diagonals need both side cells free) in
// `labels` with `id`, over free cells still unlabelled; returns the component's cells.
std::vector<std::size_t> flood_component(const map::GridMap& map, std::vector<int>& labels,
                                         std::size_t start, int id) {
  const int w = map.width();
  const int h = map.height();
  std::vector<std::size_t> cells{start};
  labels[start] = id;
  for (std::size_t q = 0; q < cells.size(); ++q) {
    const Cell c = map.cell(cells[q]);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const Cell n{c.x + dx, c.y + dy};
        if (n.x < 0 || n.y < 0 || n.x >= w || n.y >= h || !map.is_free(n)) continue;
        if (dx != 0 && dy != 0 && (!map.is_free(Cell{c.x + dx, c.y}) ||
                                   !map.is_free(Cell{c.x, c.y + dy}))) {
          continue;
        }
        const std::size_t ni = map.index(n);
        if (labels[ni] != -1) continue;
        labels[ni] = id;
        cells.push_back(ni);
      }
    }
  }
  return cells;
}

Point mean_of(const map::GridMap& map, const std::vector<std::size_t>& cells) {
  double sx = 0.0;
  double sy = 0.0;
  for (std::size_t i : cells) {
    const Cell c = map.cell(i);
    sx += c.x;
    sy += c.y;
  }
  const double n = static_cast<double>(cells.size());
  return {sx / n, sy / n};
}

}  // namespace

Segmentation assign_segments(const map::GridMap& map, std::vector<Source> sources,
                             std::vector<Point> centroids, std::span<const std::uint8_t> door_mask,
                             bool centre_at_mean) {
  const std::vector<std::uint8_t> free = free_mask(map);
  const std::size_t n = free.size();
  GridSearch search(map.width(), map.height());
  std::vector<int> labels(n, -1);
  if (!sources.empty()) {
    if (!door_mask.empty()) {
      std::vector<std::uint8_t> open = free;
      for (std::size_t i = 0; i < n; ++i) {
        if (door_mask[i] != 0) open[i] = 0;
      }
      std::vector<Source> open_sources;
      std::vector<Source> door_sources;
      for (const Source& s : sources) (open[s.index] != 0 ? open_sources : door_sources).push_back(s);
      search.run(open, open_sources);
      labels = search.label();
      // Second pass: every cell grown so far is a source at distance 0, so the leftovers take the
      // label of the nearest grown cell.
      bool complete = true;
      for (std::size_t i = 0; i < n && complete; ++i) complete = free[i] == 0 || labels[i] >= 0;
      if (!complete) {
        std::vector<Source> grown = door_sources;
        for (std::size_t i = 0; i < n; ++i) {
          if (labels[i] >= 0) grown.push_back({i, labels[i]});
        }
        search.run(free, grown);
        labels = search.label();
      }
    } else {
      search.run(free, sources);
      labels = search.label();
    }
  }
  // Free components that no seed reached.
  for (std::size_t i = 0; i < n; ++i) {
    if (free[i] == 0 || labels[i] >= 0) continue;
    const int id = static_cast<int>(centroids.size());
    const std::vector<std::size_t> cells = flood_component(map, labels, i, id);
    centroids.push_back(mean_of(map, cells));
  }
  // Drop empty labels, renumber in label order.
  std::vector<int> count(centroids.size(), 0);
  for (int l : labels) {
    if (l >= 0) ++count[static_cast<std::size_t>(l)];
  }
  std::vector<int> remap(centroids.size(), -1);
  std::vector<Point> kept;
  for (std::size_t l = 0; l < centroids.size(); ++l) {
    if (count[l] == 0) continue;
    remap[l] = static_cast<int>(kept.size());
    kept.push_back(centroids[l]);
  }
  for (int& l : labels) {
    if (l >= 0) l = remap[static_cast<std::size_t>(l)];
  }
  Segmentation out;
  out.width = map.width();
  out.height = map.height();
  out.labels = std::move(labels);
  if (centre_at_mean) {
    std::vector<double> sx(kept.size(), 0.0);
    std::vector<double> sy(kept.size(), 0.0);
    std::vector<int> sn(kept.size(), 0);
    for (std::size_t i = 0; i < n; ++i) {
      const int l = out.labels[i];
      if (l < 0) continue;
      const Cell c = map.cell(i);
      sx[static_cast<std::size_t>(l)] += c.x;
      sy[static_cast<std::size_t>(l)] += c.y;
      ++sn[static_cast<std::size_t>(l)];
    }
    for (std::size_t l = 0; l < kept.size(); ++l) kept[l] = {sx[l] / sn[l], sy[l] / sn[l]};
  }
  // Snap all centres in one sweep.
  std::vector<double> best(kept.size(), std::numeric_limits<double>::infinity());
  out.centres.assign(kept.size(), Cell{});
  for (std::size_t i = 0; i < n; ++i) {
    const int l = out.labels[i];
    if (l < 0) continue;
    const Cell c = map.cell(i);
    const Point& p = kept[static_cast<std::size_t>(l)];
    const double d = (c.x - p.x) * (c.x - p.x) + (c.y - p.y) * (c.y - p.y);
    if (d < best[static_cast<std::size_t>(l)]) {
      best[static_cast<std::size_t>(l)] = d;
      out.centres[static_cast<std::size_t>(l)] = c;
    }
  }
  return out;
}

Cell snap_into_segment(const Segmentation& s, int id, Point target) {
  double best = std::numeric_limits<double>::infinity();
  Cell out{-1, -1};
  for (std::size_t i = 0; i < s.labels.size(); ++i) {
    if (s.labels[i] != id) continue;
    const Cell c{static_cast<int>(i % static_cast<std::size_t>(s.width)),
                 static_cast<int>(i / static_cast<std::size_t>(s.width))};
    const double d = (c.x - target.x) * (c.x - target.x) + (c.y - target.y) * (c.y - target.y);
    if (d < best) {
      best = d;
      out = c;
    }
  }
  MAGEX_CHECK(out.x >= 0);
  return out;
}

int visible_cells(const map::GridMap& map, const Segmentation& s, int id, Cell from,
                  int range_cells) {
  int count = 0;
  const int r2 = range_cells * range_cells;
  const int x0 = std::max(0, from.x - range_cells);
  const int x1 = std::min(map.width() - 1, from.x + range_cells);
  const int y0 = std::max(0, from.y - range_cells);
  const int y1 = std::min(map.height() - 1, from.y + range_cells);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const int dx = x - from.x;
      const int dy = y - from.y;
      if (dx * dx + dy * dy > r2 || s.label(Cell{x, y}) != id) continue;
      if (walk_bresenham_line(from, Cell{x, y}, [&](Cell c) { return map.is_free(c); })) ++count;
    }
  }
  return count;
}

void resplit_by_visibility(const map::GridMap& map, Segmentation& s, double min_fraction,
                           int range_cells) {
  if (min_fraction <= 0.0) return;
  const std::size_t n = s.labels.size();
  GridSearch search(s.width, s.height);
  std::vector<std::uint8_t> inside(n, 0);
  std::vector<int> size = s.sizes();
  // Each split adds a segment and a segment of one cell sees itself, so this terminates; the cap
  // is a guard only.
  for (int id = 0; id < s.num_segments() && s.num_segments() < static_cast<int>(n); ++id) {
    while (true) {
      const Cell centre = s.centres[static_cast<std::size_t>(id)];
      const int seen = visible_cells(map, s, id, centre, range_cells);
      if (seen >= min_fraction * size[static_cast<std::size_t>(id)]) break;
      std::vector<Source> one{{map.index(centre), 0}};
      for (std::size_t i = 0; i < n; ++i) inside[i] = s.labels[i] == id ? 1 : 0;
      search.run(inside, one);
      // The farthest cell the lidar cannot see from the centre.
      std::size_t far = n;
      double far_d = -1.0;
      for (std::size_t i = 0; i < n; ++i) {
        if (inside[i] == 0) continue;
        const Cell c = map.cell(i);
        const int dx = c.x - centre.x;
        const int dy = c.y - centre.y;
        const bool seen_cell =
            dx * dx + dy * dy <= range_cells * range_cells &&
            walk_bresenham_line(centre, c, [&](Cell k) { return map.is_free(k); });
        if (!seen_cell && search.distance()[i] > far_d) {
          far_d = search.distance()[i];
          far = i;
        }
      }
      MAGEX_CHECK(far < n);
      const int new_id = s.num_segments();
      std::vector<Source> two{{map.index(centre), 0}, {far, 1}};
      search.run(inside, two);
      double sx[2] = {0.0, 0.0};
      double sy[2] = {0.0, 0.0};
      int sn[2] = {0, 0};
      for (std::size_t i = 0; i < n; ++i) {
        if (inside[i] == 0) continue;
        // Cells the two seeds cannot reach inside the segment stay with the old one.
        const int part = search.label()[i] == 1 ? 1 : 0;
        if (part == 1) s.labels[i] = new_id;
        const Cell c = map.cell(i);
        sx[part] += c.x;
        sy[part] += c.y;
        ++sn[part];
      }
      size[static_cast<std::size_t>(id)] = sn[0];
      size.push_back(sn[1]);
      s.centres.push_back(Cell{});
      s.centres[static_cast<std::size_t>(id)] = snap_into_segment(s, id, {sx[0] / sn[0], sy[0] / sn[0]});
      s.centres.back() = snap_into_segment(s, new_id, {sx[1] / sn[1], sy[1] / sn[1]});
    }
  }
}

}  // namespace magex::seg::detail
