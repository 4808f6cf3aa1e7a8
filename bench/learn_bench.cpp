// SPDX-License-Identifier: MIT
// One DQN update and one decision of the reference MAG-DQN model: 60 nodes, 4 features,
// two Chebyshev layers with K = 3 and 32 hidden units, a linear head, batch 32, Adam, on a random
// sparse graph of degree about 4-6, on one thread.
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "magex/core/rng.hpp"
#include "magex/learn/action_selection.hpp"
#include "magex/learn/cheb_gcn.hpp"
#include "magex/learn/dqn_learner.hpp"
#include "magex/learn/node_features.hpp"
#include "magex/learn/replay_buffer.hpp"
#include "magex/learn/scaled_laplacian.hpp"

namespace magex::learn {
namespace {

// A connected random graph: a ring plus random chords until the mean degree reaches `degree`.
std::shared_ptr<const ScaledLaplacian> reference_graph(int n, double degree, std::uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(n, n);
  int edges = 0;
  for (int i = 0; i < n; ++i) {
    w(i, (i + 1) % n) = w((i + 1) % n, i) = rng.uniform(0.1, 1.0);
    ++edges;
  }
  while (2.0 * edges / n < degree) {
    const auto i = static_cast<int>(rng.uniform_index(n));
    const auto j = static_cast<int>(rng.uniform_index(n));
    if (i == j || w(i, j) != 0.0) continue;
    w(i, j) = w(j, i) = rng.uniform(0.1, 1.0);
    ++edges;
  }
  return std::make_shared<const ScaledLaplacian>(scaled_laplacian_from_weights(w));
}

FeatureMatrix random_state(int n, Rng& rng, std::vector<std::uint8_t>* valid) {
  std::vector<std::uint8_t> explored(n);
  for (auto& e : explored) e = rng.bernoulli(0.4) ? 1 : 0;
  const std::vector<int> others{static_cast<int>(rng.uniform_index(n)),
                                static_cast<int>(rng.uniform_index(n))};
  env::NodeStateView view;
  view.explored = explored;
  view.other_agent_nodes = others;
  view.own_node = static_cast<int>(rng.uniform_index(n));
  FeatureMatrix x(n, feature_count(FeatureSet::kPaper));
  env::fill_node_features(FeatureSet::kPaper, view,
                          std::span<float>(x.data(), static_cast<std::size_t>(x.size())));
  if (valid != nullptr) {
    valid->resize(n);
    for (int v = 0; v < n; ++v) (*valid)[v] = explored[v] == 0 ? 1 : 0;
  }
  return x;
}

constexpr int kNodes = 60;
constexpr double kDegree = 5.0;
constexpr int kBatch = 32;

void BM_DqnUpdate(benchmark::State& state) {
  Eigen::setNbThreads(1);
  const auto graph = reference_graph(kNodes, kDegree, 1);
  DqnConfig config;
  config.double_dqn = state.range(0) != 0;
  config.mask_invalid_actions = state.range(1) != 0;
  DqnLearner learner(ChebGcnConfig{}, config, 7);
  Rng rng(3);
  ReplayBuffer buffer(1000);
  for (int i = 0; i < 1000; ++i) {
    Transition t;
    t.graph = graph;
    t.state = random_state(kNodes, rng, nullptr);
    t.next_state = random_state(kNodes, rng, &t.next_valid);
    t.action = static_cast<int>(rng.uniform_index(kNodes));
    t.reward = static_cast<float>(rng.uniform(-1.0, 0.0));
    t.discount = 0.7f;
    t.done = rng.bernoulli(0.02);
    buffer.push(std::move(t));
  }
  // Batches drawn in setup so the timed loop is the update alone.
  std::vector<std::vector<const Transition*>> batches(64);
  for (auto& b : batches) buffer.sample(kBatch, rng, b);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(learner.update(batches[i++ % batches.size()]));
  }
  state.counters["updates/s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                   benchmark::Counter::kIsRate);
}
// masked: the max over s' skips explored nodes (40% here), so the last layer runs on 60% of rows.
BENCHMARK(BM_DqnUpdate)
    ->ArgNames({"double_dqn", "masked"})
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond);

void BM_Decision(benchmark::State& state) {
  Eigen::setNbThreads(1);
  const auto graph = reference_graph(kNodes, kDegree, 1);
  const ChebGcn net(ChebGcnConfig{}, 7);
  Rng rng(5);
  std::vector<std::vector<std::uint8_t>> valid(16);
  std::vector<FeatureMatrix> states;
  for (auto& v : valid) states.push_back(random_state(kNodes, rng, &v));
  ChebGcn::Workspace ws;
  ChebGcn::Vector q;
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % states.size();
    const bool masked = state.range(0) != 0;
    net.q_values(*graph, states[k], ws, q,
                 masked ? std::span<const std::uint8_t>(valid[k]) : std::span<const std::uint8_t>());
    benchmark::DoNotOptimize(masked_argmax(std::span<const float>(q.data(), kNodes), valid[k]));
  }
  state.counters["decisions/s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Decision)->ArgName("masked")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The pieces of an update, to show where the time goes.
void BM_TargetForwardBatch(benchmark::State& state) {
  Eigen::setNbThreads(1);
  const auto graph = reference_graph(kNodes, kDegree, 1);
  const ChebGcn net(ChebGcnConfig{}, 7);
  Rng rng(5);
  std::vector<FeatureMatrix> states;
  for (int b = 0; b < kBatch; ++b) states.push_back(random_state(kNodes, rng, nullptr));
  std::vector<const FeatureMatrix*> ptrs;
  for (const auto& s : states) ptrs.push_back(&s);
  ChebGcn::Workspace ws;
  ChebGcn::Matrix q;
  for (auto _ : state) {
    net.q_values_batch(*graph, ptrs, ws, q);
    benchmark::DoNotOptimize(q.data());
  }
}
BENCHMARK(BM_TargetForwardBatch)->Unit(benchmark::kMicrosecond);

void BM_ChosenForwardBackward(benchmark::State& state) {
  Eigen::setNbThreads(1);
  const auto graph = reference_graph(kNodes, kDegree, 1);
  const ChebGcn net(ChebGcnConfig{}, 7);
  Rng rng(5);
  std::vector<FeatureMatrix> states;
  std::vector<int> actions;
  for (int b = 0; b < kBatch; ++b) {
    states.push_back(random_state(kNodes, rng, nullptr));
    actions.push_back(static_cast<int>(rng.uniform_index(kNodes)));
  }
  std::vector<const FeatureMatrix*> ptrs;
  for (const auto& s : states) ptrs.push_back(&s);
  ChebGcn::Workspace ws;
  ChebGcn::Vector q;
  std::vector<float> dq(kBatch, 1.0f / kBatch);
  std::vector<float> grad(net.parameter_count());
  for (auto _ : state) {
    net.forward_chosen(*graph, ptrs, actions, ws, q);
    net.backward_chosen(*graph, dq, ws, grad);
    benchmark::DoNotOptimize(grad.data());
  }
}
BENCHMARK(BM_ChosenForwardBackward)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace magex::learn

BENCHMARK_MAIN();
