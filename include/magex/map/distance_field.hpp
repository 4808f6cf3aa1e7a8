// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <unordered_map>
#include <vector>

#include "magex/core/cell.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/map/motion_grid.hpp"

namespace magex::map {

/// Path distance used for cells that cannot be reached.
inline constexpr double kUnreachable = std::numeric_limits<double>::infinity();

/// sqrt(2), the length of a diagonal step.
inline constexpr double kSqrt2 = 1.41421356237309504880;

/// The exact length of a grid path: `straight` unit steps and `diagonal` sqrt(2) steps. Every
/// path distance of this module is such a count, and its double is always computed the same way
/// (value()), so equal lengths give bit-identical doubles whichever path they came from.
struct StepCount {
  std::int32_t straight = 0;
  std::int32_t diagonal = 0;
  double value() const {
    return static_cast<double>(straight) + static_cast<double>(diagonal) * kSqrt2;
  }
  friend constexpr bool operator==(const StepCount&, const StepCount&) = default;
};

/// Shortest 8-connected path lengths from one source cell to every cell (Dijkstra with exact
/// octile costs: 1 straight, sqrt(2) diagonal; a diagonal step needs both side cells free).
/// Value type, independent of the map once built; the path to any cell is recovered from the
/// distances alone (see path_to).
///
/// Storage is compact: free cells only (indexed by the map's shared free-cell ranks), 4 bytes a
/// cell (16-bit straight and diagonal step counts) whenever every count fits in 16 bits, else 8.
class DistanceField {
 public:
  /// Computes the field. Precondition: source is a free cell of `map`. O(cells).
  DistanceField(const GridMap& map, Cell source);
  /// The same, on a prebuilt motion grid (no per-call preparation). Precondition: source is a
  /// free cell of the grid's map.
  DistanceField(const MotionGrid& grid, Cell source);

  Cell source() const { return source_; }
  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t size() const {
    return static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  }
  /// Distance to a cell; kUnreachable for obstacles and cells off the source's component.
  double distance(Cell c) const {
    return distance(static_cast<std::size_t>(c.y) * static_cast<std::size_t>(width_) +
                    static_cast<std::size_t>(c.x));
  }
  double distance(std::size_t index) const {
    const std::uint32_t r = (*rank_)[index];
    if (r == MotionGrid::kNotFree)
      return kUnreachable;
    if (!wide_) [[likely]] {
      const std::uint32_t p = steps_[r];
      if (p == kNarrowNone)
        return kUnreachable;
      return static_cast<double>(p >> 16) + static_cast<double>(p & 0xFFFFu) * kSqrt2;
    }
    const std::uint32_t a = steps_[2 * static_cast<std::size_t>(r)];
    if (a == kWideNone)
      return kUnreachable;
    return static_cast<double>(a) +
           static_cast<double>(steps_[2 * static_cast<std::size_t>(r) + 1]) * kSqrt2;
  }
  bool reachable(Cell c) const { return distance(c) < kUnreachable; }
  bool reachable(std::size_t index) const { return distance(index) < kUnreachable; }
  /// The exact step counts to a cell; nullopt when it is unreachable.
  std::optional<StepCount> steps(std::size_t index) const;

  /// The shortest path from the source to `target`, both included, in walking order; empty when
  /// the target is unreachable. Deterministic and equal to the parent chain of a Dijkstra that
  /// settles cells in (distance, row-major index) order: each cell's predecessor is, among the
  /// neighbours one step nearer the source, the one settled first (a diagonal one before a
  /// straight one, since it is nearer; then the lowest row-major index).
  std::vector<Cell> path_to(Cell target) const;
  /// The same path walked the other way: from `target` to the source.
  std::vector<Cell> path_from(Cell target) const;
  /// The shortest path from `from` to the source, both included, in walking order, equal to
  /// DistanceField(map, from).path_to(source()) (that field's tie-breaking, not this one's), but
  /// found from this field by walking only the cells on shortest paths between the two (no
  /// search). Empty when `from` is unreachable.
  std::vector<Cell> path_to_source(Cell from) const;
  /// Every cell's distance, row-major (kUnreachable where unreachable). O(cells).
  std::vector<double> distances() const;
  /// Bytes held by the field.
  std::size_t memory_bytes() const { return steps_.size() * sizeof(std::uint32_t); }

 private:
  static constexpr std::uint32_t kNarrowNone = 0xFFFFFFFFu;
  static constexpr std::uint32_t kWideNone = 0xFFFFFFFFu;
  // The predecessor of reachable cell v on the source's path tree (-1 at the source).
  std::int64_t parent(std::size_t v) const;

  Cell source_;
  int width_ = 0;
  int height_ = 0;
  bool wide_ = false;
  // Per free cell (by rank): narrow, straight << 16 | diagonal; wide, straight then diagonal.
  std::vector<std::uint32_t> steps_;
  std::shared_ptr<const std::vector<std::uint32_t>> rank_;
};

/// Searches outwards from `source` in exactly DistanceField's order (Dijkstra, ties by row-major
/// index) and stops at the first cell for which `accept(index)` is true, which is therefore the
/// nearest accepted cell (ties: the first in row-major order). Returns the path from source to it,
/// both included, equal to DistanceField(map, source).path_to(it); empty when no reachable cell is
/// accepted. Precondition: source is free. Cost grows with the area searched, not the map, so it
/// beats a whole field when the answer is near. `accept` must be a pure predicate (it may be
/// called for cells in any order, more than once, and for cells beyond the answer at the same
/// distance). Uses a per-thread scratch buffer, so `accept` must not itself compute a
/// DistanceField or call nearest_path.
std::vector<Cell> nearest_path(const GridMap& map, Cell source,
                               const std::function<bool(std::size_t)>& accept);
/// The same on a prebuilt motion grid of the map.
std::vector<Cell> nearest_path(const MotionGrid& grid, Cell source,
                               const std::function<bool(std::size_t)>& accept);

/// The shortest path from `from` to `to` (both included), equal to
/// DistanceField(map, from).path_to(to), found by a search that stops at `to`; empty when `to`
/// is unreachable. Precondition: from is free.
std::vector<Cell> shortest_path(const GridMap& map, Cell from, Cell to);
std::vector<Cell> shortest_path(const MotionGrid& grid, Cell from, Cell to);

/// nearest_path with the accepted cells given as two byte masks on the grid's padded layout
/// (MotionGrid::padded): the nearest cell p with marks_a[p] == 0 and marks_b[p] == 0 (ties: the
/// first in row-major order), and the path to it, equal to DistanceField's. The form for a hot
/// caller (the simulator's nearest-undetected rule) that keeps such masks: no call per cell.
std::vector<Cell> nearest_unmarked_path(const MotionGrid& grid, Cell source,
                                        std::span<const std::uint8_t> marks_a,
                                        std::span<const std::uint8_t> marks_b);

/// Distance fields of one map shared by everything that runs on it: every episode, trial and
/// thread of a sweep, or every training episode on the map. A field is computed on first request
/// and kept while the store's byte budget allows (beyond it fields are computed and handed out
/// but not kept), so over a sweep it fills with the fields planners ask for again and again
/// (region centres, frequent agent cells). Fields are pure functions of (map, source), so what
/// is kept never changes a result. Thread-safe; the map must outlive the store.
class DistanceStore {
 public:
  /// The default budget: 512 MiB of fields (every field of a 130k-free-cell map at 4 bytes a
  /// free cell: all-pairs distances of the paper's maps fit several times over).
  static constexpr std::size_t kDefaultBudgetBytes = std::size_t{512} << 20;
  /// All stores of the process together keep at most this much (beyond it, fields are computed
  /// and handed out but not kept), whatever their own budgets.
  static constexpr std::size_t kProcessBudgetBytes = std::size_t{1536} << 20;
  explicit DistanceStore(const GridMap& map, std::size_t budget_bytes = kDefaultBudgetBytes);
  DistanceStore(const DistanceStore&) = delete;
  DistanceStore& operator=(const DistanceStore&) = delete;
  ~DistanceStore();

  const GridMap& map() const { return *map_; }
  const MotionGrid& motion() const { return motion_; }
  /// The field from `source`, stored or computed now (and stored while the budget allows;
  /// `kept`, when given, says whether the store holds it). Precondition: source is a free cell.
  std::shared_ptr<const DistanceField> field(Cell source, bool* kept = nullptr) const;
  /// The stored field from `source`, or null; never computes.
  std::shared_ptr<const DistanceField> find(Cell source) const;
  /// Computes and keeps the fields from `sources` (e.g. every region centre) now, even beyond
  /// the budget; free cells only.
  void keep(std::span<const Cell> sources) const;
  std::size_t stored() const;
  std::size_t stored_bytes() const;
  std::size_t budget_bytes() const { return budget_; }

 private:
  const GridMap* map_;
  MotionGrid motion_;
  std::size_t budget_;
  mutable std::mutex mutex_;
  mutable std::unordered_map<Cell, std::shared_ptr<const DistanceField>> fields_;
  mutable std::size_t bytes_ = 0;
};

/// One episode's view of path distances on a map: a bounded cache of distance fields keyed by
/// source cell (least recently used evicted), in front of the map's shared DistanceStore when it
/// has one (fields the store keeps are served from it, not copied here). Sized to the map: by
/// default it keeps as many fields as fit in 64 MiB (at least 8).
/// Copyable (copies share the fields). Not thread-safe: one per World or trial.
class DistanceCache {
 public:
  /// A cache of fields of `map` (which must outlive it), without a shared store. `capacity` is
  /// the most fields kept, 0 for the default sized to the map.
  explicit DistanceCache(const GridMap& map, std::size_t capacity = 0);
  /// A cache in front of `store` (fields the store holds are served from it).
  explicit DistanceCache(std::shared_ptr<const DistanceStore> store, std::size_t capacity = 0);

  /// The field from `source`, computed on first use. The reference is valid until the next call.
  const DistanceField& field(Cell source);
  /// Shared ownership of a field, valid for as long as the caller holds it.
  std::shared_ptr<const DistanceField> shared_field(Cell source);
  /// The field from `source` if it is cached here or in the store (and marks it recently used),
  /// else nullptr; never computes. The pointer is valid until the next call that may compute a
  /// field.
  const DistanceField* find(Cell source);
  /// Path distance between two free cells (symmetric); kUnreachable when not connected.
  double distance(Cell from, Cell to);
  const GridMap& map() const { return *map_; }
  /// The motion grid searches on this map use.
  const MotionGrid& motion() const;
  /// Fields this cache computed itself (not served by the store).
  std::size_t computed() const { return computed_; }
  std::size_t capacity() const { return capacity_; }
  const std::shared_ptr<const DistanceStore>& store() const { return store_; }

  /// Keeps a shortest path found by a search (nearest_path), so that whoever needs the path
  /// between its ends next (the simulator, when the target is handed out) takes it instead of
  /// searching again. Only the most recent few are kept. Precondition: the path equals
  /// shortest_path(map, path.front(), path.back()).
  void remember_path(std::vector<Cell> path);
  /// A remembered path from `from` to `to` (removed from the memo), or nullopt.
  std::optional<std::vector<Cell>> take_path(Cell from, Cell to);

 private:
  struct Slot {
    Cell source;
    std::shared_ptr<const DistanceField> field;
    std::uint64_t used = 0;
  };
  std::shared_ptr<const DistanceField> lookup(Cell source);
  std::shared_ptr<const DistanceField> compute(Cell source);

  const GridMap* map_;
  std::shared_ptr<const DistanceStore> store_;
  std::size_t capacity_;
  std::size_t computed_ = 0;
  std::uint64_t clock_ = 0;
  std::vector<Slot> slots_;
  std::unordered_map<Cell, std::size_t> index_;
  std::vector<std::vector<Cell>> paths_;
};

}  // namespace magex::map
