// SPDX-License-Identifier: MIT
#pragma once

#include <span>
#include <vector>

namespace magex::plan {

/// An optimal assignment of rows to columns.
struct AssignmentSolution {
  /// Per row: its column, or -1 when the row is left out (only when rows > cols).
  std::vector<int> row_to_col;
  double total_cost = 0.0;  ///< sum of cost(row, row_to_col[row]) over assigned rows
};

/// Solves the rectangular linear assignment problem: assigns min(rows, cols) rows to distinct
/// columns so that the total cost is least (every row when rows <= cols, every column otherwise).
/// The Hungarian method (Kuhn 1955, "The Hungarian method for the assignment problem", Naval
/// Research Logistics Quarterly 2; Munkres 1957) in its shortest-augmenting-path form with row and
/// column potentials (as in Jonker and Volgenant 1987), O(r^2 c) for r = min(rows, cols) and
/// c = max(rows, cols). Ties are broken deterministically (the lowest column index first).
/// `cost` is row-major rows x cols; preconditions: every entry finite, rows, cols >= 0.
AssignmentSolution solve_assignment(std::span<const double> cost, int rows, int cols);

}  // namespace magex::plan
