// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "magex/core/rng.hpp"
#include "magex/learn/cheb_gcn.hpp"
#include "magex/learn/scaled_laplacian.hpp"

namespace magex::learn {

/// One agent's transition from one of its decisions to its next. Decisions are asynchronous, so
/// the discount is stored per transition: gamma^tau for a transition lasting tau time units, or
/// gamma per decision, as the trainer chooses.
struct Transition {
  std::shared_ptr<const ScaledLaplacian> graph;  ///< the shared immutable graph of s and s'
  FeatureMatrix state;       ///< node features of s, n x F
  int action = 0;            ///< chosen node, 0 <= action < n
  float reward = 0.0f;       ///< reward accumulated between the two decisions
  float discount = 0.0f;     ///< factor applied to the bootstrap value of s', in [0, 1]
  bool done = false;         ///< s' is terminal: no bootstrap
  FeatureMatrix next_state;  ///< node features of s', n x F
  /// Valid actions in s' (1 = may be chosen) for the masked max; empty = every node valid.
  std::vector<std::uint8_t> next_valid;
};

/// Experience replay memory (Lin 1992; Mnih et al. 2015): a fixed-capacity ring buffer of
/// transitions; once full, each push overwrites the oldest. Sampling is uniform with
/// replacement from a caller's magex::Rng, so a seed fixes the batches. Not thread-safe.
class ReplayBuffer {
 public:
  /// Precondition: capacity >= 1 (the learner's config validates it).
  explicit ReplayBuffer(std::size_t capacity);

  /// Stores a transition, overwriting the oldest when full. Precondition: graph set, feature
  /// shapes agree with the graph, action in range, next_valid empty or of size n.
  void push(Transition transition);
  /// Number of transitions held, at most capacity().
  std::size_t size() const { return items_.size(); }
  std::size_t capacity() const { return capacity_; }
  /// Transitions pushed since construction (including those since overwritten).
  std::uint64_t pushed() const { return pushed_; }
  /// The i-th held transition, 0 = oldest still held. Precondition: i < size().
  const Transition& at(std::size_t i) const;
  /// `count` transitions drawn uniformly with replacement into `out` (resized). Precondition:
  /// size() >= 1. Pointers stay valid until the slot is overwritten by a later push.
  void sample(std::size_t count, Rng& rng, std::vector<const Transition*>& out) const;

  /// Checkpoint access: the transitions in storage order (not age order), the slot the next push
  /// overwrites once full, and a restore from those that samples exactly as the original.
  std::span<const Transition> slots() const { return items_; }
  std::size_t next_slot() const { return next_; }
  /// Replaces the contents. Precondition: slots.size() <= capacity(), next < max(1, size).
  void restore(std::vector<Transition> slots, std::size_t next, std::uint64_t pushed);

 private:
  std::size_t capacity_;
  std::size_t next_ = 0;  ///< slot the next push writes once full
  std::uint64_t pushed_ = 0;
  std::vector<Transition> items_;
};

}  // namespace magex::learn
