// SPDX-License-Identifier: MIT
#include "magex/learn/cheb_gcn.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <vector>

#include "learn_test_util.hpp"
#include "magex/core/error.hpp"

namespace magex::learn {
namespace {

using testing::custom_config;
using testing::random_features;
using testing::random_laplacian;

// Path graph 0 - 1 - 2 with unit weights: L has eigenvalues 0, 1, 2, so L~ = L - I has
// off-diagonal entries -1/sqrt(2) and T_2(L~) = 2 L~^2 - I is the exchange matrix.
ScaledLaplacian path3() {
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(3, 3);
  w(0, 1) = w(1, 0) = w(1, 2) = w(2, 1) = 1.0;
  return ScaledLaplacian(scaled_laplacian_from_weights(w));
}

TEST(ScaledLaplacian, PathGraphMatchesHandCalculation) {
  const ScaledLaplacian graph = path3();
  const double s = 1.0 / std::sqrt(2.0);
  Eigen::MatrixXf expected(3, 3);
  expected << 0, -s, 0, -s, 0, -s, 0, -s, 0;
  EXPECT_TRUE(graph.dense().isApprox(expected, 1e-6f)) << graph.dense();
  EXPECT_EQ(graph.nonzeros(), 4);
}

TEST(ScaledLaplacian, SpectrumLiesInMinusOneToOne) {
  const Eigen::MatrixXd scaled =
      scaled_laplacian_from_weights(testing::random_weights(30, 0.1, 3));
  const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(scaled).eigenvalues();
  EXPECT_NEAR(eig.maxCoeff(), 1.0, 1e-9);
  EXPECT_GE(eig.minCoeff(), -1.0 - 1e-9);
}

TEST(ChebGcn, OneLayerMatchesHandCalculationOnThreeNodes) {
  ChebGcn net(custom_config(1, 3, {1}), 1);
  // Theta_0 = 1, Theta_1 = 2, Theta_2 = 3, bias 0.5, head w = 1, c = 0.
  const std::vector<float> params{1.0f, 2.0f, 3.0f, 0.5f, 1.0f, 0.0f};
  ASSERT_EQ(net.parameter_count(), params.size());
  std::copy(params.begin(), params.end(), net.parameters().begin());
  FeatureMatrix x(3, 1);
  x << 1, 2, 3;
  ChebGcn::Workspace ws;
  ChebGcn::Vector q;
  net.q_values(path3(), x, ws, q);
  // T_0 x = (1, 2, 3), T_1 x = (-sqrt 2, -2 sqrt 2, -sqrt 2), T_2 x = (3, 2, 1).
  const double r2 = std::sqrt(2.0);
  ASSERT_EQ(q.size(), 3);
  EXPECT_NEAR(q(0), 1 - 2 * r2 + 9 + 0.5, 1e-5);
  EXPECT_NEAR(q(1), 2 - 4 * r2 + 6 + 0.5, 1e-5);
  EXPECT_NEAR(q(2), 3 - 2 * r2 + 3 + 0.5, 1e-5);
}

TEST(ChebGcn, ReluClipsNegativeLayerOutputs) {
  ChebGcn net(custom_config(1, 1, {1}), 1);
  const std::vector<float> params{-1.0f, 0.0f, 2.0f, 0.25f};  // Theta_0, bias, w, c
  std::copy(params.begin(), params.end(), net.parameters().begin());
  FeatureMatrix x(3, 1);
  x << 1, -2, 0.5;
  ChebGcn::Workspace ws;
  ChebGcn::Vector q;
  net.q_values(path3(), x, ws, q);
  EXPECT_FLOAT_EQ(q(0), 0.25f);
  EXPECT_FLOAT_EQ(q(1), 2.0f * 2.0f + 0.25f);
  EXPECT_FLOAT_EQ(q(2), 0.25f);
}

// Dense reference implementation: y = relu(sum_k T_k X Theta_k + b) per layer, then the head.
Eigen::VectorXd reference_q(const BasicChebGcn<double>& net, const Eigen::MatrixXd& scaled,
                            const Eigen::MatrixXd& x) {
  const ChebGcnConfig& c = net.config();
  const auto p = net.parameters();
  std::size_t offset = 0;
  Eigen::MatrixXd h = x;
  const auto n = scaled.rows();
  std::vector<Eigen::MatrixXd> t{Eigen::MatrixXd::Identity(n, n), scaled};
  for (int k = 2; k < c.chebyshev_order; ++k) t.push_back(2 * scaled * t[k - 1] - t[k - 2]);
  int in = c.input_features;
  for (int out : c.layer_widths) {
    Eigen::MatrixXd y = Eigen::MatrixXd::Zero(n, out);
    for (int k = 0; k < c.chebyshev_order; ++k) {
      Eigen::MatrixXd theta(in, out);
      for (int i = 0; i < in; ++i) {
        for (int o = 0; o < out; ++o) theta(i, o) = p[offset + (k * in + i) * out + o];
      }
      y += t[k] * h * theta;
    }
    offset += static_cast<std::size_t>(c.chebyshev_order) * in * out;
    for (int o = 0; o < out; ++o) y.col(o).array() += p[offset + o];
    offset += out;
    h = y.cwiseMax(0.0);
    in = out;
  }
  Eigen::VectorXd w(in);
  for (int i = 0; i < in; ++i) w(i) = p[offset + i];
  return (h * w).array() + p[offset + in];
}

TEST(ChebGcn, MatchesDenseReferenceForSeveralShapes) {
  for (int order : {1, 2, 3, 4}) {
    const auto config = custom_config(3, order, {5, 4});
    BasicChebGcn<double> net(config, 7 + order);
    for (double& v : net.parameters()) v *= 1.5;  // mix active and inactive ReLUs
    const Eigen::MatrixXd scaled = scaled_laplacian_from_weights(testing::random_weights(9, 0.3, 5));
    const BasicScaledLaplacian<double> graph(scaled);
    const RowMatrix<double> x = random_features<double>(9, 3, 11, -1.0, 1.0);
    ChebGcnWorkspace<double> ws;
    Eigen::VectorXd q;
    net.q_values(graph, x, ws, q);
    const Eigen::VectorXd expected = reference_q(net, scaled, x);
    EXPECT_TRUE(q.isApprox(expected, 1e-12)) << "K = " << order << "\n" << q.transpose()
                                             << "\n" << expected.transpose();
  }
}

TEST(ChebGcn, SameWeightsServeGraphsOfDifferentSizes) {
  const ChebGcn net(ChebGcnConfig{}, 3);
  ChebGcn::Workspace ws;
  for (int n : {1, 3, 10, 60, 17}) {
    const ScaledLaplacian graph = n == 1 ? ScaledLaplacian(Eigen::MatrixXd::Constant(1, 1, -1.0))
                                         : random_laplacian(n, 0.1, n);
    ChebGcn::Vector q;
    net.q_values(graph, random_features(n, 4, n), ws, q);
    EXPECT_EQ(q.size(), n);
    EXPECT_TRUE(q.allFinite());
    std::vector<FeatureMatrix> states{random_features(n, 4, 1), random_features(n, 4, 2)};
    const std::vector<const FeatureMatrix*> ptrs{&states[0], &states[1]};
    ChebGcn::Matrix qb;
    net.q_values_batch(graph, ptrs, ws, qb);
    EXPECT_EQ(qb.rows(), 2);
    EXPECT_EQ(qb.cols(), n);
  }
}

TEST(ChebGcn, BatchAndChosenForwardAgreeWithSingleStates) {
  const ChebGcn net(ChebGcnConfig{}, 9);
  const ScaledLaplacian graph = random_laplacian(20, 0.15, 4);
  std::vector<FeatureMatrix> states;
  for (int b = 0; b < 5; ++b) states.push_back(random_features(20, 4, 100 + b));
  std::vector<const FeatureMatrix*> ptrs;
  for (const auto& s : states) ptrs.push_back(&s);
  const std::vector<int> actions{0, 19, 7, 7, 3};
  ChebGcn::Workspace ws;
  ChebGcn::Matrix qb;
  net.q_values_batch(graph, ptrs, ws, qb);
  ChebGcn::Vector chosen;
  ChebGcn::Workspace ws_chosen;
  net.forward_chosen(graph, ptrs, actions, ws_chosen, chosen);
  for (int b = 0; b < 5; ++b) {
    ChebGcn::Vector q;
    net.q_values(graph, states[b], ws, q);
    for (int v = 0; v < 20; ++v) EXPECT_NEAR(qb(b, v), q(v), 1e-5f) << b << " " << v;
    EXPECT_NEAR(chosen(b), q(actions[b]), 1e-5f) << b;
  }
}

// Central finite differences in double on a loss sum_b c_b Q(s_b, a_b); every parameter.
void check_gradient(const ChebGcnConfig& config, int n, int batch, std::uint64_t seed) {
  BasicChebGcn<double> net(config, seed);
  Rng rng(seed + 1);
  for (double& v : net.parameters()) v = rng.uniform(-0.6, 0.6);  // biases too
  const BasicScaledLaplacian<double> graph = random_laplacian<double>(n, 0.3, seed + 2);
  std::vector<RowMatrix<double>> states;
  std::vector<int> actions;
  std::vector<double> coeff;
  for (int b = 0; b < batch; ++b) {
    states.push_back(random_features<double>(n, config.input_features, seed + 10 + b, -1, 1));
    actions.push_back(static_cast<int>(rng.uniform_index(n)));
    coeff.push_back(rng.uniform(-1.0, 1.0));
  }
  std::vector<const RowMatrix<double>*> ptrs;
  for (const auto& s : states) ptrs.push_back(&s);
  ChebGcnWorkspace<double> ws;
  auto loss = [&]() {
    Eigen::VectorXd q;
    net.forward_chosen(graph, ptrs, actions, ws, q);
    double total = 0;
    for (int b = 0; b < batch; ++b) total += coeff[b] * q(b);
    return total;
  };
  loss();
  std::vector<double> grad(net.parameter_count(), 0.0);
  net.backward_chosen(graph, coeff, ws, grad);
  const double h = 1e-6;
  int nonzero = 0;
  for (std::size_t i = 0; i < net.parameter_count(); ++i) {
    double& p = net.parameters()[i];
    const double saved = p;
    p = saved + h;
    const double up = loss();
    p = saved - h;
    const double down = loss();
    p = saved;
    const double numeric = (up - down) / (2 * h);
    EXPECT_NEAR(grad[i], numeric, 1e-6 * std::max(1.0, std::abs(numeric)))
        << "parameter " << i << " of " << net.parameter_count();
    nonzero += std::abs(numeric) > 1e-9 ? 1 : 0;
  }
  // The check means something only if most parameters influence the loss.
  EXPECT_GT(nonzero, static_cast<int>(net.parameter_count()) / 2);
}

TEST(ChebGcn, GradientMatchesFiniteDifferencesReferenceShape) {
  check_gradient(custom_config(4, 3, {6, 5}), 8, 4, 21);
}

TEST(ChebGcn, GradientMatchesFiniteDifferencesThreeLayersOrderFour) {
  check_gradient(custom_config(3, 4, {5, 4, 3}), 9, 3, 31);
}

TEST(ChebGcn, GradientMatchesFiniteDifferencesOneLayerAndOrderOne) {
  check_gradient(custom_config(2, 3, {4}), 6, 3, 41);
  check_gradient(custom_config(3, 1, {4, 3}), 6, 3, 51);
  check_gradient(custom_config(3, 2, {4, 3}), 6, 3, 61);
}

ChebGcnConfig with_state_value(ChebGcnConfig c) {
  c.state_value = true;
  return c;
}

TEST(ChebGcn, GradientMatchesFiniteDifferencesWithAStateValue) {
  check_gradient(with_state_value(custom_config(4, 3, {6, 5})), 8, 4, 71);
  check_gradient(with_state_value(custom_config(3, 1, {1})), 6, 3, 81);
}

// V(s) = u . (mean row of X): in the loss path, never in the decision path, and zero at start.
TEST(ChebGcn, StateValueEntersTheChosenQValuesOnly) {
  const ChebGcnConfig plain = custom_config(3, 2, {4});
  const ChebGcnConfig valued = with_state_value(plain);
  EXPECT_EQ(valued.parameter_count(), plain.parameter_count() + 3);
  ChebGcn net(valued, 9);
  EXPECT_EQ(net.parameter_count(), valued.parameter_count());
  const ScaledLaplacian graph = testing::random_laplacian(7, 0.4, 3);
  FeatureMatrix x(7, 3);
  for (int v = 0; v < 7; ++v) x.row(v) << 1.0f * v, 2.0f, v % 2 == 0 ? 1.0f : 0.0f;
  // Column means: 3, 2, 4/7.
  EXPECT_FLOAT_EQ(net.state_value(x), 0.0f);  // u starts at zero
  const std::size_t u = net.parameter_count() - 3;
  net.parameters()[u] = 0.5f;
  net.parameters()[u + 1] = -1.0f;
  net.parameters()[u + 2] = 7.0f;
  EXPECT_FLOAT_EQ(net.state_value(x), 0.5f * 3 - 2.0f + 4.0f);
  // The same network without the readout gives the advantages.
  ChebGcn advantages(plain, 9);
  std::copy_n(net.parameters().begin(), plain.parameter_count(), advantages.parameters().begin());
  ChebGcn::Workspace ws;
  ChebGcn::Vector q, a;
  net.q_values(graph, x, ws, q);
  advantages.q_values(graph, x, ws, a);
  const std::vector<const FeatureMatrix*> ptrs{&x, &x};
  const std::vector<int> actions{2, 5};
  ChebGcn::Vector chosen;
  net.forward_chosen(graph, ptrs, actions, ws, chosen);
  for (int v = 0; v < 7; ++v) EXPECT_FLOAT_EQ(q(v), a(v)) << v;
  EXPECT_NEAR(chosen(0), a(2) + 3.5f, 1e-5f);
  EXPECT_NEAR(chosen(1), a(5) + 3.5f, 1e-5f);
  net.zero_head();
  EXPECT_FLOAT_EQ(net.state_value(x), 0.0f);
}

TEST(ChebGcn, GradientAccumulatesIntoTheGivenVector) {
  ChebGcn net(ChebGcnConfig{}, 5);
  const ScaledLaplacian graph = random_laplacian(12, 0.2, 2);
  const FeatureMatrix x = random_features(12, 4, 3);
  const std::vector<const FeatureMatrix*> ptrs{&x};
  const std::vector<int> actions{4};
  ChebGcn::Workspace ws;
  ChebGcn::Vector q;
  net.forward_chosen(graph, ptrs, actions, ws, q);
  std::vector<float> once(net.parameter_count(), 0.0f);
  const std::vector<float> dq{1.0f};
  net.backward_chosen(graph, dq, ws, once);
  std::vector<float> twice = once;
  net.backward_chosen(graph, dq, ws, twice);
  for (std::size_t i = 0; i < once.size(); ++i) EXPECT_FLOAT_EQ(twice[i], 2 * once[i]);
}

TEST(ChebGcnConfig, RejectsBadShapes) {
  ChebGcnConfig c;
  c.chebyshev_order = 0;
  EXPECT_THROW(c.validate(), ConfigError);
  c = ChebGcnConfig{};
  c.layer_widths = {};
  EXPECT_THROW(c.validate(), ConfigError);
  c = ChebGcnConfig{};
  c.layer_widths = {32, 0};
  EXPECT_THROW(c.validate(), ConfigError);
  c = ChebGcnConfig{};
  c.input_features = 5;
  try {
    c.validate();
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("feature set 'paper' has 4 features"));
  }
  c = ChebGcnConfig{};
  c.feature_set = "papr";
  EXPECT_THROW(c.validate(), ConfigError);
  EXPECT_EQ(ChebGcnConfig{}.parameter_count(), 3u * 4 * 32 + 32 + 3u * 32 * 32 + 32 + 32 + 1);
}

}  // namespace
}  // namespace magex::learn

namespace magex::learn {
namespace {

TEST(ChebGcn, MaskedForwardEvaluatesOnlyValidNodesWithTheSameValues) {
  for (const auto& widths : {std::vector<int>{8}, std::vector<int>{8, 6}, std::vector<int>{8, 6, 5}}) {
    const ChebGcn net(testing::custom_config(4, 3, widths), 2);
    const ScaledLaplacian graph = testing::random_laplacian(15, 0.2, 8);
    std::vector<FeatureMatrix> states{testing::random_features(15, 4, 1),
                                      testing::random_features(15, 4, 2),
                                      testing::random_features(15, 4, 3)};
    const std::vector<const FeatureMatrix*> ptrs{&states[0], &states[1], &states[2]};
    std::vector<std::vector<std::uint8_t>> valid(3, std::vector<std::uint8_t>(15, 0));
    Rng rng(4);
    for (auto& mask : valid) {
      for (auto& m : mask) m = rng.bernoulli(0.5) ? 1 : 0;
    }
    valid[2].clear();  // all valid
    const std::vector<std::span<const std::uint8_t>> masks(valid.begin(), valid.end());
    ChebGcn::Workspace ws;
    ChebGcn::Matrix full, masked;
    net.q_values_batch(graph, ptrs, ws, full);
    net.q_values_batch(graph, ptrs, ws, masked, masks);
    for (int b = 0; b < 3; ++b) {
      for (int v = 0; v < 15; ++v) {
        if (valid[b].empty() || valid[b][v] != 0) {
          EXPECT_NEAR(masked(b, v), full(b, v), 1e-5f) << b << " " << v;
        } else {
          EXPECT_EQ(masked(b, v), -std::numeric_limits<float>::infinity()) << b << " " << v;
        }
      }
    }
    ChebGcn::Vector single;
    net.q_values(graph, states[0], ws, single, valid[0]);
    for (int v = 0; v < 15; ++v) {
      if (valid[0][v] != 0) {
        EXPECT_NEAR(single(v), full(0, v), 1e-5f) << v;
      } else {
        EXPECT_EQ(single(v), -std::numeric_limits<float>::infinity()) << v;
      }
    }
  }
}

}  // namespace
}  // namespace magex::learn

namespace magex::learn {
namespace {

// The fixed input prior adds X[v] . prior to every output path (single, batch, masked batch,
// chosen actions) and nothing else: the same weights without it give the difference exactly.
TEST(ChebGcn, InputPriorAddsTheFeatureDotPriorOnEveryPath) {
  ChebGcnConfig with = testing::custom_config(4, 3, {8, 6});
  with.input_prior = {0.0f, 0.5f, 0.0f, -10.0f};
  const ChebGcnConfig without = testing::custom_config(4, 3, {8, 6});
  const ChebGcn a(with, 5);
  ChebGcn b(without, 5);
  ASSERT_EQ(a.parameter_count(), b.parameter_count());  // the prior is not a parameter
  std::copy(a.parameters().begin(), a.parameters().end(), b.parameters().begin());
  const ScaledLaplacian graph = testing::random_laplacian(12, 0.2, 3);
  std::vector<FeatureMatrix> states{testing::random_features(12, 4, 1),
                                    testing::random_features(12, 4, 2)};
  const std::vector<const FeatureMatrix*> ptrs{&states[0], &states[1]};
  const auto prior = [&](int s, int v) {
    return 0.5f * states[s](v, 1) - 10.0f * states[s](v, 3);
  };
  ChebGcn::Workspace ws;
  ChebGcn::Matrix qa, qb;
  a.q_values_batch(graph, ptrs, ws, qa);
  b.q_values_batch(graph, ptrs, ws, qb);
  std::vector<std::uint8_t> valid(12, 0);
  for (int v = 0; v < 12; v += 3) valid[v] = 1;
  const std::vector<std::span<const std::uint8_t>> masks{valid, valid};
  ChebGcn::Matrix qa_masked;
  a.q_values_batch(graph, ptrs, ws, qa_masked, masks);
  ChebGcn::Vector single;
  a.q_values(graph, states[1], ws, single);
  for (int s = 0; s < 2; ++s) {
    for (int v = 0; v < 12; ++v) {
      EXPECT_NEAR(qa(s, v), qb(s, v) + prior(s, v), 1e-4f) << s << " " << v;
      if (valid[v] != 0) {
        EXPECT_NEAR(qa_masked(s, v), qa(s, v), 1e-4f) << s << " " << v;
      }
    }
  }
  for (int v = 0; v < 12; ++v) EXPECT_NEAR(single(v), qa(1, v), 1e-4f) << v;
  const std::vector<int> actions{4, 9};
  ChebGcn::Vector chosen_a, chosen_b;
  ChebGcn::Workspace wa, wb;
  a.forward_chosen(graph, ptrs, actions, wa, chosen_a);
  b.forward_chosen(graph, ptrs, actions, wb, chosen_b);
  for (int s = 0; s < 2; ++s) {
    EXPECT_NEAR(chosen_a(s), chosen_b(s) + prior(s, actions[s]), 1e-4f) << s;
  }
  // The prior adds nothing to the gradient: it is fixed.
  std::vector<float> ga(a.parameter_count(), 0.0f), gb(b.parameter_count(), 0.0f);
  const std::vector<float> dq{1.0f, -0.5f};
  a.backward_chosen(graph, dq, wa, ga);
  b.backward_chosen(graph, dq, wb, gb);
  EXPECT_EQ(ga, gb);
}

TEST(ChebGcnConfig, RejectsAPriorOfTheWrongSize) {
  ChebGcnConfig c = testing::custom_config(4, 3, {8});
  c.input_prior = {1.0f, 2.0f};
  EXPECT_THROW(c.validate(), ConfigError);
}

// A network written at a higher Chebyshev order with the added orders' weights zero computes
// the same Q-values (up to float rounding of a longer sum) on any graph, for one or two layers,
// a prior and a state value; a lower order is refused.
TEST(ChebGcn, AHigherOrderWithZeroWeightsComputesTheSameQValues) {
  for (const std::vector<int>& widths : {std::vector<int>{1}, std::vector<int>{4, 3}}) {
    for (int from : {1, 2}) {
      ChebGcnConfig c = custom_config(3, from, widths);
      c.input_prior = {0.0f, -2.0f, 0.5f};
      c.state_value = true;
      ChebGcn net(c, 5 + from);
      for (float& v : net.parameters())
        v *= 2.0f;  // mix active and inactive ReLUs
      const ChebGcn wider = with_chebyshev_order(net, from + 2);
      EXPECT_EQ(wider.config().chebyshev_order, from + 2);
      ChebGcnConfig expected_shape = c;
      expected_shape.chebyshev_order = from + 2;
      EXPECT_EQ(wider.config(), expected_shape);
      ChebGcn::Workspace ws;
      for (int n : {1, 5, 12}) {
        const ScaledLaplacian graph = n == 1
                                          ? ScaledLaplacian(Eigen::MatrixXd::Constant(1, 1, -1.0))
                                          : random_laplacian(n, 0.3, n);
        const FeatureMatrix x = random_features(n, 3, 100 + n, -1.0, 1.0);
        ChebGcn::Vector a;
        ChebGcn::Vector b;
        net.q_values(graph, x, ws, a);
        wider.q_values(graph, x, ws, b);
        ASSERT_EQ(a.size(), b.size());
        for (int v = 0; v < n; ++v)
          EXPECT_NEAR(a(v), b(v), 1e-5f * (1.0f + std::abs(a(v)))) << "node " << v << ", n " << n;
        EXPECT_EQ(net.state_value(x), wider.state_value(x));
      }
    }
  }
  ChebGcnConfig c = custom_config(3, 3, {2});
  EXPECT_EQ(with_chebyshev_order(ChebGcn(c, 1), 3).parameters().size(),
            ChebGcn(c, 1).parameter_count());
  EXPECT_THAT([&] { with_chebyshev_order(ChebGcn(c, 1), 2); },
              ::testing::ThrowsMessage<ConfigError>(
                  ::testing::HasSubstr("'chebyshev_order' = 2: must be >= the model's K = 3")));
}

}  // namespace
}  // namespace magex::learn
