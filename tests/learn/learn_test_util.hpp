// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <memory>

#include "magex/core/rng.hpp"
#include "magex/learn/cheb_gcn.hpp"
#include "magex/learn/scaled_laplacian.hpp"

namespace magex::learn::testing {

/// Symmetric weights of a connected random graph: a ring (so it is connected) plus extra edges
/// with probability p, weights in [0.1, 1).
inline Eigen::MatrixXd random_weights(int n, double p, std::uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n && n > 1; ++i) {
    const int j = (i + 1) % n;
    if (i != j) w(i, j) = w(j, i) = rng.uniform(0.1, 1.0);
  }
  for (int i = 0; i < n; ++i) {
    for (int j = i + 2; j < n; ++j) {
      if (rng.bernoulli(p)) w(i, j) = w(j, i) = rng.uniform(0.1, 1.0);
    }
  }
  return w;
}

template <typename Scalar = float>
BasicScaledLaplacian<Scalar> random_laplacian(int n, double p, std::uint64_t seed) {
  return BasicScaledLaplacian<Scalar>(scaled_laplacian_from_weights(random_weights(n, p, seed)));
}

/// n x f matrix of uniform values in [lo, hi).
template <typename Scalar = float>
RowMatrix<Scalar> random_features(int n, int f, std::uint64_t seed, double lo = 0.0,
                                  double hi = 1.0) {
  Rng rng(seed);
  RowMatrix<Scalar> x(n, f);
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < f; ++c) x(r, c) = static_cast<Scalar>(rng.uniform(lo, hi));
  }
  return x;
}

/// A custom-feature network configuration.
inline ChebGcnConfig custom_config(int features, int order, std::vector<int> widths) {
  ChebGcnConfig config;
  config.feature_set = kCustomFeatureSet;
  config.input_features = features;
  config.chebyshev_order = order;
  config.layer_widths = std::move(widths);
  return config;
}

}  // namespace magex::learn::testing
