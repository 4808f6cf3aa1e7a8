// SPDX-License-Identifier: MIT
#include "magex/learn/dqn_learner.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

#include "learn_test_util.hpp"
#include "magex/core/error.hpp"

namespace magex::learn {
namespace {

using testing::custom_config;

// K = 1, one layer of width 1 on 2 features: Q(s, v) = w relu(t0 x_v0 + t1 x_v1 + b) + c.
ChebGcn linear_net(float t0, float t1, float bias, float w, float c) {
  ChebGcn net(custom_config(2, 1, {1}), 0);
  const std::vector<float> p{t0, t1, bias, w, c};
  std::copy(p.begin(), p.end(), net.parameters().begin());
  return net;
}

std::shared_ptr<const ScaledLaplacian> path_graph(int n) {
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i + 1 < n; ++i) w(i, i + 1) = w(i + 1, i) = 1.0;
  return std::make_shared<const ScaledLaplacian>(scaled_laplacian_from_weights(w));
}

Transition transition(std::shared_ptr<const ScaledLaplacian> graph, std::vector<float> next_values,
                      float reward, float discount, bool done, std::vector<std::uint8_t> valid) {
  Transition t;
  t.graph = graph;
  const int n = graph->nodes();
  t.state = FeatureMatrix::Zero(n, 2);
  t.next_state = FeatureMatrix::Zero(n, 2);
  for (int v = 0; v < n; ++v) t.next_state(v, 0) = next_values[v];
  t.reward = reward;
  t.discount = discount;
  t.done = done;
  t.next_valid = std::move(valid);
  return t;
}

TEST(DqnLearner, TdTargetsOnAFixedBatchMatchHandCalculation) {
  DqnConfig config;
  DqnLearner learner(linear_net(1, 0, 0, 1, 0), config);  // Q(s', v) = next feature of v
  auto g3 = path_graph(3);
  auto g4 = path_graph(4);
  const std::vector<Transition> batch{
      transition(g3, {0.2f, 0.9f, 0.5f}, 1.0f, 0.7f, false, {1, 0, 1}),      // masked max 0.5
      transition(g3, {0.2f, 0.9f, 0.5f}, 1.0f, 0.7f, false, {}),             // max 0.9
      transition(g4, {0.1f, 0.3f, 0.8f, 0.4f}, -2.0f, 0.49f, false, {}),      // other graph
      transition(g3, {0.2f, 0.9f, 0.5f}, 3.0f, 0.7f, true, {1, 1, 1}),       // terminal
      transition(g4, {0.1f, 0.3f, 0.8f, 0.4f}, 0.5f, 0.7f, false, {0, 0, 0, 0}),  // none valid
  };
  std::vector<const Transition*> ptrs;
  for (const auto& t : batch) ptrs.push_back(&t);
  std::vector<float> y(batch.size());
  learner.td_targets(ptrs, y);
  EXPECT_FLOAT_EQ(y[0], 1.0f + 0.7f * 0.5f);
  EXPECT_FLOAT_EQ(y[1], 1.0f + 0.7f * 0.9f);
  EXPECT_FLOAT_EQ(y[2], -2.0f + 0.49f * 0.8f);
  EXPECT_FLOAT_EQ(y[3], 3.0f);
  EXPECT_FLOAT_EQ(y[4], 0.5f);

  config.mask_invalid_actions = false;
  DqnLearner unmasked(linear_net(1, 0, 0, 1, 0), config);
  unmasked.td_targets(ptrs, y);
  EXPECT_FLOAT_EQ(y[0], 1.0f + 0.7f * 0.9f);
  EXPECT_FLOAT_EQ(y[4], 0.5f + 0.7f * 0.8f);
}

TEST(DqnLearner, DoubleDqnTakesTheArgmaxFromTheOnlineNet) {
  DqnConfig config;
  config.double_dqn = true;
  DqnLearner learner(linear_net(1, 0, 0, 1, 0), config);
  // Online net: Q(s', v) = relu(1 - x_v); target stays Q = x_v.
  const std::vector<float> online{-1, 0, 1, 1, 0};
  std::copy(online.begin(), online.end(), learner.online().parameters().begin());
  auto g3 = path_graph(3);
  const Transition t = transition(g3, {0.2f, 0.9f, 0.5f}, 1.0f, 0.7f, false, {1, 0, 1});
  const std::vector<const Transition*> ptrs{&t};
  std::vector<float> y(1);
  learner.td_targets(ptrs, y);
  EXPECT_FLOAT_EQ(y[0], 1.0f + 0.7f * 0.2f);  // online argmax is node 0 (0.8 > 0.5)
}

// With a state value the bootstrap is A(s', a*) + V(s'), V from the target network; the online
// network's V plays no part (Double DQN takes only the argmax from it, and V moves no argmax).
TEST(DqnLearner, BootstrappedTargetsAddTheTargetNetworksStateValue) {
  ChebGcnConfig shape = custom_config(2, 1, {1});
  shape.state_value = true;
  ChebGcn net(shape, 0);
  const std::vector<float> p{1, 0, 0, 1, 0, 2.0f, -1.0f};  // A = next feature; V = 2 mean col 0
  std::copy(p.begin(), p.end(), net.parameters().begin());
  for (bool double_dqn : {false, true}) {
    DqnConfig config;
    config.double_dqn = double_dqn;
    DqnLearner learner(net, config);
    learner.online().parameters()[5] = 100.0f;  // the online V must not enter the target
    auto g3 = path_graph(3);
    const std::vector<Transition> batch{
        transition(g3, {0.2f, 0.9f, 0.5f}, 1.0f, 0.7f, false, {1, 0, 1}),  // A 0.5, V 2 x 1.6 / 3
        transition(g3, {0.2f, 0.9f, 0.5f}, 3.0f, 0.7f, true, {1, 1, 1})};  // terminal: r
    const std::vector<const Transition*> ptrs{&batch[0], &batch[1]};
    std::vector<float> y(2);
    learner.td_targets(ptrs, y);
    EXPECT_NEAR(y[0], 1.0f + 0.7f * (0.5f + 2.0f * 1.6f / 3.0f), 1e-6f) << double_dqn;
    EXPECT_FLOAT_EQ(y[1], 3.0f) << double_dqn;
  }
}

TEST(DqnLearner, TargetSyncsEveryNUpdates) {
  DqnConfig config;
  config.target_sync_updates = 3;
  DqnLearner learner(ChebGcnConfig{}, config, 5);
  const std::vector<float> initial(learner.target().parameters().begin(),
                                   learner.target().parameters().end());
  auto graph = std::make_shared<const ScaledLaplacian>(testing::random_laplacian(8, 0.3, 2));
  Transition t;
  t.graph = graph;
  t.state = testing::random_features(8, 4, 1);
  t.next_state = testing::random_features(8, 4, 2);
  t.action = 3;
  t.reward = 5.0f;
  t.discount = 0.7f;
  const std::vector<const Transition*> ptrs{&t, &t};
  auto target_equals = [&](std::span<const float> p) {
    return std::equal(p.begin(), p.end(), learner.target().parameters().begin());
  };
  for (int u = 1; u <= 2; ++u) {
    learner.update(ptrs);
    EXPECT_TRUE(target_equals(initial)) << "update " << u;
    EXPECT_FALSE(target_equals(learner.online().parameters())) << "update " << u;
  }
  learner.update(ptrs);
  EXPECT_EQ(learner.updates(), 3);
  EXPECT_TRUE(target_equals(learner.online().parameters()));
  EXPECT_FALSE(target_equals(initial));
}

// A fixed regression on a 5-node graph: terminal transitions, so the targets are the rewards.
double fit_fixed_regression(TdLoss loss, int steps, double* first_loss) {
  DqnConfig config;
  config.loss = loss;
  DqnLearner learner(ChebGcnConfig{}, config, 11);
  auto graph = std::make_shared<const ScaledLaplacian>(testing::random_laplacian(5, 0.4, 3));
  std::vector<Transition> data;
  Rng rng(17);
  for (int i = 0; i < 8; ++i) {
    Transition t;
    t.graph = graph;
    t.state = FeatureMatrix::Zero(5, 4);
    for (int v = 0; v < 5; ++v) t.state(v, static_cast<int>(rng.uniform_index(4))) = 1.0f;
    t.next_state = t.state;
    t.action = static_cast<int>(rng.uniform_index(5));
    t.reward = static_cast<float>(rng.uniform(-2.0, 2.0));
    t.done = true;
    data.push_back(t);
  }
  std::vector<const Transition*> ptrs;
  for (const auto& t : data) ptrs.push_back(&t);
  double last = 0.0;
  for (int s = 0; s < steps; ++s) {
    last = learner.update(ptrs);
    if (s == 0) *first_loss = last;
  }
  return last;
}

TEST(DqnLearner, LossFallsOnATinyFixedSeedRegression) {
  for (TdLoss loss : {TdLoss::kSquared, TdLoss::kHuber}) {
    double first = 0.0;
    const double last = fit_fixed_regression(loss, 100, &first);
    EXPECT_LT(last, first) << td_loss_name(loss);
    double first_again = 0.0;
    EXPECT_EQ(fit_fixed_regression(loss, 100, &first_again), last);  // deterministic
    EXPECT_EQ(first_again, first);
  }
}

// A network whose one ReLU unit died, leaving Hungarian's costs plus a constant.
TEST(DqnLearner, ANetworkWhoseUnitsDiedIsToldFromOneThatStillDependsOnItsInput) {
  const auto graph = path_graph(4);
  ReplayBuffer memory(8);
  EXPECT_FALSE(adds_only_a_constant(linear_net(1, 0, 0, 2, 0.5f), memory, 8));  // empty memory
  for (int i = 0; i < 3; ++i) {
    Transition t = transition(graph, {0, 0, 0, 0}, 0.0f, 0.7f, false, {});
    for (int v = 0; v < 4; ++v) {
      t.state(v, 0) = 0.5f * static_cast<float>(v + i);
      t.state(v, 1) = 1.0f;
    }
    memory.push(std::move(t));
  }
  // Q = 2 relu(x0) + 0.5 depends on x0; with the bias at -100 the unit is dead: Q = 0.5.
  EXPECT_FALSE(adds_only_a_constant(linear_net(1, 0, 0, 2, 0.5f), memory, 8));
  EXPECT_TRUE(adds_only_a_constant(linear_net(1, 0, -100, 2, 0.5f), memory, 8));
  // A unit alive on one state only is still alive (relu(x0 - 2.1) > 0 at the last state only)...
  EXPECT_FALSE(adds_only_a_constant(linear_net(1, 0, -2.1f, 2, 0.5f), memory, 8));
  // ...but not if that state is beyond the samples looked at.
  EXPECT_TRUE(adds_only_a_constant(linear_net(1, 0, -2.1f, 2, 0.5f), memory, 2));
  // The input prior moves Q with x0, but the learned part of a dead network stays constant.
  ChebGcnConfig with_prior = custom_config(2, 1, {1});
  with_prior.input_prior = {-3.0f, 0.0f};
  ChebGcn dead(with_prior, 0);
  const std::vector<float> p{1, 0, -100, 2, 0.5f};
  std::copy(p.begin(), p.end(), dead.parameters().begin());
  EXPECT_TRUE(adds_only_a_constant(dead, memory, 8));
}

TEST(DqnConfig, RejectsBadValues) {
  DqnConfig c;
  c.batch_size = 0;
  EXPECT_THROW(c.validate(), ConfigError);
  c = DqnConfig{};
  c.discount = 1.5;
  EXPECT_THROW(c.validate(), ConfigError);
  c = DqnConfig{};
  c.target_sync_updates = 0;
  EXPECT_THROW(c.validate(), ConfigError);
  c = DqnConfig{};
  c.adam.learning_rate = 0.0;
  try {
    c.validate();
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("learning_rate"));
  }
}

}  // namespace
}  // namespace magex::learn
