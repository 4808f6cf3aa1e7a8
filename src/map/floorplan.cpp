// SPDX-License-Identifier: MIT
#include "magex/map/floorplan.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "magex/core/check.hpp"
#include "magex/core/error.hpp"
#include "magex/core/rng.hpp"
#include "magex/map/map_ops.hpp"

namespace magex::map {
namespace {

constexpr int kMinSide = 40;
constexpr int kMaxSide = 400;

/// Cell rectangle, corners included.
struct Rect {
  int x0 = 0;
  int y0 = 0;
  int x1 = -1;
  int y1 = -1;
};

enum Side : int { kLeft = 0, kRight = 1, kTop = 2, kBottom = 3 };

/// A rectangle whose border cells are walls (shared with its neighbours) and whose interior is to
/// be filled; `corridor[side]` says a corridor runs along the far side of that border.
struct Region {
  Rect rect;
  std::array<bool, 4> corridor{};
  bool has_corridor() const { return corridor[0] || corridor[1] || corridor[2] || corridor[3]; }
};

/// A room: its free interior and the block it belongs to.
struct Room {
  Rect interior;
  std::size_t block = 0;
};

/// A 1-D interval [lo, hi] of interior coordinates.
struct Segment {
  int lo = 0;
  int hi = -1;
  int length() const { return hi - lo + 1; }
};

std::string to_text(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

void require_range(const char* key, int value, int lo, int hi, const std::string& expectation) {
  if (value < lo || value > hi)
    throw ConfigError(key, std::to_string(value), expectation);
}

class FloorplanBuilder {
 public:
  FloorplanBuilder(const FloorplanConfig& config, std::uint64_t seed)
      : config_(config),
        rng_(mix_seed(seed, {hash_string("magex.floorplan")})),
        map_(config.width_cells, config.height_cells, Occupancy::kObstacle),
        reserved_(map_.size(), 0) {}

  GridMap build() {
    Region root;
    root.rect = Rect{0, 0, config_.width_cells - 1, config_.height_cells - 1};
    split_corridors(root);
    for (std::size_t b = 0; b < blocks_.size(); ++b)
      fill_block(b);
    add_extra_doors();
    add_clutter();
    map_.set_resolution_m(0.3);
    MAGEX_CHECK_EQ(count_components(map_), 1);
    return std::move(map_);
  }

 private:
  int min_room() const { return config_.min_room_side_cells; }
  int max_room() const { return config_.max_room_side_cells; }
  int door() const { return config_.door_width_cells; }

  void carve(const Rect& r) {
    for (int y = r.y0; y <= r.y1; ++y) {
      for (int x = r.x0; x <= r.x1; ++x)
        map_.set(Cell{x, y}, Occupancy::kFree);
    }
  }

  void reserve(const Rect& r) {
    for (int y = r.y0; y <= r.y1; ++y) {
      for (int x = r.x0; x <= r.x1; ++x) {
        if (map_.in_bounds(Cell{x, y}))
          reserved_[map_.index(Cell{x, y})] = 1;
      }
    }
  }

  /// Carves a door and keeps clutter two cells away from it.
  void carve_door(const Rect& r) {
    carve(r);
    reserve(Rect{r.x0 - 2, r.y0 - 2, r.x1 + 2, r.y1 + 2});
  }

  /// A door of the configured width through a wall line, placed at random inside [lo, hi] along
  /// the wall. `vertical_wall` means the wall is the column `wall`, otherwise the row `wall`.
  void door_in_wall(bool vertical_wall, int wall, int lo, int hi) {
    MAGEX_CHECK(hi - lo + 1 >= door());
    const int start = static_cast<int>(rng_.uniform_int(lo, hi - door() + 1));
    if (vertical_wall) {
      carve_door(Rect{wall, start, wall, start + door() - 1});
    } else {
      carve_door(Rect{start, wall, start + door() - 1, wall});
    }
  }

  // ---- corridors ------------------------------------------------------------------------------

  /// Splits a region by a corridor into two, recursively, until the pieces are shallow enough to
  /// be lined with rooms. A new corridor always runs from a side that already has a corridor (or
  /// from wall to wall at the root), so the corridors stay connected.
  void split_corridors(const Region& region) {
    const Rect& r = region.rect;
    const int inner_w = r.x1 - r.x0 - 1;
    const int inner_h = r.y1 - r.y0 - 1;
    const int cw = config_.corridor_width_cells;
    const bool root = !region.has_corridor();
    const int need = 2 * min_room() + cw + 3;
    const bool can_vertical =
        (root || region.corridor[kTop] || region.corridor[kBottom]) && r.x1 - r.x0 >= need;
    const bool can_horizontal =
        (root || region.corridor[kLeft] || region.corridor[kRight]) && r.y1 - r.y0 >= need;

    int depth = std::numeric_limits<int>::max();  // of rooms behind the nearest corridor
    if (region.corridor[kLeft] || region.corridor[kRight])
      depth = std::min(depth, inner_w);
    if (region.corridor[kTop] || region.corridor[kBottom])
      depth = std::min(depth, inner_h);
    const int deep_limit = 2 * max_room() + 1;
    const bool wants_split = root || depth > deep_limit ||
                             (std::max(inner_w, inner_h) > 3 * max_room() && rng_.bernoulli(0.3));
    if (!wants_split || (!can_vertical && !can_horizontal)) {
      blocks_.push_back(region);
      return;
    }

    bool vertical = can_vertical;
    if (can_vertical && can_horizontal) {
      // At the root the spine runs along the longer side; later, cut the longer dimension.
      vertical = root ? inner_h > inner_w : inner_w >= inner_h;
    }
    if (vertical) {
      const int lo = r.x0 + min_room() + 2;
      const int hi = r.x1 - cw - 1 - min_room();
      const int quarter = (hi - lo) / 4;
      const int c = static_cast<int>(rng_.uniform_int(lo + quarter, hi - quarter));
      const int y0 = region.corridor[kTop] ? r.y0 : r.y0 + 1;
      const int y1 = region.corridor[kBottom] ? r.y1 : r.y1 - 1;
      carve(Rect{c, y0, c + cw - 1, y1});
      reserve(Rect{c, y0, c + cw - 1, y1});
      Region left = region;
      left.rect.x1 = c - 1;
      left.corridor[kRight] = true;
      Region right = region;
      right.rect.x0 = c + cw;
      right.corridor[kLeft] = true;
      split_corridors(left);
      split_corridors(right);
    } else {
      const int lo = r.y0 + min_room() + 2;
      const int hi = r.y1 - cw - 1 - min_room();
      const int quarter = (hi - lo) / 4;
      const int c = static_cast<int>(rng_.uniform_int(lo + quarter, hi - quarter));
      const int x0 = region.corridor[kLeft] ? r.x0 : r.x0 + 1;
      const int x1 = region.corridor[kRight] ? r.x1 : r.x1 - 1;
      carve(Rect{x0, c, x1, c + cw - 1});
      reserve(Rect{x0, c, x1, c + cw - 1});
      Region top = region;
      top.rect.y1 = c - 1;
      top.corridor[kBottom] = true;
      Region bottom = region;
      bottom.rect.y0 = c + cw;
      bottom.corridor[kTop] = true;
      split_corridors(top);
      split_corridors(bottom);
    }
  }

  // ---- rooms ----------------------------------------------------------------------------------

  /// Splits [lo, hi] into segments of min..max room side separated by one wall cell; a segment
  /// longer than the maximum is always split when it can be, a shorter one sometimes.
  void partition(int lo, int hi, double optional_split, std::vector<Segment>& out) {
    const int length = hi - lo + 1;
    const bool can_split = length >= 2 * min_room() + 1;
    const bool must_split = length > max_room();
    if (!can_split || (!must_split && !rng_.bernoulli(optional_split))) {
      out.push_back(Segment{lo, hi});
      return;
    }
    const int first = static_cast<int>(rng_.uniform_int(min_room(), length - 1 - min_room()));
    partition(lo, lo + first - 1, optional_split, out);
    partition(lo + first + 1, hi, optional_split, out);
  }

  /// Lines a block with rooms: strips along the front corridor, each strip cut into a stack of
  /// rooms going back from it. Each front room gets a door to the corridor and each room behind
  /// gets a door to the room in front, so every room is reachable.
  void fill_block(std::size_t block_index) {
    const Region& block = blocks_[block_index];
    const Rect& r = block.rect;
    // The front is the corridor side with the shallowest rooms behind it.
    int front = -1;
    int best_depth = std::numeric_limits<int>::max();
    for (int side = 0; side < 4; ++side) {
      if (!block.corridor[static_cast<std::size_t>(side)])
        continue;
      const int d = side == kLeft || side == kRight ? r.x1 - r.x0 - 1 : r.y1 - r.y0 - 1;
      if (d < best_depth) {
        best_depth = d;
        front = side;
      }
    }
    // u runs along the front, v away from it.
    const bool u_is_x = front != kLeft && front != kRight;
    const Segment u_range = u_is_x ? Segment{r.x0 + 1, r.x1 - 1} : Segment{r.y0 + 1, r.y1 - 1};
    const Segment v_range = u_is_x ? Segment{r.y0 + 1, r.y1 - 1} : Segment{r.x0 + 1, r.x1 - 1};
    const auto rect_uv = [u_is_x](Segment u, Segment v) {
      return u_is_x ? Rect{u.lo, v.lo, u.hi, v.hi} : Rect{v.lo, u.lo, v.hi, u.hi};
    };

    std::vector<Segment> strips;
    partition(u_range.lo, u_range.hi, 0.35, strips);
    if (front < 0) {
      // No corridor at all (a map too small to split): one row of rooms joined side by side.
      for (std::size_t i = 0; i < strips.size(); ++i) {
        add_room(rect_uv(strips[i], v_range), block_index);
        if (i > 0)
          door_in_wall(u_is_x, strips[i].lo - 1, v_range.lo, v_range.hi);
      }
      return;
    }
    const bool front_at_low_v = front == kLeft || front == kTop;
    const int front_wall = front_at_low_v ? v_range.lo - 1 : v_range.hi + 1;
    for (const Segment& strip : strips) {
      std::vector<Segment> stack;
      partition(v_range.lo, v_range.hi, 0.25, stack);
      if (!front_at_low_v)
        std::reverse(stack.begin(), stack.end());
      for (std::size_t k = 0; k < stack.size(); ++k) {
        add_room(rect_uv(strip, stack[k]), block_index);
        // The wall between this room and the one in front (or the corridor).
        const int wall = k == 0 ? front_wall : (front_at_low_v ? stack[k].lo - 1 : stack[k].hi + 1);
        door_in_wall(!u_is_x, wall, strip.lo, strip.hi);
      }
    }
  }

  void add_room(const Rect& interior, std::size_t block) {
    carve(interior);
    rooms_.push_back(Room{interior, block});
  }

  /// Where a door between two rooms could go: the wall between them and the overlap along it.
  struct Opening {
    bool vertical_wall = false;
    int wall = 0;
    int lo = 0;
    int hi = -1;
  };

  void consider(bool vertical_wall, int wall, int lo, int hi, std::vector<Opening>& out) const {
    if (hi - lo + 1 >= door())
      out.push_back(Opening{vertical_wall, wall, lo, hi});
  }

  /// Doors beyond the ones that connect everything: some rooms get a second door, to another
  /// corridor they touch or to a neighbouring room.
  void add_extra_doors() {
    std::vector<Opening> options;
    for (std::size_t i = 0; i < rooms_.size(); ++i) {
      if (!rng_.bernoulli(0.3))
        continue;
      const Rect& a = rooms_[i].interior;
      const Region& block = blocks_[rooms_[i].block];
      const Rect& br = block.rect;
      options.clear();
      if (block.corridor[kLeft] && a.x0 == br.x0 + 1)
        consider(true, br.x0, a.y0, a.y1, options);
      if (block.corridor[kRight] && a.x1 == br.x1 - 1)
        consider(true, br.x1, a.y0, a.y1, options);
      if (block.corridor[kTop] && a.y0 == br.y0 + 1)
        consider(false, br.y0, a.x0, a.x1, options);
      if (block.corridor[kBottom] && a.y1 == br.y1 - 1) {
        consider(false, br.y1, a.x0, a.x1, options);
      }
      for (std::size_t j = 0; j < rooms_.size(); ++j) {
        if (j == i || rooms_[j].block != rooms_[i].block)
          continue;
        const Rect& b = rooms_[j].interior;
        const int oy0 = std::max(a.y0, b.y0);
        const int oy1 = std::min(a.y1, b.y1);
        const int ox0 = std::max(a.x0, b.x0);
        const int ox1 = std::min(a.x1, b.x1);
        if (a.x1 + 2 == b.x0)
          consider(true, a.x1 + 1, oy0, oy1, options);
        if (b.x1 + 2 == a.x0)
          consider(true, a.x0 - 1, oy0, oy1, options);
        if (a.y1 + 2 == b.y0)
          consider(false, a.y1 + 1, ox0, ox1, options);
        if (b.y1 + 2 == a.y0)
          consider(false, a.y0 - 1, ox0, ox1, options);
      }
      if (options.empty())
        continue;
      const Opening& o = options[rng_.uniform_index(options.size())];
      door_in_wall(o.vertical_wall, o.wall, o.lo, o.hi);
    }
  }

  // ---- clutter --------------------------------------------------------------------------------

  /// True when the free cells of the one-cell ring around `block` are connected to each other
  /// within the ring (under the motion rule). Then placing the block cannot disconnect anything:
  /// any path through the block, or a diagonal step it now blocks, can go round through the ring.
  bool ring_stays_connected(const Rect& block) const {
    const Rect ring{block.x0 - 1, block.y0 - 1, block.x1 + 1, block.y1 + 1};
    const auto in_ring = [&](Cell c) {
      return c.x >= ring.x0 && c.x <= ring.x1 && c.y >= ring.y0 && c.y <= ring.y1 &&
             !(c.x >= block.x0 && c.x <= block.x1 && c.y >= block.y0 && c.y <= block.y1);
    };
    std::vector<Cell> free_ring;
    for (int y = ring.y0; y <= ring.y1; ++y) {
      for (int x = ring.x0; x <= ring.x1; ++x) {
        const Cell c{x, y};
        if (in_ring(c) && map_.is_free(c))
          free_ring.push_back(c);
      }
    }
    if (free_ring.empty())
      return false;
    std::vector<Cell> seen{free_ring.front()};
    std::vector<Cell> stack{free_ring.front()};
    const auto visited = [&](Cell c) {
      return std::find(seen.begin(), seen.end(), c) != seen.end();
    };
    while (!stack.empty()) {
      const Cell c = stack.back();
      stack.pop_back();
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const Cell n{c.x + dx, c.y + dy};
          if ((dx == 0 && dy == 0) || !in_ring(n) || !map_.is_free(n) || visited(n))
            continue;
          if (dx != 0 && dy != 0 &&
              (!map_.is_free(Cell{c.x + dx, c.y}) || !map_.is_free(Cell{c.x, c.y + dy}))) {
            continue;
          }
          seen.push_back(n);
          stack.push_back(n);
        }
      }
    }
    return seen.size() == free_ring.size();
  }

  /// Small obstacles (1 to 3 cells a side) inside rooms, away from doors; each one is kept only
  /// if the free space stays connected, otherwise it is undone.
  void add_clutter() {
    if (config_.clutter_density <= 0.0 || rooms_.empty())
      return;
    std::vector<std::size_t> cumulative;  // room cells, running total
    std::size_t total = 0;
    for (const Room& room : rooms_) {
      total += static_cast<std::size_t>(room.interior.x1 - room.interior.x0 + 1) *
               static_cast<std::size_t>(room.interior.y1 - room.interior.y0 + 1);
      cumulative.push_back(total);
    }
    const auto target = static_cast<std::size_t>(std::llround(config_.clutter_density * total));
    std::size_t placed = 0;
    const std::size_t max_attempts = 40 * (target + 1);
    for (std::size_t attempt = 0; attempt < max_attempts && placed < target; ++attempt) {
      const std::size_t pick = rng_.uniform_index(total);
      const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), pick);
      const Rect& room = rooms_[static_cast<std::size_t>(it - cumulative.begin())].interior;
      const int w = static_cast<int>(rng_.uniform_int(1, 3));
      const int h = static_cast<int>(rng_.uniform_int(1, 3));
      if (room.x1 - room.x0 + 1 < w + 2 || room.y1 - room.y0 + 1 < h + 2)
        continue;
      const int x = static_cast<int>(rng_.uniform_int(room.x0, room.x1 - w + 1));
      const int y = static_cast<int>(rng_.uniform_int(room.y0, room.y1 - h + 1));
      const Rect block{x, y, x + w - 1, y + h - 1};
      bool fits = true;
      for (int cy = block.y0; cy <= block.y1 && fits; ++cy) {
        for (int cx = block.x0; cx <= block.x1 && fits; ++cx) {
          const Cell c{cx, cy};
          fits = map_.is_free(c) && reserved_[map_.index(c)] == 0;
        }
      }
      if (!fits)
        continue;
      set_rect(block, Occupancy::kObstacle);
      if (!ring_stays_connected(block)) {
        set_rect(block, Occupancy::kFree);  // undo: it would cut the free space apart
        continue;
      }
      placed += static_cast<std::size_t>(w * h);
    }
  }

  void set_rect(const Rect& r, Occupancy value) {
    for (int y = r.y0; y <= r.y1; ++y) {
      for (int x = r.x0; x <= r.x1; ++x)
        map_.set(Cell{x, y}, value);
    }
  }

  const FloorplanConfig& config_;
  Rng rng_;
  GridMap map_;
  std::vector<std::uint8_t> reserved_;  // corridors and door surroundings: no clutter
  std::vector<Region> blocks_;
  std::vector<Room> rooms_;
};

}  // namespace

void FloorplanConfig::validate() const {
  const std::string sides =
      "must be in " + std::to_string(kMinSide) + ".." + std::to_string(kMaxSide) + " cells";
  require_range("width_cells", width_cells, kMinSide, kMaxSide, sides);
  require_range("height_cells", height_cells, kMinSide, kMaxSide, sides);
  require_range("corridor_width_cells", corridor_width_cells, 2, 10, "must be in 2..10 cells");
  const int half = std::min(width_cells, height_cells) / 2;
  require_range("min_room_side_cells", min_room_side_cells, 4, half,
                "must be in 4.." + std::to_string(half) + " cells (half the smaller map side)");
  require_range("max_room_side_cells", max_room_side_cells, min_room_side_cells,
                std::numeric_limits<int>::max(),
                "must be >= min_room_side_cells (" + std::to_string(min_room_side_cells) + ")");
  require_range("door_width_cells", door_width_cells, 2, 6, "must be in 2..6 cells");
  if (door_width_cells > min_room_side_cells) {
    throw ConfigError(
        "door_width_cells", std::to_string(door_width_cells),
        "must be <= min_room_side_cells (" + std::to_string(min_room_side_cells) + ")");
  }
  if (!(clutter_density >= 0.0 && clutter_density <= 0.2)) {
    throw ConfigError("clutter_density", to_text(clutter_density), "must be in [0, 0.2]");
  }
}

GridMap generate_floorplan(const FloorplanConfig& config, std::uint64_t seed) {
  config.validate();
  return FloorplanBuilder(config, seed).build();
}

FloorplanConfig random_floorplan_config(std::uint64_t seed, int min_side, int max_side) {
  const std::string sides =
      "must be in " + std::to_string(kMinSide) + ".." + std::to_string(kMaxSide) + " cells";
  require_range("min_side", min_side, kMinSide, kMaxSide, sides);
  require_range("max_side", max_side, kMinSide, kMaxSide, sides);
  if (min_side > max_side) {
    throw ConfigError("min_side", std::to_string(min_side),
                      "must be <= max_side (" + std::to_string(max_side) + ")");
  }
  Rng rng(mix_seed(seed, {hash_string("magex.floorplan.size")}));
  FloorplanConfig config;
  config.width_cells = static_cast<int>(rng.uniform_int(min_side, max_side));
  config.height_cells = static_cast<int>(rng.uniform_int(min_side, max_side));
  return config;
}

}  // namespace magex::map
