// SPDX-License-Identifier: MIT
#include "magex/learn/scaled_laplacian.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "magex/core/check.hpp"

namespace magex::learn {

template <typename Scalar>
BasicScaledLaplacian<Scalar>::BasicScaledLaplacian(const Eigen::MatrixXd& scaled)
    : nodes_(static_cast<int>(scaled.rows())) {
  MAGEX_CHECK_EQ(scaled.rows(), scaled.cols());
  const double scale = std::max(1.0, scaled.cwiseAbs().maxCoeff());
  MAGEX_CHECK_LE((scaled - scaled.transpose()).cwiseAbs().maxCoeff(), 1e-6 * scale);
  row_starts_.assign(1, 0);
  row_starts_.reserve(static_cast<std::size_t>(nodes_) + 1);
  for (int r = 0; r < nodes_; ++r) {
    for (int c = 0; c < nodes_; ++c) {
      if (scaled(r, c) != 0.0) {
        columns_.push_back(c);
        values_.push_back(static_cast<Scalar>(scaled(r, c)));
      }
    }
    row_starts_.push_back(static_cast<int>(columns_.size()));
  }
}

template <typename Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> BasicScaledLaplacian<Scalar>::dense() const {
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> m =
      Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>::Zero(nodes_, nodes_);
  for (int r = 0; r < nodes_; ++r) {
    for (int i = row_starts_[r]; i < row_starts_[r + 1]; ++i) m(r, columns_[i]) = values_[i];
  }
  return m;
}

Eigen::MatrixXd scaled_laplacian_from_weights(const Eigen::MatrixXd& weights) {
  MAGEX_CHECK_EQ(weights.rows(), weights.cols());
  const Eigen::Index n = weights.rows();
  Eigen::VectorXd inv_sqrt_degree(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double degree = weights.row(i).sum();
    inv_sqrt_degree(i) = degree > 0.0 ? 1.0 / std::sqrt(degree) : 0.0;
  }
  Eigen::MatrixXd laplacian = -(inv_sqrt_degree.asDiagonal() * weights *
                                inv_sqrt_degree.asDiagonal());
  laplacian.diagonal().array() += 1.0;
  laplacian = 0.5 * (laplacian + laplacian.transpose());
  const double lambda_max = n == 0 ? 0.0
      : Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(laplacian, Eigen::EigenvaluesOnly)
            .eigenvalues()
            .maxCoeff();
  MAGEX_CHECK(n == 0 || lambda_max > 0.0);
  Eigen::MatrixXd scaled = (2.0 / lambda_max) * laplacian;
  scaled.diagonal().array() -= 1.0;
  // Drop rounding noise so that structural zeros stay zeros in the sparse form.
  scaled = scaled.unaryExpr([](double v) { return std::abs(v) < 1e-12 ? 0.0 : v; });
  return scaled;
}

template class BasicScaledLaplacian<float>;
template class BasicScaledLaplacian<double>;

}  // namespace magex::learn
