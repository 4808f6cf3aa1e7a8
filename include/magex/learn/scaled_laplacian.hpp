// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <span>
#include <vector>

namespace magex::learn {

/// A graph's scaled Laplacian L~ = 2 L / lambda_max - I in compressed sparse rows, the operator
/// of the Chebyshev graph convolution (Defferrard, Bresson and Vandergheynst 2016). Immutable once
/// built; share one instance (for example through std::shared_ptr<const ScaledLaplacian>) between
/// all the transitions and decisions made on the same graph. Thread-safe for concurrent reads.
/// `Scalar` is float for learning and double for gradient checks.
template <typename Scalar>
class BasicScaledLaplacian {
 public:
  /// An empty operator on zero nodes.
  BasicScaledLaplacian() = default;
  /// From any Eigen sparse matrix (the graph module's `scaled_laplacian`, say). Precondition:
  /// square and symmetric to within 1e-6 relative (checked): the network uses L~ = L~^T to read
  /// rows of T_k(L~) as columns. Explicit zeros are dropped.
  template <typename T, int Options>
  explicit BasicScaledLaplacian(const Eigen::SparseMatrix<T, Options>& scaled)
      : BasicScaledLaplacian(Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic>(
            scaled.template cast<double>())) {}
  /// From a dense matrix, with the same precondition.
  explicit BasicScaledLaplacian(const Eigen::MatrixXd& scaled);

  /// Number of nodes n.
  int nodes() const { return nodes_; }
  /// Number of stored nonzeros.
  int nonzeros() const { return static_cast<int>(values_.size()); }
  /// Row pointers (n + 1 entries), column indices and values of the CSR form.
  std::span<const int> row_starts() const { return row_starts_; }
  std::span<const int> columns() const { return columns_; }
  std::span<const Scalar> values() const { return values_; }
  /// The operator as a dense matrix (for tests and small graphs).
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> dense() const;
  /// The same operator in another scalar type.
  template <typename Other>
  BasicScaledLaplacian<Other> cast() const {
    return BasicScaledLaplacian<Other>(dense().template cast<double>());
  }

 private:
  int nodes_ = 0;
  std::vector<int> row_starts_{0};
  std::vector<int> columns_;
  std::vector<Scalar> values_;
};

/// The float operator used for learning and decisions.
using ScaledLaplacian = BasicScaledLaplacian<float>;

/// The scaled Laplacian of a symmetric non-negative weight matrix W with a zero diagonal: L = I -
/// D^-1/2 W D^-1/2 (an isolated node keeps L_ii = 1), lambda_max from a dense eigen-solver, and
/// L~ = 2 L / lambda_max - I. A small self-contained helper for tests, benchmarks and small graphs;
/// the graph module's `spectral_graph` is the reference for region graphs. O(n^3).
Eigen::MatrixXd scaled_laplacian_from_weights(const Eigen::MatrixXd& weights);

extern template class BasicScaledLaplacian<float>;
extern template class BasicScaledLaplacian<double>;

}  // namespace magex::learn
