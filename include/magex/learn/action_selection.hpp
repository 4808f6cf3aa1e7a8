// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "magex/core/rng.hpp"

namespace magex::learn {

/// The node with the largest Q among the valid ones (valid[v] != 0), ties to the lowest index.
/// An empty `valid` means every node is valid. Empty when no node is valid or q is empty.
/// Precondition: valid empty or of q's size.
std::optional<int> masked_argmax(std::span<const float> q, std::span<const std::uint8_t> valid);

/// max_v Q(v) over the valid nodes; empty when none is valid.
std::optional<float> masked_max(std::span<const float> q, std::span<const std::uint8_t> valid);

/// Epsilon-greedy choice (Sutton and Barto 2018, section 2.2): with probability epsilon a
/// uniformly random valid node, otherwise masked_argmax. Draws from `rng` exactly once for the
/// coin and once more when exploring. Empty when no node is valid.
/// Precondition: 0 <= epsilon <= 1 (see EpsilonSchedule).
std::optional<int> epsilon_greedy(std::span<const float> q, std::span<const std::uint8_t> valid,
                                  double epsilon, Rng& rng);

/// The team decision: assigns each of `rows` agents a distinct one of `nodes` so that the sum of
/// their Q-values is largest (a linear assignment, plan::solve_assignment on -Q). `q` is
/// row-major rows x n: q[i n + v] = Q(s_i, v), read only at the listed nodes. Returns, per
/// agent, its node or -1 (only when there are more agents than nodes). Ties go as the solver
/// breaks them (deterministically).
std::vector<int> max_q_assignment(std::span<const float> q, int rows, int n,
                                  std::span<const int> nodes);

}  // namespace magex::learn
