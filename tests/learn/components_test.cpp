// SPDX-License-Identifier: MIT
// Small learning components: TD loss, Adam, epsilon schedule, action selection, node features.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "magex/core/error.hpp"
#include "magex/learn/action_selection.hpp"
#include "magex/learn/adam.hpp"
#include "magex/learn/cheb_gcn.hpp"
#include "magex/learn/epsilon_schedule.hpp"
#include "magex/learn/node_features.hpp"
#include "magex/learn/td_loss.hpp"

namespace magex::learn {
namespace {

using env::NodeStateView;

// The environment's features of `state` as the network reads them (n x F).
FeatureMatrix features(FeatureSet set, const NodeStateView& state) {
  const auto n = static_cast<int>(state.explored.size());
  std::vector<float> out(static_cast<std::size_t>(n * feature_count(set)));
  env::fill_node_features(set, state, out);
  return Eigen::Map<const FeatureMatrix>(out.data(), n, feature_count(set));
}

TEST(TdLoss, SquaredAndHuberValuesAndGradients) {
  const std::vector<float> q{1.0f, 3.0f, -2.0f};
  const std::vector<float> y{0.5f, 0.0f, 0.0f};
  std::vector<float> g(3);
  // deltas 0.5, 3, -2
  EXPECT_NEAR(td_loss(TdLoss::kSquared, q, y, g), (0.125 + 4.5 + 2.0) / 3, 1e-9);
  EXPECT_FLOAT_EQ(g[0], 0.5f / 3);
  EXPECT_FLOAT_EQ(g[1], 3.0f / 3);
  EXPECT_FLOAT_EQ(g[2], -2.0f / 3);
  EXPECT_NEAR(td_loss(TdLoss::kHuber, q, y, g), (0.125 + 2.5 + 1.5) / 3, 1e-9);
  EXPECT_FLOAT_EQ(g[0], 0.5f / 3);
  EXPECT_FLOAT_EQ(g[1], 1.0f / 3);
  EXPECT_FLOAT_EQ(g[2], -1.0f / 3);
  EXPECT_EQ(parse_td_loss("huber"), TdLoss::kHuber);
  EXPECT_THROW(parse_td_loss("l1"), ConfigError);
}

TEST(Adam, StepsMatchTheTextbookUpdate) {
  AdamConfig config;
  config.learning_rate = 0.1;
  Adam adam(config, 2);
  std::vector<float> p{1.0f, -1.0f};
  double m[2] = {0, 0}, v[2] = {0, 0}, ref[2] = {1.0, -1.0};
  const float grads[3][2] = {{0.5f, -2.0f}, {0.1f, 1.0f}, {-0.3f, 0.0f}};
  for (int t = 1; t <= 3; ++t) {
    std::vector<float> g{grads[t - 1][0], grads[t - 1][1]};
    adam.step(p, g);
    for (int i = 0; i < 2; ++i) {
      m[i] = 0.9 * m[i] + 0.1 * g[i];
      v[i] = 0.999 * v[i] + 0.001 * g[i] * g[i];
      const double mh = m[i] / (1 - std::pow(0.9, t));
      const double vh = v[i] / (1 - std::pow(0.999, t));
      ref[i] -= 0.1 * mh / (std::sqrt(vh) + 1e-8);
      EXPECT_NEAR(p[i], ref[i], 1e-6) << "step " << t << " parameter " << i;
    }
  }
  EXPECT_EQ(adam.steps(), 3);
}

TEST(Adam, ANewLearningRateScalesTheNextStep) {
  AdamConfig config;
  config.learning_rate = 0.1;
  Adam a(config, 1);
  Adam b(config, 1);
  std::vector<float> pa{0.0f}, pb{0.0f};
  std::vector<float> g{0.5f};
  a.step(pa, g);
  g = {0.5f};
  b.step(pb, g);
  b.set_learning_rate(0.025);
  const float before = pa[0];
  g = {-0.2f};
  a.step(pa, g);
  g = {-0.2f};
  b.step(pb, g);
  // Same moments, a quarter of the step.
  EXPECT_NEAR(pb[0] - before, (pa[0] - before) / 4, 1e-7);
  EXPECT_DOUBLE_EQ(b.config().learning_rate, 0.025);
  EXPECT_THROW(b.set_learning_rate(0.0), ConfigError);
  EXPECT_THROW(b.set_learning_rate(std::numeric_limits<double>::infinity()), ConfigError);
  EXPECT_DOUBLE_EQ(b.config().learning_rate, 0.025);  // a refused rate changes nothing
}

TEST(Adam, ClipsTheGlobalGradientNorm) {
  AdamConfig config;
  config.max_grad_norm = 1.0;
  Adam adam(config, 2);
  std::vector<float> p{0.0f, 0.0f};
  std::vector<float> g{3.0f, 4.0f};
  EXPECT_DOUBLE_EQ(adam.step(p, g), 5.0);
  EXPECT_FLOAT_EQ(g[0], 0.6f);
  EXPECT_FLOAT_EQ(g[1], 0.8f);
  config.max_grad_norm = -1.0;
  EXPECT_THROW(Adam(config, 2), ConfigError);
}

TEST(EpsilonSchedule, LinearFromStartToEnd) {
  const EpsilonSchedule s{0.95, 0.05, 11};
  s.validate();
  EXPECT_DOUBLE_EQ(s.value(0), 0.95);
  EXPECT_NEAR(s.value(5), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(s.value(10), 0.05);
  EXPECT_DOUBLE_EQ(s.value(1000), 0.05);
}

TEST(EpsilonSchedule, ValuesOutsideTheUnitIntervalAreConfigErrors) {
  try {
    EpsilonSchedule{1.2, 0.05, 10}.validate();
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("epsilon_start"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("must be in [0, 1]"));
  }
  EXPECT_THROW((EpsilonSchedule{0.9, -0.1, 10}.validate()), ConfigError);
  EXPECT_THROW((EpsilonSchedule{0.9, 0.1, 0}.validate()), ConfigError);
  EXPECT_THROW((EpsilonSchedule{std::nan(""), 0.1, 10}.validate()), ConfigError);
}

TEST(ActionSelection, MaskedArgmaxAndMax) {
  const std::vector<float> q{0.5f, 2.0f, 2.0f, 1.0f};
  EXPECT_EQ(masked_argmax(q, {}), 1);  // ties go to the lowest index
  const std::vector<std::uint8_t> valid{1, 0, 0, 1};
  EXPECT_EQ(masked_argmax(q, valid), 3);
  EXPECT_EQ(masked_max(q, valid), 1.0f);
  const std::vector<std::uint8_t> none{0, 0, 0, 0};
  EXPECT_FALSE(masked_argmax(q, none).has_value());
  EXPECT_FALSE(masked_max(q, none).has_value());
}

TEST(ActionSelection, EpsilonGreedyExploresOnlyValidNodes) {
  const std::vector<float> q{0.5f, 2.0f, 3.0f, 1.0f};
  const std::vector<std::uint8_t> valid{1, 1, 0, 1};
  Rng rng(3);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(epsilon_greedy(q, valid, 0.0, rng), 1);
  int counts[4] = {0, 0, 0, 0};
  for (int i = 0; i < 3000; ++i) ++counts[*epsilon_greedy(q, valid, 1.0, rng)];
  EXPECT_EQ(counts[2], 0);
  for (int v : {0, 1, 3}) EXPECT_GT(counts[v], 800) << v;
  Rng a(9), b(9);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(epsilon_greedy(q, valid, 0.5, a), epsilon_greedy(q, valid, 0.5, b));
}

// Two agents, three nodes. Agent 0 prefers node 0 a little (Q 5 against 4), agent 1 can only
// use node 0 well (5 against 0 and -1): picking greedily in index order (agent 0 takes node 0,
// agent 1 node 1) sums 5 + 0, the assignment gives 4 + 5.
TEST(ActionSelection, MaxQAssignmentMaximisesTheTeamsSum) {
  const std::vector<float> q = {5, 4, 1, /**/ 5, 0, -1};
  const std::vector<int> all = {0, 1, 2};
  EXPECT_EQ(max_q_assignment(q, 2, 3, all), (std::vector<int>{1, 0}));
  // Only the listed nodes count: without node 0 agent 0 gets 1 (4) and agent 1 gets 2 (-1)...
  const std::vector<int> without0 = {1, 2};
  EXPECT_EQ(max_q_assignment(q, 2, 3, without0), (std::vector<int>{1, 2}));
  // ...and with one node left, the agent that gains most from it gets it, the other none.
  const std::vector<int> only0 = {0};
  const std::vector<float> q2 = {5, 4, 1, /**/ 6, 0, -1};
  EXPECT_EQ(max_q_assignment(q2, 2, 3, only0), (std::vector<int>{-1, 0}));
  EXPECT_EQ(max_q_assignment(q2, 2, 3, {}), (std::vector<int>{-1, -1}));
}

TEST(NodeFeatures, PaperOneHotWithPriorities) {
  const std::vector<std::uint8_t> explored{0, 1, 1, 0, 1};
  const std::vector<int> others{2, 3};
  NodeStateView state;
  state.explored = explored;
  state.other_agent_nodes = others;
  state.own_node = 1;
  FeatureMatrix x = features(FeatureSet::kPaper, state);
  FeatureMatrix expected(5, 4);
  expected << 1, 0, 0, 0,  //
      0, 0, 0, 1,          // own node wins over explored
      0, 0, 1, 0,          // another agent wins over explored
      0, 0, 1, 0,          //
      0, 1, 0, 0;
  EXPECT_EQ(x, expected);
}

TEST(NodeFeatures, DistanceAndExtendedColumns) {
  const std::vector<std::uint8_t> explored{0, 0, 0};
  const std::vector<double> distance{0.0, 4.0, std::numeric_limits<double>::infinity()};
  const std::vector<double> undetected{1.0, 0.25, 0.0};
  const std::vector<double> cells{10.0, 40.0, 20.0};
  NodeStateView state;
  state.explored = explored;
  state.own_node = 0;
  state.path_distance = distance;
  state.undetected_fraction = undetected;
  state.segment_cells = cells;
  FeatureMatrix x = features(FeatureSet::kPaperDistance, state);
  ASSERT_EQ(x.cols(), 5);
  EXPECT_FLOAT_EQ(x(0, 4), 0.0f);
  EXPECT_FLOAT_EQ(x(1, 4), 1.0f);
  EXPECT_FLOAT_EQ(x(2, 4), 1.0f);  // unreachable
  x = features(FeatureSet::kExtended, state);
  ASSERT_EQ(x.cols(), 7);
  EXPECT_FLOAT_EQ(x(1, 5), 0.25f);
  EXPECT_FLOAT_EQ(x(0, 6), 0.25f);
  EXPECT_FLOAT_EQ(x(1, 6), 1.0f);
  EXPECT_EQ(feature_count(parse_feature_set("paper+distance")), 5);
  EXPECT_THROW(parse_feature_set("papr"), ConfigError);
}

TEST(NodeFeatures, TerritoryColumnsAreDistancesInTenEdgeUnitsCapped) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const std::vector<std::uint8_t> explored{0, 1, 0};
  const std::vector<double> mine{0.0, 25.0, 1000.0};
  const std::vector<double> theirs{50.0, kInf, 5.0};
  const std::vector<int> others{2};
  NodeStateView state;
  state.explored = explored;
  state.other_agent_nodes = others;
  state.own_node = 0;
  state.path_distance = mine;
  state.other_distance = theirs;
  state.distance_unit = 5.0;  // 10 units = 50 cells
  FeatureMatrix x = features(FeatureSet::kPaperTerritory, state);
  ASSERT_EQ(x.cols(), 6);
  EXPECT_EQ(feature_count(parse_feature_set("paper+territory")), 6);
  // The one-hot is the paper's.
  EXPECT_FLOAT_EQ(x(0, 3), 1.0f);
  EXPECT_FLOAT_EQ(x(1, 1), 1.0f);
  EXPECT_FLOAT_EQ(x(2, 2), 1.0f);
  EXPECT_FLOAT_EQ(x(0, 4), 0.0f);
  EXPECT_FLOAT_EQ(x(1, 4), 0.5f);
  EXPECT_FLOAT_EQ(x(2, 4), static_cast<float>(kTerritoryCap));  // 20 units, capped
  EXPECT_FLOAT_EQ(x(0, 5), 1.0f);
  EXPECT_FLOAT_EQ(x(1, 5), static_cast<float>(kTerritoryCap));  // no other agent reaches it
  EXPECT_FLOAT_EQ(x(2, 5), 0.1f);
}

TEST(NodeFeatures, TeamColumnsAreTheTeamSizeAndTheUnexploredFractionInEveryRow) {
  const std::vector<std::uint8_t> explored{0, 1, 0, 1};
  const std::vector<double> mine{0.0, 25.0, 10.0, 5.0};
  const std::vector<double> theirs{50.0, 5.0, 5.0, 0.0};
  const std::vector<int> others{3};
  NodeStateView state;
  state.explored = explored;
  state.other_agent_nodes = others;
  state.own_node = 0;
  state.path_distance = mine;
  state.other_distance = theirs;
  state.distance_unit = 5.0;
  state.team_size = 4;
  FeatureMatrix team = features(FeatureSet::kPaperTerritoryTeam, state);
  ASSERT_EQ(team.cols(), 8);
  EXPECT_EQ(feature_count(parse_feature_set("paper+territory+team")), 8);
  // The first six columns are paper+territory's...
  FeatureMatrix territory = features(FeatureSet::kPaperTerritory, state);
  EXPECT_EQ(team.leftCols(6), territory);
  // ...then 4 agents / 10 and 2 of 4 nodes unexplored, the same in every row.
  for (int v = 0; v < 4; ++v) {
    EXPECT_FLOAT_EQ(team(v, 6), 0.4f);
    EXPECT_FLOAT_EQ(team(v, 7), 0.5f);
  }
  // A huge team is capped.
  state.team_size = 500;
  team = features(FeatureSet::kPaperTerritoryTeam, state);
  EXPECT_FLOAT_EQ(team(0, 6), static_cast<float>(kTeamColumnCap));
  // The set takes the distance prior on the same column as paper+territory.
  EXPECT_EQ(distance_prior(FeatureSet::kPaperTerritoryTeam, 1.0).size(), 8u);
  EXPECT_FLOAT_EQ(distance_prior(FeatureSet::kPaperTerritoryTeam, 1.0)[4], -10.0f);
}

TEST(NodeFeatures, ScaledColumnsAreTheTerritoryDistancesTimesTheTeamColumn) {
  const std::vector<std::uint8_t> explored{0, 1, 0};
  const std::vector<double> mine{0.0, 25.0, 10.0};
  const std::vector<double> theirs{50.0, 5.0, 500.0};
  NodeStateView state;
  state.explored = explored;
  state.own_node = 0;
  state.path_distance = mine;
  state.other_distance = theirs;
  state.distance_unit = 5.0;
  state.team_size = 4;
  FeatureMatrix scaled = features(parse_feature_set("paper+territory+scaled"), state);
  ASSERT_EQ(scaled.cols(), 8);
  FeatureMatrix territory = features(FeatureSet::kPaperTerritory, state);
  EXPECT_EQ(scaled.leftCols(6), territory);
  // 4 agents: 0.4 x (0, 0.5, 0.2) and 0.4 x (1, 0.1, 5 = the cap).
  const float own[] = {0.0f, 0.2f, 0.08f};
  const float other[] = {0.4f, 0.04f, 2.0f};
  for (int v = 0; v < 3; ++v) {
    EXPECT_FLOAT_EQ(scaled(v, 6), own[v]) << v;
    EXPECT_FLOAT_EQ(scaled(v, 7), other[v]) << v;
  }
  // The team factor is capped as paper+territory+team's column.
  state.team_size = 500;
  scaled = features(FeatureSet::kPaperTerritoryScaled, state);
  EXPECT_FLOAT_EQ(scaled(1, 6), static_cast<float>(kTeamColumnCap) * 0.5f);
  EXPECT_FLOAT_EQ(distance_prior(FeatureSet::kPaperTerritoryScaled, 1.0)[4], -10.0f);
  EXPECT_EQ(feature_set_name(FeatureSet::kPaperTerritoryScaled), "paper+territory+scaled");
}

TEST(NodeFeatures, FrontierColumnsAreScaledAndCappedAsTheTerritoryOnes) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const std::vector<std::uint8_t> explored{0, 1, 0};
  const std::vector<double> mine{0.0, 25.0, 10.0};
  const std::vector<double> theirs{50.0, 5.0, 5.0};
  const std::vector<double> my_frontier{5.0, kInf, 1000.0};
  const std::vector<double> their_frontier{kInf, 0.0, 2.5};
  NodeStateView state;
  state.explored = explored;
  state.own_node = 0;
  state.path_distance = mine;
  state.other_distance = theirs;
  state.distance_unit = 5.0;  // 10 units = 50 cells
  state.frontier_distance = my_frontier;
  state.other_frontier_distance = their_frontier;
  FeatureMatrix x = features(FeatureSet::kPaperTerritoryFrontier, state);
  ASSERT_EQ(x.cols(), 8);
  EXPECT_EQ(parse_feature_set("paper+territory+frontier"), FeatureSet::kPaperTerritoryFrontier);
  FeatureMatrix territory = features(FeatureSet::kPaperTerritory, state);
  EXPECT_EQ(x.leftCols(6), territory);
  const auto cap = static_cast<float>(kTerritoryCap);
  EXPECT_FLOAT_EQ(x(0, 6), 0.1f);
  EXPECT_FLOAT_EQ(x(1, 6), cap);  // nothing undetected
  EXPECT_FLOAT_EQ(x(2, 6), cap);  // 20 units, capped
  EXPECT_FLOAT_EQ(x(0, 7), cap);
  EXPECT_FLOAT_EQ(x(1, 7), 0.0f);
  EXPECT_FLOAT_EQ(x(2, 7), 0.05f);
  // The distance prior weighs column 6 here, column 4 in the other territory sets.
  EXPECT_EQ(distance_prior_column(FeatureSet::kPaperTerritoryFrontier), 6);
  EXPECT_EQ(distance_prior_column(FeatureSet::kPaperTerritory), 4);
  EXPECT_EQ(distance_prior_column(FeatureSet::kPaperDistance), -1);
  const std::vector<float> prior = distance_prior(FeatureSet::kPaperTerritoryFrontier, 0.5);
  EXPECT_EQ(prior, (std::vector<float>{0, 0, 0, 0, 0, 0, -5.0f, 0}));
}

}  // namespace
}  // namespace magex::learn
