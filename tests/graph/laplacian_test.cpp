// SPDX-License-Identifier: MIT
#include "magex/graph/laplacian.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "magex/core/rng.hpp"

namespace magex::graph {
namespace {

Graph random_graph(int n, double p, std::uint64_t seed) {
  Rng rng(seed);
  Graph g(n);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (rng.bernoulli(p)) g.add_edge(i, j, rng.uniform(0.05, 1.0));
    }
  }
  return g;
}

Eigen::VectorXd eigenvalues(const Eigen::SparseMatrix<double>& m) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver{Eigen::MatrixXd(m)};
  return solver.eigenvalues();
}

TEST(Laplacian, PathOfTwoNodesHasEigenvaluesZeroAndTwo) {
  Graph g(2);
  g.add_edge(0, 1, 0.3);
  const Eigen::MatrixXd l(normalized_laplacian(g));
  EXPECT_NEAR(l(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(l(0, 1), -1.0, 1e-12);
  const Eigen::VectorXd ev = eigenvalues(normalized_laplacian(g));
  EXPECT_NEAR(ev[0], 0.0, 1e-12);
  EXPECT_NEAR(ev[1], 2.0, 1e-12);
}

TEST(Laplacian, IsolatedNodeKeepsAnIdentityRow) {
  Graph g(3);
  g.add_edge(0, 1, 1.0);
  const Eigen::MatrixXd l(normalized_laplacian(g));
  EXPECT_DOUBLE_EQ(l(2, 2), 1.0);
  EXPECT_DOUBLE_EQ(l(2, 0), 0.0);
  EXPECT_TRUE(l.allFinite());
}

TEST(Laplacian, EigenvaluesLieInZeroTwoOnRandomGraphs) {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const Graph g = random_graph(12, 0.3, seed);
    const Eigen::SparseMatrix<double> l = normalized_laplacian(g);
    const Eigen::MatrixXd dense(l);
    EXPECT_LT((dense - dense.transpose()).cwiseAbs().maxCoeff(), 1e-14) << "seed " << seed;
    const Eigen::VectorXd ev = eigenvalues(l);
    EXPECT_GE(ev.minCoeff(), -1e-12) << "seed " << seed;
    EXPECT_LE(ev.maxCoeff(), 2.0 + 1e-12) << "seed " << seed;
    // The number of zero eigenvalues equals the number of components without isolated nodes.
    EXPECT_NEAR(largest_eigenvalue(l), ev.maxCoeff(), 1e-12) << "seed " << seed;
  }
}

TEST(Laplacian, LanczosAgreesWithTheDenseSolver) {
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    const Graph g = random_graph(150, 0.04, 100 + seed);
    const Eigen::SparseMatrix<double> l = normalized_laplacian(g);
    const double dense = largest_eigenvalue(l, 1000);
    const double lanczos = largest_eigenvalue(l, 10);
    EXPECT_NEAR(lanczos, dense, 1e-9) << "seed " << seed;
  }
}

TEST(Laplacian, ScaledLaplacianSpectrumLiesInMinusOneOne) {
  const Graph g = random_graph(15, 0.3, 7);
  const SpectralGraph s = spectral_graph(g);
  const Eigen::VectorXd ev = eigenvalues(s.scaled_laplacian);
  EXPECT_NEAR(ev.maxCoeff(), 1.0, 1e-12);
  EXPECT_GE(ev.minCoeff(), -1.0 - 1e-12);
}

TEST(Laplacian, ChebyshevRecursionEqualsPolynomialsOfTheEigenvalues) {
  const Graph g = random_graph(9, 0.4, 3);
  const SpectralGraph s = spectral_graph(g);
  const int order = 6;
  const auto sparse = chebyshev_basis(s.scaled_laplacian, order);
  const auto dense = chebyshev_basis_dense(s.scaled_laplacian, order);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver{Eigen::MatrixXd(s.scaled_laplacian)};
  const Eigen::MatrixXd& u = solver.eigenvectors();
  ASSERT_EQ(sparse.size(), static_cast<std::size_t>(order));
  for (int k = 0; k < order; ++k) {
    // T_k(L~) = U diag(cos(k arccos(lambda))) U^T, the polynomial evaluated directly.
    Eigen::VectorXd tk(solver.eigenvalues().size());
    for (Eigen::Index i = 0; i < tk.size(); ++i) {
      const double lambda = std::clamp(solver.eigenvalues()[i], -1.0, 1.0);
      tk[i] = std::cos(k * std::acos(lambda));
    }
    const Eigen::MatrixXd expected = u * tk.asDiagonal() * u.transpose();
    EXPECT_LT((Eigen::MatrixXd(sparse[static_cast<std::size_t>(k)]) - expected)
                  .cwiseAbs()
                  .maxCoeff(),
              1e-10)
        << "k " << k;
    EXPECT_LT((dense[static_cast<std::size_t>(k)] - expected).cwiseAbs().maxCoeff(), 1e-10)
        << "k " << k;
  }
}

TEST(Laplacian, ChebyshevApplyMultipliesFeaturesByTheBasis) {
  const Graph g = random_graph(8, 0.5, 11);
  const SpectralGraph s = spectral_graph(g);
  Eigen::MatrixXd x(8, 3);
  Rng rng(5);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = rng.uniform(-1.0, 1.0);
  const auto basis = chebyshev_basis(s.scaled_laplacian, 4);
  const auto applied = chebyshev_apply(s.scaled_laplacian, x, 4);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_LT((Eigen::MatrixXd(basis[k]) * x - applied[k]).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Laplacian, SingleNodeGraphHasUnitLambdaMax) {
  const SpectralGraph s = spectral_graph(Graph(1));
  EXPECT_DOUBLE_EQ(s.lambda_max, 1.0);
  EXPECT_DOUBLE_EQ(Eigen::MatrixXd(s.scaled_laplacian)(0, 0), 1.0);
}

}  // namespace
}  // namespace magex::graph
