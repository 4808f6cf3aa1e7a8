// SPDX-License-Identifier: MIT
#include "magex/map/floorplan.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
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

/// A corridor as carved: its cells, and whether it runs vertically.
struct Corridor {
  Rect rect;
  bool vertical = false;
};

/// A room: its free interior and the block it belongs to.
struct Room {
  Rect interior;
  std::size_t block = 0;
  bool hall = false;  // one open hall filling its block
};

/// What a block between corridors becomes.
enum class BlockKind { kRooms, kHall, kOutside };

int width_of(const Rect& r) {
  return r.x1 - r.x0 + 1;
}
int height_of(const Rect& r) {
  return r.y1 - r.y0 + 1;
}
long long area_of(const Rect& r) {
  return static_cast<long long>(width_of(r)) * static_cast<long long>(height_of(r));
}
Rect grown(const Rect& r, int by) {
  return Rect{r.x0 - by, r.y0 - by, r.x1 + by, r.y1 + by};
}
Rect clipped(const Rect& r, const Rect& to) {
  return Rect{std::max(r.x0, to.x0), std::max(r.y0, to.y0), std::min(r.x1, to.x1),
              std::min(r.y1, to.y1)};
}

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

void require_share(const char* key, double value, double hi) {
  if (!(value >= 0.0 && value <= hi))
    throw ConfigError(key, to_text(value), "must be in [0, " + to_text(hi) + "]");
}

void require_sides(int min_side, int max_side) {
  const std::string sides =
      "must be in " + std::to_string(kMinSide) + ".." + std::to_string(kMaxSide) + " cells";
  require_range("min_side", min_side, kMinSide, kMaxSide, sides);
  require_range("max_side", max_side, kMinSide, kMaxSide, sides);
  if (min_side > max_side) {
    throw ConfigError("min_side", std::to_string(min_side),
                      "must be <= max_side (" + std::to_string(max_side) + ")");
  }
}

class FloorplanBuilder {
 public:
  FloorplanBuilder(const FloorplanConfig& config, std::uint64_t seed)
      : config_(config),
        rng_(mix_seed(seed, {hash_string("magex.floorplan")})),
        furniture_rng_(mix_seed(seed, {hash_string("magex.floorplan.furniture")})),
        map_(config.width_cells, config.height_cells, Occupancy::kObstacle),
        reserved_(map_.size(), 0) {}

  GridMap build() {
    Region root;
    root.rect = Rect{0, 0, config_.width_cells - 1, config_.height_cells - 1};
    split_corridors(root);
    // Each optional step draws from the generator only when its feature is on, so the default
    // config draws exactly the numbers it always did.
    decide_blocks();
    for (std::size_t b = 0; b < blocks_.size(); ++b) {
      if (kinds_[b] == BlockKind::kRooms) {
        fill_block(b);
      } else if (kinds_[b] == BlockKind::kHall) {
        fill_hall(b);
      }
    }
    add_extra_doors();
    if (config_.irregular_room_share > 0.0)
      shape_rooms();
    if (config_.outline_cut_share > 0.0) {
      notch_outline();
      trim_dead_ends();
    }
    build_hall_interiors();
    if (config_.wall_thickness_cells == 2)
      thicken_walls();
    add_clutter();
    map_.set_resolution_m(0.3);
    MAGEX_CHECK_EQ(count_components(map_), 1);
    if (config_.furnished) {
      furnish();
      MAGEX_CHECK_EQ(count_components(map_), 1);
    }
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
    doors_.push_back(r);
  }

  /// A door of the configured width through a wall line, placed at random inside [lo, hi] along
  /// the wall. `vertical_wall` means the wall is the column `wall`, otherwise the row `wall`.
  void door_in_wall(bool vertical_wall, int wall, int lo, int hi) {
    door_in_wall(vertical_wall, wall, lo, hi, door());
  }

  /// As above with an opening `width` cells wide (wide openings of halls).
  void door_in_wall(bool vertical_wall, int wall, int lo, int hi, int width) {
    MAGEX_CHECK(hi - lo + 1 >= width);
    const int start = static_cast<int>(rng_.uniform_int(lo, hi - width + 1));
    if (vertical_wall) {
      carve_door(Rect{wall, start, wall, start + width - 1});
    } else {
      carve_door(Rect{start, wall, start + width - 1, wall});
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
    // Lab blocks may be three rooms deep (halls), office blocks two.
    const int deep_limit = (config_.style == BuildingStyle::kLab ? 3 : 2) * max_room() + 1;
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
      corridors_.push_back(Corridor{Rect{c, y0, c + cw - 1, y1}, true});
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
      corridors_.push_back(Corridor{Rect{x0, c, x1, c + cw - 1}, false});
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

  // ---- blocks: rooms, halls, outside ------------------------------------------------------

  /// Whether block `b` gets the lab kind of hall and furniture.
  bool is_lab_block(std::size_t b) const {
    return config_.style == BuildingStyle::kLab ||
           (config_.style == BuildingStyle::kMixed && lab_block_[b] != 0);
  }

  /// Decides what each block becomes. Outline cuts take blocks in a random order while the cut
  /// area stays within outline_cut_share of the blocks' area (so never the last block); a hall
  /// needs interior sides from one room's side up to three rooms' sides.
  void decide_blocks() {
    kinds_.assign(blocks_.size(), BlockKind::kRooms);
    lab_block_.assign(blocks_.size(), 0);
    if (config_.outline_cut_share > 0.0 && blocks_.size() > 1) {
      long long total = 0;
      for (const Region& block : blocks_)
        total += area_of(block.rect);
      const double allowed = config_.outline_cut_share * static_cast<double>(total);
      std::vector<std::size_t> order(blocks_.size());
      for (std::size_t b = 0; b < order.size(); ++b)
        order[b] = b;
      rng_.shuffle(order);
      long long cut = 0;
      for (const std::size_t b : order) {
        const long long area = area_of(blocks_[b].rect);
        if (static_cast<double>(cut + area) <= allowed) {
          kinds_[b] = BlockKind::kOutside;
          cut += area;
        }
      }
      notch_allowance_ = static_cast<long long>(allowed) - cut;
    }
    const bool halls = config_.hall_share > 0.0;
    const bool mixed = config_.style == BuildingStyle::kMixed;
    for (std::size_t b = 0; b < blocks_.size(); ++b) {
      if (kinds_[b] == BlockKind::kOutside)
        continue;
      if (mixed)
        lab_block_[b] = rng_.bernoulli(0.5) ? 1 : 0;
      const Rect& r = blocks_[b].rect;
      const int inner_w = width_of(r) - 2;
      const int inner_h = height_of(r) - 2;
      if (halls && rng_.bernoulli(config_.hall_share) && std::min(inner_w, inner_h) >= min_room() &&
          std::max(inner_w, inner_h) <= 3 * max_room()) {
        kinds_[b] = BlockKind::kHall;
      }
    }
  }

  /// One open hall filling the block, with openings to the corridors beside it: one or two on
  /// the front (the first corridor side), sometimes one on each other corridor side. Office
  /// halls (open-plan areas) get openings up to three doors wide, lab halls up to two.
  void fill_hall(std::size_t block_index) {
    const Region& block = blocks_[block_index];
    const Rect& r = block.rect;
    const Rect interior{r.x0 + 1, r.y0 + 1, r.x1 - 1, r.y1 - 1};
    carve(interior);
    rooms_.push_back(Room{interior, block_index, true});
    const int widest = is_lab_block(block_index) ? 2 * door() : 3 * door();
    bool front_done = false;
    for (int side = 0; side < 4; ++side) {
      if (!block.corridor[static_cast<std::size_t>(side)])
        continue;
      const bool vertical = side == kLeft || side == kRight;
      const int wall = side == kLeft ? r.x0 : side == kRight ? r.x1 : side == kTop ? r.y0 : r.y1;
      const int lo = vertical ? interior.y0 : interior.x0;
      const int hi = vertical ? interior.y1 : interior.x1;
      const int length = hi - lo + 1;
      int openings = front_done ? (rng_.bernoulli(0.5) ? 1 : 0) : (rng_.bernoulli(0.5) ? 2 : 1);
      front_done = true;
      // Two openings go in the two halves of the wall so they do not overlap.
      if (openings == 2 && length < 2 * door() + 1)
        openings = 1;
      for (int k = 0; k < openings; ++k) {
        const int part_lo = openings == 1 ? lo : (k == 0 ? lo : lo + length / 2 + 1);
        const int part_hi = openings == 1 ? hi : (k == 0 ? lo + length / 2 - 1 : hi);
        const int room_for = part_hi - part_lo + 1;
        if (room_for < door())
          continue;
        const int most = std::max(door(), std::min(widest, room_for / 3));
        const int width = static_cast<int>(rng_.uniform_int(door(), most));
        door_in_wall(vertical, wall, part_lo, part_hi, width);
      }
    }
  }

  // ---- outline notches ----------------------------------------------------------------------

  /// Spends what the block cuts left of outline_cut_share on up to two rectangular notches at
  /// corners of the map (L-, T- and U-shaped buildings even when the blocks are too large to cut
  /// whole): the notch becomes solid and the free space keeps its largest component. A notch is
  /// kept only when that loses at most 5 % of the free cells outside it (a room whose only door
  /// it cut, say); otherwise it is undone and another corner tried, four times at most.
  void notch_outline() {
    const int w = map_.width();
    const int h = map_.height();
    for (int notch = 0; notch < 2; ++notch) {
      for (int attempt = 0; attempt < 4; ++attempt) {
        const int nw = static_cast<int>(rng_.uniform_int(w / 5, w / 2));
        const int nh = static_cast<int>(rng_.uniform_int(h / 5, h / 2));
        const int corner = static_cast<int>(rng_.uniform_int(0, 3));
        if (static_cast<long long>(nw) * nh > notch_allowance_)
          continue;
        const int x0 = corner % 2 == 0 ? 0 : w - nw;
        const int y0 = corner < 2 ? 0 : h - nh;
        const Rect cut{x0, y0, x0 + nw - 1, y0 + nh - 1};
        const std::size_t free_before = map_.count_free();
        const long long free_inside = free_cells_in(cut);
        GridMap kept = map_;
        for (int y = cut.y0; y <= cut.y1; ++y) {
          for (int x = cut.x0; x <= cut.x1; ++x)
            kept.set(Cell{x, y}, Occupancy::kObstacle);
        }
        kept = keep_largest_component(kept);
        const long long lost_outside = static_cast<long long>(free_before) - free_inside -
                                       static_cast<long long>(kept.count_free());
        if (kept.count_free() == 0 || 20 * lost_outside > static_cast<long long>(free_before))
          continue;
        map_ = std::move(kept);
        prune_spurs();
        notch_allowance_ -= static_cast<long long>(nw) * nh;
        for (Corridor& corridor : corridors_)
          clip_corridor(corridor, cut);
        break;
      }
    }
  }

  /// Fills free cells with a single free neighbour (of eight), again and again: the one-cell
  /// slivers a notch leaves of a corridor it cut lengthwise. A cell with one neighbour is a leaf
  /// of the free space, so filling it disconnects nothing.
  void prune_spurs() {
    std::vector<std::size_t> stack;
    const auto free_neighbours = [this](Cell c) {
      int n = 0;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if ((dx != 0 || dy != 0) && map_.is_free(Cell{c.x + dx, c.y + dy}))
            ++n;
        }
      }
      return n;
    };
    for (std::size_t i = 0; i < map_.size(); ++i) {
      if (map_.is_free(i) && free_neighbours(map_.cell(i)) == 1)
        stack.push_back(i);
    }
    while (!stack.empty()) {
      const Cell c = map_.cell(stack.back());
      stack.pop_back();
      if (!map_.is_free(c) || free_neighbours(c) != 1)
        continue;
      map_.set(c, Occupancy::kObstacle);
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const Cell n{c.x + dx, c.y + dy};
          if (map_.is_free(n) && free_neighbours(n) == 1)
            stack.push_back(map_.index(n));
        }
      }
    }
  }

  /// Shrinks a corridor to its part outside a corner notch (the notch holds one end of it, or
  /// all of it, since it contains a corner of the map).
  static void clip_corridor(Corridor& corridor, const Rect& cut) {
    Rect& r = corridor.rect;
    const bool overlaps = r.x0 <= cut.x1 && r.x1 >= cut.x0 && r.y0 <= cut.y1 && r.y1 >= cut.y0;
    if (!overlaps)
      return;
    if (corridor.vertical) {
      if (cut.y0 <= r.y0) {
        r.y0 = std::max(r.y0, cut.y1 + 1);
      } else {
        r.y1 = std::min(r.y1, cut.y0 - 1);
      }
    } else {
      if (cut.x0 <= r.x0) {
        r.x0 = std::max(r.x0, cut.x1 + 1);
      } else {
        r.x1 = std::min(r.x1, cut.x0 - 1);
      }
    }
  }

  // ---- dead ends ------------------------------------------------------------------------

  /// Walls off the ends of corridors that lead nowhere once blocks are cut from the outline:
  /// from each end of each corridor, a cross-section is filled while no cell around it is free
  /// but the next cross-section inwards (no door, no junction, no hall opening beside it). Such
  /// a cross-section is a leaf of the free space, so filling it never disconnects anything.
  void trim_dead_ends() {
    for (bool changed = true; changed;) {
      changed = false;
      for (Corridor& corridor : corridors_) {
        while (trim_end(corridor, true))
          changed = true;
        while (trim_end(corridor, false))
          changed = true;
      }
    }
  }

  /// Fills the first (or last) cross-section of the corridor if it is a dead end.
  bool trim_end(Corridor& corridor, bool first) {
    Rect& r = corridor.rect;
    const int length = corridor.vertical ? height_of(r) : width_of(r);
    if (length <= 1 || width_of(r) <= 0 || height_of(r) <= 0)
      return false;
    Rect section = r;
    Rect inner = r;
    if (corridor.vertical) {
      section.y0 = section.y1 = first ? r.y0 : r.y1;
      inner.y0 = inner.y1 = first ? r.y0 + 1 : r.y1 - 1;
    } else {
      section.x0 = section.x1 = first ? r.x0 : r.x1;
      inner.x0 = inner.x1 = first ? r.x0 + 1 : r.x1 - 1;
    }
    if (!all_free(section))
      return false;
    const Rect around = grown(section, 1);
    for (int y = around.y0; y <= around.y1; ++y) {
      for (int x = around.x0; x <= around.x1; ++x) {
        const bool in_section =
            x >= section.x0 && x <= section.x1 && y >= section.y0 && y <= section.y1;
        const bool in_inner = x >= inner.x0 && x <= inner.x1 && y >= inner.y0 && y <= inner.y1;
        if (!in_section && !in_inner && map_.is_free(Cell{x, y}))
          return false;
      }
    }
    set_rect(section, Occupancy::kObstacle);
    if (corridor.vertical) {
      (first ? r.y0 : r.y1) += first ? 1 : -1;
    } else {
      (first ? r.x0 : r.x1) += first ? 1 : -1;
    }
    return true;
  }

  // ---- irregular rooms --------------------------------------------------------------------

  /// Makes some rooms non-rectangular: merges a room with a neighbour of its block through the
  /// whole overlap of their shared wall (L, T or Z shapes when the rooms are offset), or cuts a
  /// corner off it (a solid shaft). Merging only frees cells; a cut keeps clear of doors and is
  /// kept only when the ring test allows it, so the free space stays connected.
  void shape_rooms() {
    std::vector<std::uint8_t> changed(rooms_.size(), 0);
    for (std::size_t i = 0; i < rooms_.size(); ++i) {
      if (rooms_[i].hall || !rng_.bernoulli(config_.irregular_room_share))
        continue;
      const bool merge_first = rng_.bernoulli(0.5);
      for (int attempt = 0; attempt < 2 && changed[i] == 0; ++attempt) {
        const bool merge = (attempt == 0) == merge_first;
        if (merge ? merge_room(i, changed) : cut_corner(rooms_[i].interior))
          changed[i] = 1;
      }
    }
  }

  bool merge_room(std::size_t i, std::vector<std::uint8_t>& changed) {
    std::vector<Opening> options;
    std::vector<std::size_t> partner;
    const Rect& a = rooms_[i].interior;
    for (std::size_t j = 0; j < rooms_.size(); ++j) {
      if (j == i || rooms_[j].hall || changed[j] != 0 || rooms_[j].block != rooms_[i].block)
        continue;
      const Rect& b = rooms_[j].interior;
      const int oy0 = std::max(a.y0, b.y0);
      const int oy1 = std::min(a.y1, b.y1);
      const int ox0 = std::max(a.x0, b.x0);
      const int ox1 = std::min(a.x1, b.x1);
      if (a.x1 + 2 == b.x0 && oy1 - oy0 + 1 >= 3)
        options.push_back(Opening{true, a.x1 + 1, oy0, oy1});
      if (b.x1 + 2 == a.x0 && oy1 - oy0 + 1 >= 3)
        options.push_back(Opening{true, a.x0 - 1, oy0, oy1});
      if (a.y1 + 2 == b.y0 && ox1 - ox0 + 1 >= 3)
        options.push_back(Opening{false, a.y1 + 1, ox0, ox1});
      if (b.y1 + 2 == a.y0 && ox1 - ox0 + 1 >= 3)
        options.push_back(Opening{false, a.y0 - 1, ox0, ox1});
      partner.resize(options.size(), j);
    }
    if (options.empty())
      return false;
    const std::size_t pick = rng_.uniform_index(options.size());
    const Opening& o = options[pick];
    if (o.vertical_wall) {
      carve(Rect{o.wall, o.lo, o.wall, o.hi});
    } else {
      carve(Rect{o.lo, o.wall, o.hi, o.wall});
    }
    changed[partner[pick]] = 1;
    return true;
  }

  /// Cuts a corner of a quarter to a half of each side off a room of at least 10 x 10 cells.
  bool cut_corner(const Rect& room) {
    const int w = width_of(room);
    const int h = height_of(room);
    if (w < 10 || h < 10)
      return false;
    const int cw = static_cast<int>(rng_.uniform_int(std::max(3, w / 4), w / 2 - 1));
    const int ch = static_cast<int>(rng_.uniform_int(std::max(3, h / 4), h / 2 - 1));
    const bool right = rng_.bernoulli(0.5);
    const bool bottom = rng_.bernoulli(0.5);
    const int x0 = right ? room.x1 - cw + 1 : room.x0;
    const int y0 = bottom ? room.y1 - ch + 1 : room.y0;
    const Rect corner{x0, y0, x0 + cw - 1, y0 + ch - 1};
    if (!all_free_unreserved(corner))
      return false;
    return place_if_connected(corner);
  }

  // ---- hall interiors ---------------------------------------------------------------------

  /// Partitions and pillars in every hall. Lab halls get up to three long partitions from a wall
  /// (a third to three fifths of the depth); office halls a row of short cubicle partitions
  /// (4 to 8 cells) along one or two walls. Pillars stand on a grid when pillar_spacing_cells
  /// is set. Each piece keeps two cells clear of the others and stays off door surroundings.
  void build_hall_interiors() {
    for (const Room& room : rooms_) {
      if (!room.hall)
        continue;
      if (is_lab_block(room.block)) {
        add_lab_partitions(room.interior);
      } else {
        add_cubicle_partitions(room.interior);
      }
      if (config_.pillar_spacing_cells > 0)
        add_pillars(room.interior);
    }
  }

  /// A wall piece one cell thick standing out from `side` of `hall` at `pos` along that wall,
  /// `length` cells long; false when it does not fit.
  bool add_stub(const Rect& hall, int side, int pos, int length) {
    Rect r;
    if (side == kLeft) {
      r = Rect{hall.x0, pos, hall.x0 + length - 1, pos};
    } else if (side == kRight) {
      r = Rect{hall.x1 - length + 1, pos, hall.x1, pos};
    } else if (side == kTop) {
      r = Rect{pos, hall.y0, pos, hall.y0 + length - 1};
    } else {
      r = Rect{pos, hall.y1 - length + 1, pos, hall.y1};
    }
    if (r.x0 < hall.x0 || r.x1 > hall.x1 || r.y0 < hall.y0 || r.y1 > hall.y1)
      return false;
    if (!all_free_unreserved(r) || !all_free(clipped(grown(r, 2), hall)))
      return false;
    return place_if_connected(r);
  }

  void add_lab_partitions(const Rect& hall) {
    const int w = width_of(hall);
    const int h = height_of(hall);
    const int count = static_cast<int>(rng_.uniform_int(0, std::min(3, std::max(w, h) / 14)));
    for (int k = 0; k < count; ++k) {
      const int side = static_cast<int>(rng_.uniform_int(0, 3));
      const bool from_vertical_wall = side == kLeft || side == kRight;
      const int depth = from_vertical_wall ? w : h;
      const int along_lo = from_vertical_wall ? hall.y0 : hall.x0;
      const int along = from_vertical_wall ? h : w;
      if (along < 8 || depth < 8)
        continue;
      const int length = static_cast<int>(rng_.uniform_int(depth / 3, 3 * depth / 5));
      const int pos = static_cast<int>(rng_.uniform_int(along_lo + 3, along_lo + along - 4));
      add_stub(hall, side, pos, length);
    }
  }

  void add_cubicle_partitions(const Rect& hall) {
    const int sides = static_cast<int>(rng_.uniform_int(0, 2));
    for (int k = 0; k < sides; ++k) {
      const int side = static_cast<int>(rng_.uniform_int(0, 3));
      const bool from_vertical_wall = side == kLeft || side == kRight;
      const int depth = from_vertical_wall ? width_of(hall) : height_of(hall);
      const int along_lo = from_vertical_wall ? hall.y0 : hall.x0;
      const int along_hi = from_vertical_wall ? hall.y1 : hall.x1;
      if (depth < 14)
        continue;
      const int length = static_cast<int>(rng_.uniform_int(4, std::min(8, depth / 3)));
      const int bay = static_cast<int>(rng_.uniform_int(6, 10));
      for (int pos = along_lo + bay; pos <= along_hi - 3; pos += bay)
        add_stub(hall, side, pos, length);
    }
  }

  void add_pillars(const Rect& hall) {
    const int s = config_.pillar_spacing_cells;
    const int size = s >= 10 ? 2 : 1;
    const int ox = hall.x0 + static_cast<int>(rng_.uniform_int(3, std::max(3, s - 1)));
    const int oy = hall.y0 + static_cast<int>(rng_.uniform_int(3, std::max(3, s - 1)));
    for (int y = oy; y + size - 1 <= hall.y1 - 3; y += s) {
      for (int x = ox; x + size - 1 <= hall.x1 - 3; x += s) {
        const Rect pillar{x, y, x + size - 1, y + size - 1};
        if (all_free_unreserved(pillar) && all_free(clipped(grown(pillar, 2), hall)))
          place_if_connected(pillar);
      }
    }
  }

  // ---- wall thickness ---------------------------------------------------------------------

  /// Every free cell whose left or upper neighbour is an obstacle becomes one, except door cells,
  /// decided on the map as it was: walls grow one cell right and down while a door keeps its
  /// width through both layers. Nothing in the plan leaves a one-cell gap other than doors
  /// (corridors are at least 3 wide, pieces in halls keep two cells clear), and each cell is
  /// still filled only if the ring test allows it, so no passage closes.
  void thicken_walls() {
    std::vector<std::uint8_t> door(map_.size(), 0);
    for (const Rect& d : doors_) {
      for (int y = d.y0; y <= d.y1; ++y) {
        for (int x = d.x0; x <= d.x1; ++x)
          door[map_.index(Cell{x, y})] = 1;
      }
    }
    const GridMap before = map_;
    for (int y = 1; y < map_.height(); ++y) {
      for (int x = 1; x < map_.width(); ++x) {
        const Cell c{x, y};
        if (!before.is_free(c) || door[map_.index(c)] != 0)
          continue;
        if (!before.is_free(Cell{x - 1, y}) || !before.is_free(Cell{x, y - 1}))
          place_if_connected(Rect{x, y, x, y});
      }
    }
  }

  // ---- furniture --------------------------------------------------------------------------

  /// Furnishes every room and hall from the furniture stream, never within three cells of a
  /// door nor in a corridor. What is placed follows the dataset's furnished maps at 0.3 m cells:
  /// cabinets, desks and benches are solid blocks against a wall; tables show only their legs
  /// and the chairs around them (single cells with gaps); open-plan offices get desk rows
  /// (pairs of chair legs); lab halls get shelves in rows. Every piece is kept only when the
  /// ring test allows it, and pieces keep a free cell between them.
  void furnish() {
    door_clear_.assign(map_.size(), 0);
    for (const Rect& d : doors_) {
      const Rect r = grown(d, 3);
      for (int y = r.y0; y <= r.y1; ++y) {
        for (int x = r.x0; x <= r.x1; ++x) {
          if (map_.in_bounds(Cell{x, y}))
            door_clear_[map_.index(Cell{x, y})] = 1;
        }
      }
    }
    furniture_.assign(map_.size(), 0);
    for (const Room& room : rooms_)
      furnish_room(room);
  }

  /// True when every cell of r is free, not reserved and not near a door, and r grown by
  /// `spacing` holds no furniture.
  bool furniture_fits(const Rect& r, int spacing) const {
    for (int y = r.y0; y <= r.y1; ++y) {
      for (int x = r.x0; x <= r.x1; ++x) {
        const Cell c{x, y};
        if (!map_.is_free(c))
          return false;
        const std::size_t i = map_.index(c);
        if (reserved_[i] != 0 || door_clear_[i] != 0)
          return false;
      }
    }
    const Rect g = grown(r, spacing);
    for (int y = g.y0; y <= g.y1; ++y) {
      for (int x = g.x0; x <= g.x1; ++x) {
        if (map_.in_bounds(Cell{x, y}) && furniture_[map_.index(Cell{x, y})] != 0)
          return false;
      }
    }
    return true;
  }

  /// Places one furniture piece; returns the cells it covers (0 when it does not fit).
  long long place_furniture(const Rect& r, int spacing) {
    if (!furniture_fits(r, spacing) || !place_if_connected(r))
      return 0;
    for (int y = r.y0; y <= r.y1; ++y) {
      for (int x = r.x0; x <= r.x1; ++x)
        furniture_[map_.index(Cell{x, y})] = 1;
    }
    return area_of(r);
  }

  long long free_cells_in(const Rect& r) const {
    long long n = 0;
    for (int y = r.y0; y <= r.y1; ++y) {
      for (int x = r.x0; x <= r.x1; ++x)
        n += map_.is_free(Cell{x, y}) ? 1 : 0;
    }
    return n;
  }

  void furnish_room(const Room& room) {
    Rng& rng = furniture_rng_;
    const Rect& in = room.interior;
    const long long free_cells = free_cells_in(in);
    if (free_cells < 24)
      return;
    const double target =
        config_.furniture_share * static_cast<double>(free_cells) * rng.uniform(0.7, 1.3);
    const auto budget = static_cast<long long>(std::llround(target));
    long long placed = 0;
    const bool lab = is_lab_block(room.block);
    const int w = width_of(in);
    const int h = height_of(in);
    if (room.hall && lab) {
      placed += shelf_rows(in, budget / 2);
    } else if (room.hall) {
      placed += desk_rows(in, budget * 2 / 3);
    }
    if (w >= 10 && h >= 9 && placed < budget && rng.bernoulli(room.hall ? 0.6 : 0.45))
      placed += table_group(in, budget - placed);
    for (int failures = 0; placed < budget && failures < 100;) {
      const double kind = rng.uniform01();
      long long got = 0;
      if (kind < 0.6) {
        got = wall_unit(in, lab);
      } else if (kind < 0.95) {
        got = desk_set(in);
      } else {
        got = chair(in);
      }
      if (got == 0) {
        ++failures;
      } else {
        placed += got;
      }
    }
  }

  /// A footprint `depth` cells deep and `length` long against `side` of the room interior,
  /// starting at `pos` along that wall, and the wall cells behind it.
  static std::pair<Rect, Rect> against_wall(const Rect& in, int side, int depth, int length,
                                            int pos) {
    if (side == kLeft) {
      return {Rect{in.x0, pos, in.x0 + depth - 1, pos + length - 1},
              Rect{in.x0 - 1, pos, in.x0 - 1, pos + length - 1}};
    }
    if (side == kRight) {
      return {Rect{in.x1 - depth + 1, pos, in.x1, pos + length - 1},
              Rect{in.x1 + 1, pos, in.x1 + 1, pos + length - 1}};
    }
    if (side == kTop) {
      return {Rect{pos, in.y0, pos + length - 1, in.y0 + depth - 1},
              Rect{pos, in.y0 - 1, pos + length - 1, in.y0 - 1}};
    }
    return {Rect{pos, in.y1 - depth + 1, pos + length - 1, in.y1},
            Rect{pos, in.y1 + 1, pos + length - 1, in.y1 + 1}};
  }

  /// A random footprint against a wall of the room, or nothing when the wall behind it has an
  /// opening (merged rooms) or the wall is too short.
  std::optional<Rect> wall_footprint(const Rect& in, int depth, int shortest, int longest) {
    Rng& rng = furniture_rng_;
    const int side = static_cast<int>(rng.uniform_int(0, 3));
    const bool vertical_wall = side == kLeft || side == kRight;
    const int along = vertical_wall ? height_of(in) : width_of(in);
    const int across = vertical_wall ? width_of(in) : height_of(in);
    longest = std::min(longest, along - 2);
    if (longest < shortest || across < depth + 3)
      return std::nullopt;
    const int length = static_cast<int>(rng.uniform_int(shortest, longest));
    const int lo = vertical_wall ? in.y0 : in.x0;
    const int pos = static_cast<int>(rng.uniform_int(lo, lo + along - length));
    const auto [r, behind] = against_wall(in, side, depth, length, pos);
    if (free_cells_in(behind) != 0)
      return std::nullopt;
    return r;
  }

  /// A cabinet, shelf or bench: solid, one to three cells deep, flush against a wall (every cell
  /// behind it is an obstacle), 3 to 8 cells long (benches in labs up to 12); half of them may
  /// touch another unit, the rest keep a cell clear.
  long long wall_unit(const Rect& in, bool lab) {
    const double d = furniture_rng_.uniform01();
    const int depth = d < 0.3 ? 1 : (d < 0.9 ? 2 : 3);
    const std::optional<Rect> r = wall_footprint(in, depth, 3, lab ? 12 : 8);
    // Half of the units may stand right beside another (a row of cabinets).
    return r ? place_furniture(*r, furniture_rng_.bernoulli(0.5) ? 0 : 1) : 0;
  }

  /// A desk against a wall seen at leg height: a leg at each corner of a 2-deep, 3- to 5-long
  /// footprint, and a chair (1 x 1 or 2 x 1) one cell in front of its middle.
  long long desk_set(const Rect& in) {
    Rng& rng = furniture_rng_;
    const std::optional<Rect> desk = wall_footprint(in, 2, 3, 5);
    if (!desk || !furniture_fits(grown(*desk, 2), 1))
      return 0;
    long long placed = 0;
    for (const Cell c : {Cell{desk->x0, desk->y0}, Cell{desk->x1, desk->y0},
                         Cell{desk->x0, desk->y1}, Cell{desk->x1, desk->y1}}) {
      placed += place_furniture(Rect{c.x, c.y, c.x, c.y}, 0);
    }
    // The chair stands on the free side: the side whose next cell is inside the room.
    const int cx = (desk->x0 + desk->x1) / 2;
    const int cy = (desk->y0 + desk->y1) / 2;
    const bool wide = rng.bernoulli(0.5);
    Rect seat;
    if (desk->x0 == in.x0 && width_of(*desk) == 2) {
      seat = Rect{desk->x1 + 2, cy, desk->x1 + 2, cy + (wide ? 1 : 0)};
    } else if (desk->x1 == in.x1 && width_of(*desk) == 2) {
      seat = Rect{desk->x0 - 2, cy, desk->x0 - 2, cy + (wide ? 1 : 0)};
    } else if (desk->y0 == in.y0) {
      seat = Rect{cx, desk->y1 + 2, cx + (wide ? 1 : 0), desk->y1 + 2};
    } else {
      seat = Rect{cx, desk->y0 - 2, cx + (wide ? 1 : 0), desk->y0 - 2};
    }
    placed += place_furniture(seat, 0);
    return placed;
  }

  /// A chair or the legs of a small desk: 1 x 1, 1 x 2 or 2 x 2 cells, anywhere in the room
  /// two cells from its walls.
  long long chair(const Rect& in) {
    Rng& rng = furniture_rng_;
    const double k = rng.uniform01();
    const int cw = k < 0.4 ? 1 : 2;
    const int ch = k < 0.7 ? 1 : 2;
    if (width_of(in) < cw + 4 || height_of(in) < ch + 4)
      return 0;
    const int x = static_cast<int>(rng.uniform_int(in.x0 + 2, in.x1 - 1 - cw));
    const int y = static_cast<int>(rng.uniform_int(in.y0 + 2, in.y1 - 1 - ch));
    return place_furniture(Rect{x, y, x + cw - 1, y + ch - 1}, 1);
  }

  /// A table with chairs around it: the four legs at its corners (or, one time in four, a solid
  /// top) and a chair every other cell on the ring one cell out, a fifth of them missing (the
  /// gaps people leave). Keeps three cells from the walls.
  long long table_group(const Rect& in, long long budget) {
    Rng& rng = furniture_rng_;
    const int max_w = width_of(in) - 8;
    const int max_h = height_of(in) - 8;
    if (max_w < 2 || max_h < 2)
      return 0;
    const int tw = static_cast<int>(rng.uniform_int(2, std::min(max_w, 14)));
    const int th = static_cast<int>(rng.uniform_int(2, std::min(max_h, 8)));
    const int x0 = static_cast<int>(rng.uniform_int(in.x0 + 4, in.x1 - 3 - tw));
    const int y0 = static_cast<int>(rng.uniform_int(in.y0 + 4, in.y1 - 3 - th));
    const Rect table{x0, y0, x0 + tw - 1, y0 + th - 1};
    if (!furniture_fits(grown(table, 1), 1))
      return 0;
    long long placed = 0;
    if (rng.bernoulli(0.25)) {
      placed += place_furniture(table, 0);
    } else {
      for (const Cell c : {Cell{table.x0, table.y0}, Cell{table.x1, table.y0},
                           Cell{table.x0, table.y1}, Cell{table.x1, table.y1}}) {
        placed += place_furniture(Rect{c.x, c.y, c.x, c.y}, 0);
      }
    }
    const Rect ring = grown(table, 1);
    const int phase = static_cast<int>(rng.uniform_int(0, 1));
    std::vector<Cell> seats;
    for (int x = table.x0 + phase; x <= table.x1; x += 2) {
      seats.push_back(Cell{x, ring.y0});
      seats.push_back(Cell{x, ring.y1});
    }
    for (int y = table.y0 + phase; y <= table.y1; y += 2) {
      seats.push_back(Cell{ring.x0, y});
      seats.push_back(Cell{ring.x1, y});
    }
    for (const Cell c : seats) {
      if (placed >= budget)
        break;
      if (rng.bernoulli(0.2))
        continue;
      placed += place_furniture(Rect{c.x, c.y, c.x, c.y}, 0);
    }
    return placed;
  }

  /// Open-plan desk rows along the hall's longer side, 4 to 6 cells apart: each row is a run of
  /// desk places (a 1 x 2 pair of chair legs every 3 or 4 cells, or one time in three a solid
  /// desk 4 to 8 cells long), with an aisle every few places.
  long long desk_rows(const Rect& in, long long budget) {
    Rng& rng = furniture_rng_;
    const bool along_x = width_of(in) >= height_of(in);
    const int span_lo = along_x ? in.x0 + 3 : in.y0 + 3;
    const int span_hi = along_x ? in.x1 - 3 : in.y1 - 3;
    const int across_lo = along_x ? in.y0 + 3 : in.x0 + 3;
    const int across_hi = along_x ? in.y1 - 3 : in.x1 - 3;
    const int gap = static_cast<int>(rng.uniform_int(4, 6));
    const bool solid = rng.bernoulli(1.0 / 3.0);
    long long placed = 0;
    for (int a = across_lo; a <= across_hi && placed < budget; a += gap) {
      int u = span_lo + static_cast<int>(rng.uniform_int(0, 2));
      int places = 0;
      while (u <= span_hi && placed < budget) {
        const int len = solid ? static_cast<int>(rng.uniform_int(4, 8)) : 2;
        if (u + len - 1 > span_hi)
          break;
        const Rect r = along_x ? Rect{u, a, u + len - 1, a} : Rect{a, u, a, u + len - 1};
        placed += place_furniture(r, solid ? 1 : 0);
        u += len + (solid ? 2 : static_cast<int>(rng.uniform_int(1, 2)));
        if (++places % 4 == 0)
          u += 3;  // an aisle across the rows
      }
    }
    return placed;
  }

  /// Lab shelves: parallel rows along the hall's longer side, one or two cells thick, 3 to 5
  /// cells of aisle between rows; each row is a run of shelves 6 to 20 cells long with cross
  /// aisles of 3 to 5 cells, aligned from row to row. A shelf keeps two cells from walls,
  /// partitions and pillars, so no aisle is closed at one end.
  long long shelf_rows(const Rect& in, long long budget) {
    Rng& rng = furniture_rng_;
    const bool along_x = width_of(in) >= height_of(in);
    const int span_lo = (along_x ? in.x0 : in.y0) + 3;
    const int span_hi = (along_x ? in.x1 : in.y1) - 3;
    const int across_lo = along_x ? in.y0 + 3 : in.x0 + 3;
    const int across_hi = along_x ? in.y1 - 3 : in.x1 - 3;
    if (span_hi - span_lo + 1 < 6)
      return 0;
    const int thick = rng.bernoulli(0.5) ? 1 : 2;
    const int aisle = static_cast<int>(rng.uniform_int(3, 5));
    std::vector<Segment> shelves;  // along the row, shared by every row
    for (int u = span_lo; u <= span_hi;) {
      const int length = static_cast<int>(rng.uniform_int(6, 20));
      const int hi = std::min(u + length - 1, span_hi);
      if (hi - u + 1 >= 4)
        shelves.push_back(Segment{u, hi});
      u = hi + 1 + static_cast<int>(rng.uniform_int(3, 5));
    }
    long long placed = 0;
    for (int a = across_lo; a + thick - 1 <= across_hi && placed < budget; a += thick + aisle) {
      for (const Segment& shelf : shelves) {
        const Rect r = along_x ? Rect{shelf.lo, a, shelf.hi, a + thick - 1}
                               : Rect{a, shelf.lo, a + thick - 1, shelf.hi};
        if (all_free(clipped(grown(r, 2), in)))
          placed += place_furniture(r, 1);
      }
    }
    return placed;
  }

  // ---- shared placement tests -------------------------------------------------------------

  bool all_free(const Rect& r) const {
    for (int y = r.y0; y <= r.y1; ++y) {
      for (int x = r.x0; x <= r.x1; ++x) {
        if (!map_.is_free(Cell{x, y}))
          return false;
      }
    }
    return true;
  }

  bool all_free_unreserved(const Rect& r) const {
    for (int y = r.y0; y <= r.y1; ++y) {
      for (int x = r.x0; x <= r.x1; ++x) {
        const Cell c{x, y};
        if (!map_.is_free(c) || reserved_[map_.index(c)] != 0)
          return false;
      }
    }
    return true;
  }

  /// Turns r into obstacle if the ring test allows it (see ring_stays_connected); otherwise
  /// leaves the map as it was. Precondition: r is free.
  bool place_if_connected(const Rect& r) {
    set_rect(r, Occupancy::kObstacle);
    if (!ring_stays_connected(r)) {
      set_rect(r, Occupancy::kFree);
      return false;
    }
    return true;
  }

  const FloorplanConfig& config_;
  Rng rng_;
  Rng furniture_rng_;  // its own stream: furnishing leaves the plan's draws untouched
  GridMap map_;
  std::vector<std::uint8_t> reserved_;  // corridors and door surroundings: no clutter
  std::vector<Region> blocks_;
  std::vector<BlockKind> kinds_;
  std::vector<std::uint8_t> lab_block_;  // mixed style: block draws the lab kind
  std::vector<Room> rooms_;
  std::vector<Rect> doors_;
  std::vector<Corridor> corridors_;
  long long notch_allowance_ = 0;         // outline cut area the block cuts left, cells
  std::vector<std::uint8_t> door_clear_;  // within three cells of a door: no furniture
  std::vector<std::uint8_t> furniture_;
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
  const int style_value = static_cast<int>(style);
  if (style_value < 0 || style_value > 2) {
    throw ConfigError("style", std::to_string(style_value), "must be office, lab or mixed");
  }
  require_share("hall_share", hall_share, 1.0);
  if (pillar_spacing_cells != 0 && (pillar_spacing_cells < 6 || pillar_spacing_cells > 40)) {
    throw ConfigError("pillar_spacing_cells", std::to_string(pillar_spacing_cells),
                      "must be 0 (no pillars) or in 6..40 cells");
  }
  require_share("irregular_room_share", irregular_room_share, 1.0);
  require_share("outline_cut_share", outline_cut_share, 0.6);
  require_range("wall_thickness_cells", wall_thickness_cells, 1, 2, "must be 1 or 2 cells");
  if (wall_thickness_cells == 2 && corridor_width_cells < 3) {
    throw ConfigError("corridor_width_cells", std::to_string(corridor_width_cells),
                      "must be >= 3 with wall_thickness_cells = 2 (a corridor loses a cell)");
  }
  if (!(furniture_share >= 0.01 && furniture_share <= 0.3)) {
    throw ConfigError("furniture_share", to_text(furniture_share), "must be in [0.01, 0.3]");
  }
}

const char* building_style_name(BuildingStyle style) {
  switch (style) {
    case BuildingStyle::kOffice:
      return "office";
    case BuildingStyle::kLab:
      return "lab";
    case BuildingStyle::kMixed:
      return "mixed";
  }
  return "unknown";
}

GridMap generate_floorplan(const FloorplanConfig& config, std::uint64_t seed) {
  config.validate();
  return FloorplanBuilder(config, seed).build();
}

FloorplanConfig random_floorplan_config(std::uint64_t seed, int min_side, int max_side) {
  require_sides(min_side, max_side);
  Rng rng(mix_seed(seed, {hash_string("magex.floorplan.size")}));
  FloorplanConfig config;
  config.width_cells = static_cast<int>(rng.uniform_int(min_side, max_side));
  config.height_cells = static_cast<int>(rng.uniform_int(min_side, max_side));
  return config;
}

namespace {

/// A side length for training: 80 % of draws in the common range [80, 200] cells (clipped to
/// [lo, hi]), the rest anywhere in [lo, hi].
int training_side(Rng& rng, int lo, int hi) {
  const int common_lo = std::clamp(80, lo, hi);
  const int common_hi = std::clamp(200, lo, hi);
  if (rng.bernoulli(0.8))
    return static_cast<int>(rng.uniform_int(common_lo, common_hi));
  return static_cast<int>(rng.uniform_int(lo, hi));
}

}  // namespace

FloorplanConfig random_training_floorplan(std::uint64_t seed, int min_side, int max_side) {
  require_sides(min_side, max_side);
  Rng rng(mix_seed(seed, {hash_string("magex.floorplan.training")}));
  FloorplanConfig c;
  c.width_cells = training_side(rng, min_side, max_side);
  // Redraw the height until the aspect ratio is at most 3.5 (the dataset's longest plans,
  // office_c and lab_b_scan, are about 3.4); a fixed number of tries, then the width itself.
  c.height_cells = c.width_cells;
  for (int attempt = 0; attempt < 16; ++attempt) {
    const int h = training_side(rng, min_side, max_side);
    if (2 * std::max(h, c.width_cells) <= 7 * std::min(h, c.width_cells)) {
      c.height_cells = h;
      break;
    }
  }
  const double style = rng.uniform01();
  c.style = style < 0.45 ? BuildingStyle::kOffice
                         : (style < 0.75 ? BuildingStyle::kLab : BuildingStyle::kMixed);
  const bool lab = c.style == BuildingStyle::kLab;
  // Drawn plans have walls about two cells thick at 0.3 m cells, raw scans one to two.
  c.wall_thickness_cells = rng.bernoulli(0.6) ? 2 : 1;
  const int corridor = static_cast<int>(lab ? rng.uniform_int(4, 6) : rng.uniform_int(3, 5));
  c.corridor_width_cells = corridor + (c.wall_thickness_cells - 1);
  const double door = rng.uniform01();
  c.door_width_cells = door < 0.15 ? 2 : (door < 0.85 ? 3 : 4);
  const int half = std::min(c.width_cells, c.height_cells) / 2;
  c.min_room_side_cells =
      std::min(half, static_cast<int>(lab ? rng.uniform_int(8, 14) : rng.uniform_int(8, 14)));
  c.max_room_side_cells =
      std::max(c.min_room_side_cells,
               static_cast<int>(lab ? rng.uniform_int(24, 44) : rng.uniform_int(20, 40)));
  c.door_width_cells = std::min(c.door_width_cells, c.min_room_side_cells);
  c.clutter_density = rng.uniform(0.0, 0.02);
  if (c.style == BuildingStyle::kOffice) {
    c.hall_share = rng.bernoulli(0.5) ? rng.uniform(0.05, 0.25) : 0.0;
  } else {
    c.hall_share = lab ? rng.uniform(0.4, 0.8) : rng.uniform(0.2, 0.5);
  }
  c.pillar_spacing_cells = (lab ? rng.bernoulli(0.6) : rng.bernoulli(0.2))
                               ? static_cast<int>(rng.uniform_int(8, 16))
                               : 0;
  c.irregular_room_share = rng.uniform(0.0, 0.35);
  c.outline_cut_share = rng.bernoulli(0.75) ? rng.uniform(0.15, 0.55) : 0.0;
  c.furnished = rng.bernoulli(0.5);
  c.furniture_share = rng.uniform(0.12, 0.26);
  return c;
}

}  // namespace magex::map
