// SPDX-License-Identifier: MIT
#include "magex/learn/replay_buffer.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <set>

#include "learn_test_util.hpp"

namespace magex::learn {
namespace {

Transition tagged(const std::shared_ptr<const ScaledLaplacian>& graph, float tag) {
  Transition t;
  t.graph = graph;
  t.state = FeatureMatrix::Constant(graph->nodes(), 4, tag);
  t.next_state = FeatureMatrix::Zero(graph->nodes(), 4);
  t.action = 1;
  t.reward = tag;
  t.discount = 0.7f;
  return t;
}

TEST(ReplayBuffer, WrapsAroundAndKeepsTheNewest) {
  auto graph = std::make_shared<const ScaledLaplacian>(testing::random_laplacian(5, 0.2, 1));
  ReplayBuffer buffer(3);
  for (int i = 0; i < 2; ++i) buffer.push(tagged(graph, static_cast<float>(i)));
  EXPECT_EQ(buffer.size(), 2u);
  EXPECT_EQ(buffer.at(0).reward, 0.0f);
  for (int i = 2; i < 5; ++i) buffer.push(tagged(graph, static_cast<float>(i)));
  EXPECT_EQ(buffer.size(), 3u);
  EXPECT_EQ(buffer.capacity(), 3u);
  EXPECT_EQ(buffer.pushed(), 5u);
  EXPECT_EQ(buffer.at(0).reward, 2.0f);  // oldest still held
  EXPECT_EQ(buffer.at(1).reward, 3.0f);
  EXPECT_EQ(buffer.at(2).reward, 4.0f);
  EXPECT_EQ(buffer.at(2).state(0, 0), 4.0f);
  EXPECT_EQ(buffer.at(0).graph.get(), graph.get());  // shared, not copied
}

TEST(ReplayBuffer, SamplingIsDeterministicForASeedAndCoversTheBuffer) {
  auto graph = std::make_shared<const ScaledLaplacian>(testing::random_laplacian(5, 0.2, 1));
  ReplayBuffer buffer(10);
  for (int i = 0; i < 25; ++i) buffer.push(tagged(graph, static_cast<float>(i)));
  std::vector<const Transition*> a, b, c;
  Rng rng_a(42), rng_b(42), rng_c(43);
  buffer.sample(500, rng_a, a);
  buffer.sample(500, rng_b, b);
  buffer.sample(500, rng_c, c);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  std::set<float> seen;
  for (const Transition* t : a) seen.insert(t->reward);
  EXPECT_EQ(seen.size(), 10u);
  EXPECT_EQ(*seen.begin(), 15.0f);  // only the ten newest remain
  EXPECT_EQ(*seen.rbegin(), 24.0f);
}

}  // namespace
}  // namespace magex::learn
