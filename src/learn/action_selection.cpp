// SPDX-License-Identifier: MIT
#include "magex/learn/action_selection.hpp"

#include "magex/core/check.hpp"
#include "magex/plan/hungarian.hpp"

namespace magex::learn {

std::optional<int> masked_argmax(std::span<const float> q, std::span<const std::uint8_t> valid) {
  MAGEX_CHECK(valid.empty() || valid.size() == q.size());
  std::optional<int> best;
  for (std::size_t v = 0; v < q.size(); ++v) {
    if (!valid.empty() && valid[v] == 0) continue;
    if (!best || q[v] > q[static_cast<std::size_t>(*best)]) best = static_cast<int>(v);
  }
  return best;
}

std::optional<float> masked_max(std::span<const float> q, std::span<const std::uint8_t> valid) {
  const std::optional<int> best = masked_argmax(q, valid);
  if (!best) return std::nullopt;
  return q[static_cast<std::size_t>(*best)];
}

std::optional<int> epsilon_greedy(std::span<const float> q, std::span<const std::uint8_t> valid,
                                  double epsilon, Rng& rng) {
  MAGEX_CHECK(epsilon >= 0.0 && epsilon <= 1.0);
  const bool explore = rng.uniform01() < epsilon;
  if (!explore) return masked_argmax(q, valid);
  std::size_t count = q.size();
  if (!valid.empty()) {
    count = 0;
    for (std::uint8_t ok : valid) count += ok != 0 ? 1 : 0;
  }
  if (count == 0) return std::nullopt;
  std::size_t pick = rng.uniform_index(count);
  for (std::size_t v = 0; v < q.size(); ++v) {
    if (!valid.empty() && valid[v] == 0) continue;
    if (pick == 0) return static_cast<int>(v);
    --pick;
  }
  MAGEX_CHECK(false);
  return std::nullopt;
}

std::vector<int> max_q_assignment(std::span<const float> q, int rows, int n,
                                  std::span<const int> nodes) {
  MAGEX_CHECK(rows >= 0 && n >= 0 && q.size() == static_cast<std::size_t>(rows) * n);
  const int cols = static_cast<int>(nodes.size());
  std::vector<int> out(static_cast<std::size_t>(rows), -1);
  if (rows == 0 || cols == 0)
    return out;
  std::vector<double> cost(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols));
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      const int v = nodes[static_cast<std::size_t>(j)];
      MAGEX_CHECK(v >= 0 && v < n);
      cost[static_cast<std::size_t>(i) * cols + j] =
          -static_cast<double>(q[static_cast<std::size_t>(i) * n + v]);
    }
  }
  const plan::AssignmentSolution solution = plan::solve_assignment(cost, rows, cols);
  for (int i = 0; i < rows; ++i) {
    const int j = solution.row_to_col[static_cast<std::size_t>(i)];
    if (j >= 0)
      out[static_cast<std::size_t>(i)] = nodes[static_cast<std::size_t>(j)];
  }
  return out;
}

}  // namespace magex::learn
