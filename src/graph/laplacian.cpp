// SPDX-License-Identifier: MIT
#include "magex/graph/laplacian.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "magex/core/check.hpp"

namespace magex::graph {

Eigen::SparseMatrix<double> normalized_laplacian(const Graph& graph) {
  const int n = graph.num_nodes();
  std::vector<double> inv_sqrt_degree(static_cast<std::size_t>(n), 0.0);
  for (int u = 0; u < n; ++u) {
    const double d = graph.degree(u);
    // An isolated node (or one whose edges all weigh 0) has no D^-1/2; 0 keeps its row identity.
    if (d > 0.0) inv_sqrt_degree[static_cast<std::size_t>(u)] = 1.0 / std::sqrt(d);
  }
  std::vector<Eigen::Triplet<double>> triplets;
  for (int u = 0; u < n; ++u) {
    triplets.emplace_back(u, u, 1.0);
    for (const Neighbour& nb : graph.neighbours(u)) {
      const double value = nb.weight * inv_sqrt_degree[static_cast<std::size_t>(u)] *
                           inv_sqrt_degree[static_cast<std::size_t>(nb.node)];
      if (value != 0.0) triplets.emplace_back(u, nb.node, -value);
    }
  }
  Eigen::SparseMatrix<double> l(n, n);
  l.setFromTriplets(triplets.begin(), triplets.end());
  return l;
}

namespace {

// Lanczos with full reorthogonalisation from a fixed start vector (no randomness, so the result
// is reproducible). Returns the largest Ritz value once it has settled.
double lanczos_largest(const Eigen::SparseMatrix<double>& a) {
  const Eigen::Index n = a.rows();
  const int max_steps = static_cast<int>(std::min<Eigen::Index>(n, 400));
  Eigen::MatrixXd basis(n, max_steps);
  std::vector<double> alpha;
  std::vector<double> beta;
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v[i] = 1.0 + 0.37 * static_cast<double>(i % 11);
  v.normalize();
  double previous = 0.0;
  double estimate = 0.0;
  for (int k = 0; k < max_steps; ++k) {
    basis.col(k) = v;
    Eigen::VectorXd w = a * v;
    alpha.push_back(v.dot(w));
    // Two passes of classical Gram-Schmidt against every previous vector.
    for (int pass = 0; pass < 2; ++pass) {
      w -= basis.leftCols(k + 1) * (basis.leftCols(k + 1).transpose() * w);
    }
    const double b = w.norm();
    const int m = k + 1;
    Eigen::MatrixXd t = Eigen::MatrixXd::Zero(m, m);
    for (int i = 0; i < m; ++i) {
      t(i, i) = alpha[static_cast<std::size_t>(i)];
      if (i + 1 < m) t(i, i + 1) = t(i + 1, i) = beta[static_cast<std::size_t>(i)];
    }
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(t, Eigen::EigenvaluesOnly);
    estimate = solver.eigenvalues()[m - 1];
    if (b < 1e-12 || (k > 4 && std::abs(estimate - previous) <= 1e-12 * std::abs(estimate))) {
      break;
    }
    previous = estimate;
    beta.push_back(b);
    v = w / b;
  }
  return estimate;
}

}  // namespace

double largest_eigenvalue(const Eigen::SparseMatrix<double>& symmetric, int dense_limit) {
  MAGEX_CHECK_EQ(symmetric.rows(), symmetric.cols());
  if (symmetric.rows() == 0) return 0.0;
  if (symmetric.rows() <= dense_limit) {
    const Eigen::MatrixXd dense(symmetric);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(dense, Eigen::EigenvaluesOnly);
    return solver.eigenvalues()[symmetric.rows() - 1];
  }
  return lanczos_largest(symmetric);
}

Eigen::SparseMatrix<double> scaled_laplacian(const Eigen::SparseMatrix<double>& laplacian,
                                             double lambda_max) {
  MAGEX_CHECK(lambda_max > 0.0);
  Eigen::SparseMatrix<double> identity(laplacian.rows(), laplacian.cols());
  identity.setIdentity();
  Eigen::SparseMatrix<double> scaled = (2.0 / lambda_max) * laplacian - identity;
  scaled.prune(0.0);
  return scaled;
}

std::vector<Eigen::SparseMatrix<double>> chebyshev_basis(const Eigen::SparseMatrix<double>& scaled,
                                                         int order) {
  MAGEX_CHECK(order >= 1);
  std::vector<Eigen::SparseMatrix<double>> basis;
  basis.reserve(static_cast<std::size_t>(order));
  Eigen::SparseMatrix<double> identity(scaled.rows(), scaled.cols());
  identity.setIdentity();
  basis.push_back(identity);
  if (order >= 2) basis.push_back(scaled);
  for (int k = 2; k < order; ++k) {
    Eigen::SparseMatrix<double> next =
        2.0 * (scaled * basis[static_cast<std::size_t>(k - 1)]) -
        basis[static_cast<std::size_t>(k - 2)];
    basis.push_back(std::move(next));
  }
  return basis;
}

std::vector<Eigen::MatrixXd> chebyshev_basis_dense(const Eigen::SparseMatrix<double>& scaled,
                                                   int order) {
  return chebyshev_apply(scaled, Eigen::MatrixXd::Identity(scaled.rows(), scaled.cols()), order);
}

std::vector<Eigen::MatrixXd> chebyshev_apply(const Eigen::SparseMatrix<double>& scaled,
                                             const Eigen::MatrixXd& features, int order) {
  MAGEX_CHECK(order >= 1);
  MAGEX_CHECK_EQ(features.rows(), scaled.rows());
  std::vector<Eigen::MatrixXd> out;
  out.reserve(static_cast<std::size_t>(order));
  out.push_back(features);
  if (order >= 2) out.emplace_back(scaled * features);
  for (int k = 2; k < order; ++k) {
    Eigen::MatrixXd next = 2.0 * (scaled * out[static_cast<std::size_t>(k - 1)]) -
                           out[static_cast<std::size_t>(k - 2)];
    out.push_back(std::move(next));
  }
  return out;
}

SpectralGraph spectral_graph(const Graph& graph) {
  MAGEX_CHECK(graph.num_nodes() >= 1);
  SpectralGraph out;
  out.laplacian = normalized_laplacian(graph);
  out.lambda_max = largest_eigenvalue(out.laplacian);
  out.scaled_laplacian = scaled_laplacian(out.laplacian, out.lambda_max);
  return out;
}

}  // namespace magex::graph
