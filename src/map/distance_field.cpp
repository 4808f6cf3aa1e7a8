// SPDX-License-Identifier: MIT
#include "magex/map/distance_field.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cstddef>
#include <limits>
#include <utility>

#include "magex/core/check.hpp"

namespace magex::map {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Per-cell search state on the padded grid. Between searches every distance is +infinity: a
// search resets the cells it touched (all of them were queued), so a relaxation is one load and
// one comparison, and a search costs what it visits.
struct Node {
  double d;               // = straight + diagonal * sqrt(2), +infinity when untouched
  std::int32_t straight;  // the exact step counts
  std::int32_t diagonal;
};

struct SearchScratch {
  std::vector<Node> nodes;
  // Cells reached by a straight step and by a diagonal step: two FIFO queues of padded indices,
  // each sized to the grid (a cell enters each at most once, see search()).
  std::vector<std::uint32_t> queue[2];
  std::size_t tail[2] = {0, 0};
  // Per touched cell: 1 when its distance was last set by a straight step, so that its entry in
  // the diagonal queue, if any, is stale. Written with every distance, never reset.
  std::vector<std::uint8_t> via_straight;
  std::uint32_t source = 0;

  void prepare(std::size_t n) {
    if (nodes.size() < n) {
      nodes.assign(n, Node{kInfinity, 0, 0});
      via_straight.assign(n, 0);
      queue[0].assign(n, 0);
      queue[1].assign(n, 0);
    }
    tail[0] = tail[1] = 0;
  }
  // Makes every touched cell untouched again.
  void reset() {
    nodes[source].d = kInfinity;
    for (int q = 0; q < 2; ++q) {
      for (std::size_t i = 0; i < tail[q]; ++i) {
        nodes[queue[q][i]].d = kInfinity;
      }
      tail[q] = 0;
    }
  }
};

SearchScratch& scratch() {
  thread_local SearchScratch s;
  return s;
}

// Resets the scratch when a search's results have been read (or an accept threw).
struct ResetOnExit {
  ~ResetOnExit() { scratch().reset(); }
};

constexpr std::uint32_t kNone = 0xFFFFFFFFu;

// Dijkstra (1959) on the 8-connected grid from padded cell `source`. With `kStops`, it returns
// the first cell in (distance, row-major index) order for which accept(padded index) holds, or
// kNone; without, it settles everything reachable. Results stay in scratch().nodes until the
// caller resets it (ResetOnExit).
//
// Every step costs 1 or sqrt(2), so the queue is two FIFO queues, one per step length: cells leave
// in nondecreasing distance, so the entries pushed by a straight (diagonal) step are in
// nondecreasing order too, and the smaller of the two heads is always the next cell (the
// two-queue form of Dial's 1969 bucket queue; Ahuja, Magnanti, Orlin 1993, section 4.6). That
// settles cells by distance alone, in O(cells), without the sorting a tie order would need; the
// tie order matters only for the answer of an accept search (resolved below among the cells of
// the answer's distance) and for paths, which are recovered from the distances by the settle-order
// rule (DistanceField::path_to).
//
// A cell enters each queue at most once, so the queues are plain arrays sized to the grid: the
// first neighbour to reach a cell is the first to leave (distance d); a later one leaves at d' >=
// d, so it improves the cell only by a straight step after a diagonal one (d' + 1 < d + sqrt 2),
// and nothing improves it after that.
//
// Distances are kept exactly as a count of straight and diagonal steps, a + b sqrt(2); the double
// key is recomputed from the counts rather than accumulated, so equal path lengths give
// bit-identical distances whichever way they were reached (and distance(a, b) == distance(b, a)).
// Different lengths differ by at least 1 / (3 (|a| + |b|)) (a Pell-equation bound), far above
// double rounding for any map that fits in memory, so the double order is the exact order.
template <bool kStops, typename Accept>
std::uint32_t search(const MotionGrid& grid, std::uint32_t source, Accept&& accept) {
  SearchScratch& s = scratch();
  s.prepare(grid.padded_size());
  s.source = source;
  Node* const nodes = s.nodes.data();
  std::uint8_t* const via_straight = s.via_straight.data();
  const std::uint8_t* const moves = grid.moves_data();
  std::int32_t off[8];
  for (int k = 0; k < 8; ++k)
    off[k] = grid.offset(k);
  std::uint32_t* const straight = s.queue[0].data();
  std::uint32_t* const diagonal = s.queue[1].data();
  std::size_t hs = 0;
  std::size_t ts = 0;
  std::size_t hd = 0;
  std::size_t td = 0;
  nodes[source] = Node{0.0, 0, 0};
  straight[ts++] = source;
  std::uint32_t found = kNone;
  double found_key = 0.0;
  while (true) {
    std::uint32_t u;
    // A queue's head key is read from its cell: exact for every straight entry and for a live
    // diagonal one. A stale diagonal entry (its cell since improved by a straight step) shows
    // the improved, smaller distance, so it may leave early, never holding back a live entry;
    // it is skipped.
    if (hs < ts) {
      if (hd < td && nodes[diagonal[hd]].d < nodes[straight[hs]].d) {
        u = diagonal[hd++];
        if (via_straight[u] != 0)
          continue;
      } else {
        u = straight[hs++];
      }
    } else if (hd < td) {
      u = diagonal[hd++];
      if (via_straight[u] != 0)
        continue;
    } else {
      break;
    }
    const Node nu = nodes[u];
    if constexpr (kStops) {
      if (found != kNone) {
        // Every cell at the answer's distance leaves before any farther one: the first in
        // row-major order among the accepted ones is the answer.
        if (nu.d > found_key)
          break;
        if (u < found && accept(u))
          found = u;
        continue;
      }
      if (accept(u)) {
        found = u;
        found_key = nu.d;
        continue;
      }
    }
    const unsigned mv = moves[u];
    const double b_part = static_cast<double>(nu.diagonal) * kSqrt2;
    const std::int32_t a1 = nu.straight + 1;
    const std::int32_t b1 = nu.diagonal + 1;
    const double ds = static_cast<double>(a1) + b_part;
    const double dd = static_cast<double>(nu.straight) + static_cast<double>(b1) * kSqrt2;
    const auto relax_straight = [&](int k) {
      const std::uint32_t v = u + static_cast<std::uint32_t>(off[k]);
      if (ds < nodes[v].d) {
        nodes[v] = Node{ds, a1, nu.diagonal};
        via_straight[v] = 1;
        straight[ts++] = v;
      }
    };
    const auto relax_diagonal = [&](int k) {
      const std::uint32_t v = u + static_cast<std::uint32_t>(off[k]);
      if (dd < nodes[v].d) {
        nodes[v] = Node{dd, nu.straight, b1};
        via_straight[v] = 0;
        diagonal[td++] = v;
      }
    };
    if (mv == 0xFFu) {  // every move legal, as inside rooms: no tests
      for (int k = 0; k < 4; ++k)
        relax_straight(k);
      for (int k = 4; k < 8; ++k)
        relax_diagonal(k);
      continue;
    }
    for (unsigned bits = mv & 0x0Fu; bits != 0; bits &= bits - 1)
      relax_straight(std::countr_zero(bits));
    for (unsigned bits = mv >> 4; bits != 0; bits &= bits - 1)
      relax_diagonal(4 + std::countr_zero(bits));
  }
  s.tail[0] = ts;
  s.tail[1] = td;
  return found;
}

// The predecessor of settled padded cell v in the scratch's search tree: among the neighbours u
// with a legal step u -> v whose exact count plus the step equals v's, the one a Dijkstra
// settling in (distance, row-major index) order settles first, i.e. the first to reach v's final
// distance and so its parent: a diagonal predecessor (distance d - sqrt 2) before a straight one
// (d - 1), then the lowest index. Legality is symmetric, so v's own moves name the candidates.
// A touched neighbour whose tentative count fits is final (its count can only be the true one).
std::uint32_t scratch_parent(const MotionGrid& grid, std::uint32_t v) {
  const SearchScratch& s = scratch();
  const Node nv = s.nodes[v];
  const unsigned mv = grid.moves(v);
  std::uint32_t best = kNone;
  for (int pass = 0; pass < 2 && best == kNone; ++pass) {
    const int k0 = pass == 0 ? 4 : 0;  // diagonals first
    for (int k = k0; k < k0 + 4; ++k) {
      if ((mv & (1u << k)) == 0)
        continue;
      const std::uint32_t u = v + static_cast<std::uint32_t>(grid.offset(k));
      const Node& nu = s.nodes[u];
      if (!(nu.d < kInfinity))
        continue;
      const bool fits = k < 4 ? nu.straight + 1 == nv.straight && nu.diagonal == nv.diagonal
                              : nu.straight == nv.straight && nu.diagonal + 1 == nv.diagonal;
      if (fits && u < best)
        best = u;
    }
  }
  return best;
}

std::vector<Cell> scratch_path(const MotionGrid& grid, std::uint32_t source, std::uint32_t found) {
  std::vector<Cell> path;
  if (found == kNone)
    return path;
  for (std::uint32_t v = found;; v = scratch_parent(grid, v)) {
    MAGEX_CHECK(v != kNone);
    path.push_back(grid.cell(v));
    if (v == source)
      break;
  }
  std::reverse(path.begin(), path.end());
  return path;
}

// `accept` takes a padded index.
template <typename Accept>
std::vector<Cell> nearest_on_padded(const MotionGrid& grid, Cell source, Accept&& accept) {
  const std::uint32_t src = grid.padded(source);
  MAGEX_CHECK(grid.is_free(src));
  const ResetOnExit reset;
  const std::uint32_t found = search<true>(grid, src, accept);
  return scratch_path(grid, src, found);
}

// `accept` takes a map index.
template <typename Accept>
std::vector<Cell> nearest_on(const MotionGrid& grid, Cell source, Accept&& accept) {
  return nearest_on_padded(grid, source, [&](std::uint32_t p) { return accept(grid.unpadded(p)); });
}

// Per-thread stamps over map cells, for walks over a field (path_to_source).
struct MarkScratch {
  std::vector<std::uint32_t> stamp;
  std::uint32_t generation = 0;
  std::uint32_t prepare(std::size_t n) {
    if (stamp.size() < n) {
      stamp.assign(n, 0);
      generation = 0;
    }
    if (++generation == 0) {
      std::fill(stamp.begin(), stamp.end(), 0u);
      generation = 1;
    }
    return generation;
  }
};

MarkScratch& marks() {
  thread_local MarkScratch m;
  return m;
}

constexpr int kDx[8] = {1, -1, 0, 0, 1, -1, 1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, 1, -1, -1};

}  // namespace

DistanceField::DistanceField(const GridMap& map, Cell source)
    : DistanceField(cached_motion_grid(map), source) {}

DistanceField::DistanceField(const MotionGrid& grid, Cell source)
    : source_(source), width_(grid.width()), height_(grid.height()) {
  const std::uint32_t src = grid.padded(source);
  MAGEX_CHECK(source.x >= 0 && source.y >= 0 && source.x < width_ && source.y < height_);
  MAGEX_CHECK(grid.is_free(src));
  const ResetOnExit reset;
  search<false>(grid, src, [](std::size_t) { return false; });
  const Node* nodes = scratch().nodes.data();
  rank_ = grid.free_rank();
  const std::size_t n = grid.num_free();
  // Narrow storage unless some count needs more than 16 bits (then the field is rebuilt wide).
  steps_.assign(n, kNarrowNone);
  std::int32_t most = 0;
  for (int y = 0; y < height_; ++y) {
    const Node* row = nodes + grid.padded(Cell{0, y});
    const std::uint32_t* rank = rank_->data() + static_cast<std::size_t>(y) * width_;
    for (int x = 0; x < width_; ++x) {
      if (rank[x] == MotionGrid::kNotFree || !(row[x].d < kInfinity))
        continue;
      most = std::max({most, row[x].straight, row[x].diagonal});
      steps_[rank[x]] = static_cast<std::uint32_t>(row[x].straight) << 16 |
                        (static_cast<std::uint32_t>(row[x].diagonal) & 0xFFFFu);
    }
  }
  if (most < 0xFFFF)
    return;
  wide_ = true;
  steps_.assign(2 * n, kWideNone);
  for (int y = 0; y < height_; ++y) {
    const Node* row = nodes + grid.padded(Cell{0, y});
    const std::uint32_t* rank = rank_->data() + static_cast<std::size_t>(y) * width_;
    for (int x = 0; x < width_; ++x) {
      if (rank[x] == MotionGrid::kNotFree || !(row[x].d < kInfinity))
        continue;
      steps_[2 * static_cast<std::size_t>(rank[x])] = static_cast<std::uint32_t>(row[x].straight);
      steps_[2 * static_cast<std::size_t>(rank[x]) + 1] =
          static_cast<std::uint32_t>(row[x].diagonal);
    }
  }
}

std::optional<StepCount> DistanceField::steps(std::size_t index) const {
  const std::size_t r = (*rank_)[index];
  if (r == MotionGrid::kNotFree)
    return std::nullopt;
  if (!wide_) {
    const std::uint32_t p = steps_[r];
    if (p == kNarrowNone)
      return std::nullopt;
    return StepCount{static_cast<std::int32_t>(p >> 16), static_cast<std::int32_t>(p & 0xFFFFu)};
  }
  const std::uint32_t a = steps_[2 * r];
  if (a == kWideNone)
    return std::nullopt;
  return StepCount{static_cast<std::int32_t>(a), static_cast<std::int32_t>(steps_[2 * r + 1])};
}

std::vector<double> DistanceField::distances() const {
  std::vector<double> out(size());
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = distance(i);
  return out;
}

// Reachable cells of the field are free and in the source's component, and a free cell beside a
// reachable one is reachable too, so a step between two reachable cells is legal exactly when
// (for a diagonal) both cells it passes beside are reachable: the field alone decides legality.
std::int64_t DistanceField::parent(std::size_t v) const {
  const std::optional<StepCount> sv = steps(v);
  MAGEX_CHECK(sv.has_value());
  if (sv->straight == 0 && sv->diagonal == 0)
    return -1;
  const int x = static_cast<int>(v % static_cast<std::size_t>(width_));
  const int y = static_cast<int>(v / static_cast<std::size_t>(width_));
  const auto at = [&](int cx, int cy) -> std::optional<StepCount> {
    if (cx < 0 || cy < 0 || cx >= width_ || cy >= height_)
      return std::nullopt;
    return steps(static_cast<std::size_t>(cy) * static_cast<std::size_t>(width_) +
                 static_cast<std::size_t>(cx));
  };
  std::int64_t best = -1;
  for (int pass = 0; pass < 2 && best < 0; ++pass) {
    const int k0 = pass == 0 ? 4 : 0;  // diagonal predecessors first (see path_to)
    for (int k = k0; k < k0 + 4; ++k) {
      const int ux = x + kDx[k];
      const int uy = y + kDy[k];
      const std::optional<StepCount> su = at(ux, uy);
      if (!su)
        continue;
      if (k >= 4 && (!at(ux, y) || !at(x, uy)))
        continue;  // would cut a corner
      const bool fits = k < 4 ? su->straight + 1 == sv->straight && su->diagonal == sv->diagonal
                              : su->straight == sv->straight && su->diagonal + 1 == sv->diagonal;
      const std::int64_t u = static_cast<std::int64_t>(uy) * width_ + ux;
      if (fits && (best < 0 || u < best))
        best = u;
    }
  }
  MAGEX_CHECK(best >= 0);
  return best;
}

std::vector<Cell> DistanceField::path_from(Cell target) const {
  std::vector<Cell> path;
  if (target.x < 0 || target.y < 0 || target.x >= width_ || target.y >= height_ ||
      !reachable(target))
    return path;
  for (std::int64_t i = static_cast<std::int64_t>(target.y) * width_ + target.x; i >= 0;
       i = parent(static_cast<std::size_t>(i))) {
    path.push_back({static_cast<int>(i % width_), static_cast<int>(i / width_)});
  }
  return path;
}

std::vector<Cell> DistanceField::path_to(Cell target) const {
  std::vector<Cell> path = path_from(target);
  std::reverse(path.begin(), path.end());
  return path;
}

// The cells on shortest paths between `from` and the source t are those reached from `from` by
// steps that each bring t exactly one step length nearer (a cell x on such a path has
// d(from, x) = D - d(t, x), D = d(from, t)). The field from `from` would give every one of them
// the predecessor it settles first among its neighbours u on those paths with
// d(from, u) + step = d(from, x), i.e. d(t, u) = d(t, x) + step: a diagonal one first (nearest
// to `from`), then the lowest index. So the walk from t back to `from` needs only this field and
// the marked cells.
std::vector<Cell> DistanceField::path_to_source(Cell from) const {
  std::vector<Cell> path;
  if (from.x < 0 || from.y < 0 || from.x >= width_ || from.y >= height_ || !reachable(from))
    return path;
  const auto index = [&](int x, int y) {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(x);
  };
  const auto at = [&](int x, int y) -> std::optional<StepCount> {
    if (x < 0 || y < 0 || x >= width_ || y >= height_)
      return std::nullopt;
    return steps(index(x, y));
  };
  const auto one_step_nearer = [&](int k, const StepCount& far, const StepCount& near) {
    return k < 4 ? near.straight + 1 == far.straight && near.diagonal == far.diagonal
                 : near.straight == far.straight && near.diagonal + 1 == far.diagonal;
  };
  MarkScratch& m = marks();
  const std::uint32_t gen = m.prepare(size());
  std::vector<std::size_t> stack{index(from.x, from.y)};
  m.stamp[stack.back()] = gen;
  while (!stack.empty()) {
    const std::size_t c = stack.back();
    stack.pop_back();
    const int x = static_cast<int>(c % static_cast<std::size_t>(width_));
    const int y = static_cast<int>(c / static_cast<std::size_t>(width_));
    const StepCount sc = *steps(c);
    for (int k = 0; k < 8; ++k) {
      const int nx = x + kDx[k];
      const int ny = y + kDy[k];
      const std::optional<StepCount> sn = at(nx, ny);
      if (!sn || !one_step_nearer(k, sc, *sn))
        continue;
      if (k >= 4 && (!at(nx, y) || !at(x, ny)))
        continue;
      const std::size_t n = index(nx, ny);
      if (m.stamp[n] != gen) {
        m.stamp[n] = gen;
        stack.push_back(n);
      }
    }
  }
  const std::size_t start = index(from.x, from.y);
  std::size_t v = index(source_.x, source_.y);
  MAGEX_CHECK(m.stamp[v] == gen);
  path.push_back(source_);
  while (v != start) {
    const int x = static_cast<int>(v % static_cast<std::size_t>(width_));
    const int y = static_cast<int>(v / static_cast<std::size_t>(width_));
    const StepCount sv = *steps(v);
    std::size_t best = size();
    for (int pass = 0; pass < 2 && best == size(); ++pass) {
      const int k0 = pass == 0 ? 4 : 0;
      for (int k = k0; k < k0 + 4; ++k) {
        const int ux = x + kDx[k];
        const int uy = y + kDy[k];
        if (ux < 0 || uy < 0 || ux >= width_ || uy >= height_)
          continue;
        const std::size_t u = index(ux, uy);
        if (m.stamp[u] != gen)
          continue;
        if (k >= 4 && (!at(ux, y) || !at(x, uy)))
          continue;
        // u is nearer `from`, so farther from the source: v is one step nearer than u.
        if (one_step_nearer(k, *steps(u), sv) && u < best)
          best = u;
      }
    }
    MAGEX_CHECK(best < size());
    v = best;
    path.push_back({static_cast<int>(v % static_cast<std::size_t>(width_)),
                    static_cast<int>(v / static_cast<std::size_t>(width_))});
  }
  std::reverse(path.begin(), path.end());
  return path;
}

std::vector<Cell> nearest_path(const GridMap& map, Cell source,
                               const std::function<bool(std::size_t)>& accept) {
  MAGEX_CHECK(map.is_free(source));
  return nearest_on(cached_motion_grid(map), source, accept);
}

std::vector<Cell> nearest_path(const MotionGrid& grid, Cell source,
                               const std::function<bool(std::size_t)>& accept) {
  return nearest_on(grid, source, accept);
}

std::vector<Cell> shortest_path(const GridMap& map, Cell from, Cell to) {
  if (!map.is_free(to))
    return {};
  MAGEX_CHECK(map.is_free(from));
  return shortest_path(cached_motion_grid(map), from, to);
}

std::vector<Cell> shortest_path(const MotionGrid& grid, Cell from, Cell to) {
  if (to.x < 0 || to.y < 0 || to.x >= grid.width() || to.y >= grid.height() ||
      !grid.is_free(grid.padded(to)))
    return {};
  const std::uint32_t goal = grid.padded(to);
  return nearest_on_padded(grid, from, [goal](std::uint32_t p) { return p == goal; });
}

namespace {

// Bytes kept by every store of the process.
std::atomic<std::size_t> g_kept_bytes{0};

// Reserves `bytes` of the process budget; false when it would be exceeded.
bool reserve_process_bytes(std::size_t bytes) {
  std::size_t kept = g_kept_bytes.load();
  do {
    if (kept + bytes > DistanceStore::kProcessBudgetBytes)
      return false;
  } while (!g_kept_bytes.compare_exchange_weak(kept, kept + bytes));
  return true;
}

}  // namespace

std::vector<Cell> nearest_unmarked_path(const MotionGrid& grid, Cell source,
                                        std::span<const std::uint8_t> marks_a,
                                        std::span<const std::uint8_t> marks_b) {
  MAGEX_CHECK(marks_a.size() == grid.padded_size() && marks_b.size() == grid.padded_size());
  const std::uint8_t* a = marks_a.data();
  const std::uint8_t* b = marks_b.data();
  return nearest_on_padded(grid, source, [a, b](std::uint32_t p) { return (a[p] | b[p]) == 0; });
}

DistanceStore::DistanceStore(const GridMap& map, std::size_t budget_bytes)
    : map_(&map), motion_(map), budget_(budget_bytes) {}

DistanceStore::~DistanceStore() {
  g_kept_bytes -= bytes_;
}

std::shared_ptr<const DistanceField> DistanceStore::find(Cell source) const {
  std::lock_guard lock(mutex_);
  const auto it = fields_.find(source);
  return it == fields_.end() ? nullptr : it->second;
}

std::shared_ptr<const DistanceField> DistanceStore::field(Cell source, bool* kept) const {
  if (kept != nullptr)
    *kept = true;
  if (auto found = find(source))
    return found;
  // Computed outside the lock; should another thread store the same field meanwhile, its copy is
  // the one kept (the two are equal).
  auto computed = std::make_shared<const DistanceField>(motion_, source);
  std::lock_guard lock(mutex_);
  if (const auto it = fields_.find(source); it != fields_.end())
    return it->second;
  if (bytes_ + computed->memory_bytes() <= budget_ &&
      reserve_process_bytes(computed->memory_bytes())) {
    bytes_ += computed->memory_bytes();
    fields_.emplace(source, computed);
  } else if (kept != nullptr) {
    *kept = false;
  }
  return computed;
}

void DistanceStore::keep(std::span<const Cell> sources) const {
  for (const Cell c : sources) {
    if (!map_->is_free(c) || find(c) != nullptr)
      continue;
    auto computed = std::make_shared<const DistanceField>(motion_, c);
    std::lock_guard lock(mutex_);
    if (fields_.emplace(c, computed).second) {
      bytes_ += computed->memory_bytes();
      g_kept_bytes += computed->memory_bytes();  // kept whatever the budgets
    }
  }
}

std::size_t DistanceStore::stored() const {
  std::lock_guard lock(mutex_);
  return fields_.size();
}

std::size_t DistanceStore::stored_bytes() const {
  std::lock_guard lock(mutex_);
  return bytes_;
}

namespace {

// Fields kept by one cache by default: as many as fit in 64 MiB, at least 8.
std::size_t default_capacity(std::size_t free_cells) {
  constexpr std::size_t kBudgetBytes = std::size_t{64} << 20;
  const std::size_t per_field = std::max<std::size_t>(free_cells * 4, 1);
  return std::max<std::size_t>(kBudgetBytes / per_field, 8);
}

constexpr std::size_t kRememberedPaths = 16;

}  // namespace

DistanceCache::DistanceCache(const GridMap& map, std::size_t capacity)
    : map_(&map), capacity_(capacity > 0 ? capacity : default_capacity(map.count_free())) {}

DistanceCache::DistanceCache(std::shared_ptr<const DistanceStore> store, std::size_t capacity)
    : map_(&store->map()),
      store_(std::move(store)),
      capacity_(capacity > 0 ? capacity : default_capacity(store_->motion().num_free())) {}

const MotionGrid& DistanceCache::motion() const {
  return store_ != nullptr ? store_->motion() : cached_motion_grid(*map_);
}

std::shared_ptr<const DistanceField> DistanceCache::lookup(Cell source) {
  if (const auto it = index_.find(source); it != index_.end()) {
    Slot& slot = slots_[it->second];
    slot.used = ++clock_;
    return slot.field;
  }
  return nullptr;
}

std::shared_ptr<const DistanceField> DistanceCache::compute(Cell source) {
  std::shared_ptr<const DistanceField> field;
  if (store_ != nullptr) {
    bool kept = false;
    field = store_->field(source, &kept);
    if (kept)
      return field;  // the store keeps it: nothing to hold here
  } else {
    field = std::make_shared<const DistanceField>(*map_, source);
    ++computed_;
  }
  if (slots_.size() < capacity_) {
    index_.emplace(source, slots_.size());
    slots_.push_back({source, field, ++clock_});
    return field;
  }
  std::size_t oldest = 0;
  for (std::size_t k = 1; k < slots_.size(); ++k) {
    if (slots_[k].used < slots_[oldest].used)
      oldest = k;
  }
  index_.erase(slots_[oldest].source);
  slots_[oldest] = {source, field, ++clock_};
  index_.emplace(source, oldest);
  return field;
}

std::shared_ptr<const DistanceField> DistanceCache::shared_field(Cell source) {
  if (auto field = lookup(source))
    return field;
  return compute(source);
}

const DistanceField& DistanceCache::field(Cell source) {
  return *shared_field(source);
}

const DistanceField* DistanceCache::find(Cell source) {
  if (auto field = lookup(source))
    return field.get();
  if (store_ != nullptr) {
    if (auto field = store_->find(source))
      return field.get();  // the store keeps it alive
  }
  return nullptr;
}

double DistanceCache::distance(Cell from, Cell to) {
  // Reuse whichever end already has a field; the exact step counts make both directions equal.
  if (index_.find(from) == index_.end()) {
    if (const DistanceField* f = find(to))
      return f->distance(from);
  }
  return field(from).distance(to);
}

void DistanceCache::remember_path(std::vector<Cell> path) {
  if (path.empty())
    return;
  if (paths_.size() >= kRememberedPaths)
    paths_.erase(paths_.begin());
  paths_.push_back(std::move(path));
}

std::optional<std::vector<Cell>> DistanceCache::take_path(Cell from, Cell to) {
  for (auto it = paths_.begin(); it != paths_.end(); ++it) {
    if (it->front() == from && it->back() == to) {
      std::vector<Cell> path = std::move(*it);
      paths_.erase(it);
      return path;
    }
  }
  return std::nullopt;
}

}  // namespace magex::map
