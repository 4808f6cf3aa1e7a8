// SPDX-License-Identifier: MIT
#include "magex/plan/hungarian.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "magex/core/rng.hpp"

namespace magex::plan {
namespace {

struct Matrix {
  int rows = 0;
  int cols = 0;
  std::vector<double> cost;
  double at(int i, int j) const {
    return cost[static_cast<std::size_t>(i) * static_cast<std::size_t>(cols) +
                static_cast<std::size_t>(j)];
  }
};

Matrix random_matrix(int rows, int cols, Rng& rng, bool integer) {
  Matrix m{rows, cols, {}};
  for (int k = 0; k < rows * cols; ++k) {
    m.cost.push_back(integer ? static_cast<double>(rng.uniform_int(0, 4)) : rng.uniform(0, 100));
  }
  return m;
}

// Least total over every way of giving min(rows, cols) rows distinct columns, by enumeration.
double brute_force(const Matrix& m) {
  const int k = std::min(m.rows, m.cols);
  std::vector<char> col_used(static_cast<std::size_t>(m.cols), 0);
  std::vector<char> row_used(static_cast<std::size_t>(m.rows), 0);
  double best = std::numeric_limits<double>::infinity();
  // Pairs are made in increasing order of the smaller dimension's index.
  std::function<void(int, double)> go = [&](int depth, double sum) {
    if (depth == k) {
      best = std::min(best, sum);
      return;
    }
    if (m.rows <= m.cols) {
      for (int j = 0; j < m.cols; ++j) {
        if (col_used[static_cast<std::size_t>(j)])
          continue;
        col_used[static_cast<std::size_t>(j)] = 1;
        go(depth + 1, sum + m.at(depth, j));
        col_used[static_cast<std::size_t>(j)] = 0;
      }
    } else {
      for (int i = 0; i < m.rows; ++i) {
        if (row_used[static_cast<std::size_t>(i)])
          continue;
        row_used[static_cast<std::size_t>(i)] = 1;
        go(depth + 1, sum + m.at(i, depth));
        row_used[static_cast<std::size_t>(i)] = 0;
      }
    }
  };
  go(0, 0.0);
  return best;
}

// Repeatedly takes the cheapest entry whose row and column are both still free.
double greedy(const Matrix& m) {
  std::vector<char> row_used(static_cast<std::size_t>(m.rows), 0);
  std::vector<char> col_used(static_cast<std::size_t>(m.cols), 0);
  double sum = 0.0;
  for (int step = 0; step < std::min(m.rows, m.cols); ++step) {
    int bi = -1;
    int bj = -1;
    for (int i = 0; i < m.rows; ++i) {
      for (int j = 0; j < m.cols; ++j) {
        if (row_used[static_cast<std::size_t>(i)] || col_used[static_cast<std::size_t>(j)]) {
          continue;
        }
        if (bi < 0 || m.at(i, j) < m.at(bi, bj)) {
          bi = i;
          bj = j;
        }
      }
    }
    row_used[static_cast<std::size_t>(bi)] = 1;
    col_used[static_cast<std::size_t>(bj)] = 1;
    sum += m.at(bi, bj);
  }
  return sum;
}

// The solution is a valid assignment of min(rows, cols) pairs whose reported total is its sum.
void expect_valid(const Matrix& m, const AssignmentSolution& s) {
  ASSERT_EQ(s.row_to_col.size(), static_cast<std::size_t>(m.rows));
  std::vector<char> col_used(static_cast<std::size_t>(m.cols), 0);
  int assigned = 0;
  double sum = 0.0;
  for (int i = 0; i < m.rows; ++i) {
    const int j = s.row_to_col[static_cast<std::size_t>(i)];
    if (j < 0)
      continue;
    ASSERT_LT(j, m.cols);
    ASSERT_FALSE(col_used[static_cast<std::size_t>(j)]) << "column " << j << " used twice";
    col_used[static_cast<std::size_t>(j)] = 1;
    ++assigned;
    sum += m.at(i, j);
  }
  EXPECT_EQ(assigned, std::min(m.rows, m.cols));
  EXPECT_NEAR(s.total_cost, sum, 1e-9);
}

TEST(Hungarian, EqualsBruteForceOnRandomSquareMatrices) {
  for (int n = 1; n <= 7; ++n) {
    for (std::uint64_t seed = 0; seed < 25; ++seed) {
      Rng rng(mix_seed(1, {static_cast<std::uint64_t>(n), seed}));
      const Matrix m = random_matrix(n, n, rng, seed % 2 == 0);
      SCOPED_TRACE("n " + std::to_string(n) + ", seed " + std::to_string(seed));
      const AssignmentSolution s = solve_assignment(m.cost, n, n);
      expect_valid(m, s);
      EXPECT_NEAR(s.total_cost, brute_force(m), 1e-9);
    }
  }
}

TEST(Hungarian, EqualsBruteForceOnRandomRectangularMatrices) {
  for (int rows = 1; rows <= 7; ++rows) {
    for (int cols = 1; cols <= 7; ++cols) {
      for (std::uint64_t seed = 0; seed < 6; ++seed) {
        Rng rng(mix_seed(
            2, {static_cast<std::uint64_t>(rows), static_cast<std::uint64_t>(cols), seed}));
        const Matrix m = random_matrix(rows, cols, rng, seed % 3 == 0);
        SCOPED_TRACE(std::to_string(rows) + " x " + std::to_string(cols) + ", seed " +
                     std::to_string(seed));
        const AssignmentSolution s = solve_assignment(m.cost, rows, cols);
        expect_valid(m, s);
        EXPECT_NEAR(s.total_cost, brute_force(m), 1e-9);
      }
    }
  }
}

TEST(Hungarian, NeverWorseThanGreedy) {
  int strictly_better = 0;
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    Rng rng(mix_seed(3, {seed}));
    const int rows = static_cast<int>(rng.uniform_int(1, 7));
    const int cols = static_cast<int>(rng.uniform_int(1, 7));
    const Matrix m = random_matrix(rows, cols, rng, false);
    const AssignmentSolution s = solve_assignment(m.cost, rows, cols);
    const double g = greedy(m);
    EXPECT_LE(s.total_cost, g + 1e-9) << "seed " << seed;
    if (s.total_cost < g - 1e-9)
      ++strictly_better;
  }
  EXPECT_GT(strictly_better, 0);  // the comparison has teeth: greedy is often suboptimal
}

TEST(Hungarian, SolvesAKnownExample) {
  // The classic example where greedy (1 at (0,0)) is a trap: optimum 0->1, 1->0, 2->2 costs 6
  // (greedy takes 1 + 2 + 8 = 11).
  const std::vector<double> cost = {1, 2, 9,  //
                                    2, 8, 9,  //
                                    9, 9, 2};
  const AssignmentSolution s = solve_assignment(cost, 3, 3);
  EXPECT_EQ(s.row_to_col, (std::vector<int>{1, 0, 2}));
  EXPECT_DOUBLE_EQ(s.total_cost, 6.0);
}

TEST(Hungarian, LeavesOutTheRowsThatCostMostWhenRowsOutnumberColumns) {
  const std::vector<double> cost = {5, 4,  //
                                    1, 9,  //
                                    9, 1};
  const AssignmentSolution s = solve_assignment(cost, 3, 2);
  EXPECT_EQ(s.row_to_col, (std::vector<int>{-1, 0, 1}));
  EXPECT_DOUBLE_EQ(s.total_cost, 2.0);
}

TEST(Hungarian, HandlesEmptyMatrices) {
  EXPECT_TRUE(solve_assignment({}, 0, 0).row_to_col.empty());
  const AssignmentSolution s = solve_assignment({}, 3, 0);
  EXPECT_EQ(s.row_to_col, (std::vector<int>{-1, -1, -1}));
  EXPECT_EQ(s.total_cost, 0.0);
}

}  // namespace
}  // namespace magex::plan
