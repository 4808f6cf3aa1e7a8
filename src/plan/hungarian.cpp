// SPDX-License-Identifier: MIT
#include "magex/plan/hungarian.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "magex/core/check.hpp"

namespace magex::plan {
namespace {

// Square-or-wide case, n <= m: every row gets a column. The classic potentials formulation:
// rows are added one at a time and a shortest augmenting path (Dijkstra on reduced costs, which
// the potentials keep non-negative) is found from the new row to a free column. Arrays are
// 1-based with column 0 as the virtual start, as in the usual presentation.
std::vector<int> solve_wide(std::span<const double> cost, int n, int m) {
  const double inf = std::numeric_limits<double>::infinity();
  const auto at = [&](int i, int j) {
    return cost[static_cast<std::size_t>(i - 1) * static_cast<std::size_t>(m) +
                static_cast<std::size_t>(j - 1)];
  };
  std::vector<double> u(static_cast<std::size_t>(n) + 1, 0.0);
  std::vector<double> v(static_cast<std::size_t>(m) + 1, 0.0);
  std::vector<int> p(static_cast<std::size_t>(m) + 1, 0);    // p[j]: row matched to column j
  std::vector<int> way(static_cast<std::size_t>(m) + 1, 0);  // previous column on the path
  std::vector<double> minv(static_cast<std::size_t>(m) + 1);
  std::vector<char> used(static_cast<std::size_t>(m) + 1);
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::fill(minv.begin(), minv.end(), inf);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[static_cast<std::size_t>(j0)] = 1;
      const int i0 = p[static_cast<std::size_t>(j0)];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        const auto sj = static_cast<std::size_t>(j);
        if (used[sj])
          continue;
        const double cur = at(i0, j) - u[static_cast<std::size_t>(i0)] - v[sj];
        if (cur < minv[sj]) {
          minv[sj] = cur;
          way[sj] = j0;
        }
        if (minv[sj] < delta) {  // strict: the lowest column wins ties
          delta = minv[sj];
          j1 = j;
        }
      }
      MAGEX_CHECK(j1 != 0);
      for (int j = 0; j <= m; ++j) {
        const auto sj = static_cast<std::size_t>(j);
        if (used[sj]) {
          u[static_cast<std::size_t>(p[sj])] += delta;
          v[sj] -= delta;
        } else {
          minv[sj] -= delta;
        }
      }
      j0 = j1;
    } while (p[static_cast<std::size_t>(j0)] != 0);
    do {  // augment along the path
      const int j1 = way[static_cast<std::size_t>(j0)];
      p[static_cast<std::size_t>(j0)] = p[static_cast<std::size_t>(j1)];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> row_to_col(static_cast<std::size_t>(n), -1);
  for (int j = 1; j <= m; ++j) {
    const int row = p[static_cast<std::size_t>(j)];
    if (row != 0)
      row_to_col[static_cast<std::size_t>(row - 1)] = j - 1;
  }
  return row_to_col;
}

}  // namespace

AssignmentSolution solve_assignment(std::span<const double> cost, int rows, int cols) {
  MAGEX_CHECK(rows >= 0 && cols >= 0);
  MAGEX_CHECK_EQ(cost.size(), static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols));
  for (double c : cost)
    MAGEX_CHECK(std::isfinite(c));
  AssignmentSolution solution;
  solution.row_to_col.assign(static_cast<std::size_t>(rows), -1);
  if (rows == 0 || cols == 0)
    return solution;
  if (rows <= cols) {
    solution.row_to_col = solve_wide(cost, rows, cols);
  } else {
    // More rows than columns: solve the transpose, in which every column gets a row.
    std::vector<double> transposed(cost.size());
    for (int i = 0; i < rows; ++i) {
      for (int j = 0; j < cols; ++j) {
        transposed[static_cast<std::size_t>(j) * static_cast<std::size_t>(rows) +
                   static_cast<std::size_t>(i)] =
            cost[static_cast<std::size_t>(i) * static_cast<std::size_t>(cols) +
                 static_cast<std::size_t>(j)];
      }
    }
    const std::vector<int> col_to_row = solve_wide(transposed, cols, rows);
    for (int j = 0; j < cols; ++j) {
      solution.row_to_col[static_cast<std::size_t>(col_to_row[static_cast<std::size_t>(j)])] = j;
    }
  }
  for (int i = 0; i < rows; ++i) {
    const int j = solution.row_to_col[static_cast<std::size_t>(i)];
    if (j >= 0) {
      solution.total_cost += cost[static_cast<std::size_t>(i) * static_cast<std::size_t>(cols) +
                                  static_cast<std::size_t>(j)];
    }
  }
  return solution;
}

}  // namespace magex::plan
