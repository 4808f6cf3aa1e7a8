// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <vector>

#include "magex/graph/graph.hpp"

namespace magex::graph {

/// The normalised graph Laplacian L = I - D^-1/2 W D^-1/2, D_ii = sum_j W_ij (Chung 1997,
/// "Spectral graph theory"), as used by the Chebyshev graph convolution of Defferrard, Bresson and
/// Vandergheynst 2016 (NeurIPS, "Convolutional neural networks on graphs with fast localized
/// spectral filtering"). An isolated node (D_ii = 0) takes D^-1/2_ii = 0, so its row is that of
/// the identity (L_ii = 1). Symmetric; eigenvalues in [0, 2].
Eigen::SparseMatrix<double> normalized_laplacian(const Graph& graph);

/// The largest eigenvalue of a symmetric matrix. Graphs up to `dense_limit` nodes use Eigen's
/// SelfAdjointEigenSolver (exact to rounding); larger ones use Lanczos iteration with full
/// reorthogonalisation (converged to about 1e-10 relative). 0 for an empty matrix.
double largest_eigenvalue(const Eigen::SparseMatrix<double>& symmetric, int dense_limit = 600);

/// The scaled Laplacian L~ = 2 L / lambda_max - I, whose spectrum lies in [-1, 1].
/// Precondition: lambda_max > 0.
Eigen::SparseMatrix<double> scaled_laplacian(const Eigen::SparseMatrix<double>& laplacian,
                                             double lambda_max);

/// The Chebyshev basis T_0..T_{order-1} of a scaled Laplacian by the recursion T_0 = I,
/// T_1 = L~, T_k = 2 L~ T_{k-1} - T_{k-2}. Precondition: order >= 1. Fill-in grows with k (T_k
/// is nonzero within k hops), so for large graphs prefer chebyshev_apply.
std::vector<Eigen::SparseMatrix<double>> chebyshev_basis(const Eigen::SparseMatrix<double>& scaled,
                                                         int order);
/// The same basis as dense matrices.
std::vector<Eigen::MatrixXd> chebyshev_basis_dense(const Eigen::SparseMatrix<double>& scaled,
                                                   int order);
/// T_k X for k = 0..order-1 without forming T_k: X_0 = X, X_1 = L~ X, X_k = 2 L~ X_{k-1} - X_{k-2}.
/// Precondition: features.rows() == scaled.rows(), order >= 1. O(order * nnz * columns).
std::vector<Eigen::MatrixXd> chebyshev_apply(const Eigen::SparseMatrix<double>& scaled,
                                             const Eigen::MatrixXd& features, int order);

/// Everything the Chebyshev network needs for one graph.
struct SpectralGraph {
  Eigen::SparseMatrix<double> laplacian;         ///< L
  double lambda_max = 0.0;                       ///< largest eigenvalue of L
  Eigen::SparseMatrix<double> scaled_laplacian;  ///< L~ = 2L/lambda_max - I
};
/// L, lambda_max and L~ of a graph with at least one node.
SpectralGraph spectral_graph(const Graph& graph);

}  // namespace magex::graph
