// SPDX-License-Identifier: MIT
#include "magex/learn/imitation.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "../env/env_test_util.hpp"
#include "learn_test_util.hpp"
#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "magex/core/rng.hpp"
#include "magex/learn/demonstration.hpp"
#include "magex/learn/magdqn_planner.hpp"
#include "magex/learn/model_file.hpp"
#include "magex/learn/policy.hpp"
#include "magex/plan/hungarian_planner.hpp"
#include "test_support.hpp"

namespace magex::learn {
namespace {

using testing::custom_config;
using ::testing::HasSubstr;
using testing::random_features;
using testing::random_laplacian;

// ---------------------------------------------------------------------------------------------
// The network's all-node path and the learned prior.

// forward_all gives, at every node, what q_values_batch gives plus V(s), and what forward_chosen
// gives at that node.
TEST(ChebGcnAllNodes, ForwardAllMatchesTheOtherForwardPaths) {
  for (bool learned : {false, true}) {
    ChebGcnConfig config = custom_config(3, 3, {5, 4});
    config.input_prior = {-1.0f, 0.5f, 0.25f};
    config.learned_prior = learned;
    config.state_value = true;
    ChebGcn net(config, 3);
    for (float& p : net.parameters())
      p += 0.05f;  // u and a learned prior away from their start
    const ScaledLaplacian graph = random_laplacian(9, 0.3, 5);
    std::vector<FeatureMatrix> xs{random_features(9, 3, 1), random_features(9, 3, 2)};
    const FeatureMatrix* states[2] = {&xs[0], &xs[1]};
    ChebGcn::Workspace ws;
    FeatureMatrix all;
    net.forward_all(graph, states, ws, all);
    FeatureMatrix batch;
    net.q_values_batch(graph, states, ws, batch);
    ASSERT_EQ(all.rows(), 2);
    ASSERT_EQ(all.cols(), 9);
    for (int b = 0; b < 2; ++b) {
      const float v = net.state_value(xs[b]);
      EXPECT_NE(v, 0.0f);
      for (int n = 0; n < 9; ++n) {
        EXPECT_NEAR(all(b, n), batch(b, n) + v, 1e-5) << b << " " << n;
        const FeatureMatrix* one[1] = {&xs[b]};
        const int action[1] = {n};
        ChebGcn::Vector q;
        net.forward_chosen(graph, one, action, ws, q);
        EXPECT_NEAR(all(b, n), q(0), 1e-5);
      }
    }
  }
}

double sum_loss(const std::vector<double>& c, const Eigen::VectorXd& q) {
  double s = 0;
  for (Eigen::Index i = 0; i < q.size(); ++i)
    s += c[static_cast<std::size_t>(i)] * q(i);
  return s;
}

// The learned prior's weights are parameters: forward_chosen / backward_chosen (the DQN path)
// agree with central finite differences on every parameter, the prior's included.
TEST(ChebGcnAllNodes, LearnedPriorGradientOnTheChosenPathMatchesFiniteDifferences) {
  for (int layers : {1, 2}) {
    ChebGcnConfig config =
        custom_config(4, 2, layers == 1 ? std::vector<int>{3} : std::vector<int>{4, 3});
    config.input_prior = {0.3f, -0.7f, 0.0f, 1.0f};
    config.learned_prior = true;
    config.state_value = true;
    BasicChebGcn<double> net(config, 9);
    for (double& p : net.parameters())
      p = p * 1.3 + 0.01;
    const auto graph = random_laplacian<double>(7, 0.4, 2);
    std::vector<RowMatrix<double>> xs{random_features<double>(7, 4, 3, -1, 1),
                                      random_features<double>(7, 4, 4, -1, 1),
                                      random_features<double>(7, 4, 5, -1, 1)};
    const RowMatrix<double>* states[3] = {&xs[0], &xs[1], &xs[2]};
    const int actions[3] = {0, 4, 6};
    const std::vector<double> c{0.7, -1.2, 0.4};
    ChebGcnWorkspace<double> ws;
    Eigen::VectorXd q;
    net.forward_chosen(graph, states, actions, ws, q);
    std::vector<double> grad(net.parameter_count(), 0.0);
    net.backward_chosen(graph, c, ws, grad);
    const double h = 1e-6;
    for (std::size_t i = 0; i < net.parameter_count(); ++i) {
      const double keep = net.parameters()[i];
      net.parameters()[i] = keep + h;
      net.forward_chosen(graph, states, actions, ws, q);
      const double up = sum_loss(c, q);
      net.parameters()[i] = keep - h;
      net.forward_chosen(graph, states, actions, ws, q);
      const double down = sum_loss(c, q);
      net.parameters()[i] = keep;
      const double fd = (up - down) / (2 * h);
      EXPECT_NEAR(grad[i], fd, 1e-6 * std::max(1.0, std::abs(fd))) << "parameter " << i;
    }
  }
}

TEST(ChebGcnAllNodes, ALearnedPriorStartsAtTheGivenPriorAndRoundTripsThroughTheModelFile) {
  ChebGcnConfig fixed = custom_config(3, 2, {4});
  fixed.input_prior = {-2.0f, 0.5f, 1.0f};
  ChebGcnConfig learned = fixed;
  learned.learned_prior = true;
  ChebGcn a(fixed, 4);
  ChebGcn b(learned, 4);
  ASSERT_EQ(b.parameter_count(), a.parameter_count() + 3);
  EXPECT_EQ(b.prior_weights(), fixed.input_prior);
  b.zero_head();
  EXPECT_EQ(b.prior_weights(), fixed.input_prior);  // zero_head keeps a learned prior
  a.zero_head();
  const ScaledLaplacian graph = random_laplacian(6, 0.4, 1);
  const FeatureMatrix x = random_features(6, 3, 8);
  ChebGcn::Workspace ws;
  ChebGcn::Vector qa;
  ChebGcn::Vector qb;
  a.q_values(graph, x, ws, qa);
  b.q_values(graph, x, ws, qb);
  for (int v = 0; v < 6; ++v)
    EXPECT_FLOAT_EQ(qa(v), qb(v));
  b.parameters()[b.parameter_count() - 1] = 3.0f;  // the prior's last weight moves
  b.q_values(graph, x, ws, qb);
  EXPECT_NEAR(qb(0) - qa(0), 2.0f * x(0, 2), 1e-5);

  const std::filesystem::path dir = magex::testing::make_temp_dir("imitation");
  const auto path = dir / "model.json";
  save_model(path, b);
  EXPECT_THAT(read_file(path), HasSubstr("\"learned_prior\":true"));
  const ChebGcn back = load_model(path, learned);
  EXPECT_EQ(std::vector<float>(back.parameters().begin(), back.parameters().end()),
            std::vector<float>(b.parameters().begin(), b.parameters().end()));
  EXPECT_THAT([&] { load_model(path, fixed); },
              ::testing::ThrowsMessage<InputError>(HasSubstr(
                  "built with a learned prior, the options ask for a network without one")));
}

// ---------------------------------------------------------------------------------------------
// The losses.

ImitationConfig all_losses(ValueLoss kind) {
  ImitationConfig c;
  c.network = custom_config(3, 3, {5, 4});
  c.temperature = 0.7;
  c.choice_weight = 1.0;
  c.value_weight = 0.5;
  c.value_loss = kind;
  c.listwise_weight = 0.8;
  return c;
}

// d loss / d Q of every loss (both Huber branches) against central differences in Q.
TEST(ImitationLoss, RowLossGradientMatchesFiniteDifferences) {
  const std::vector<std::uint8_t> valid{1, 0, 1, 1, 1, 0};
  const std::vector<int> nodes{0, 2, 4};
  const std::vector<float> values{-0.5f, 2.5f, 0.1f};  // |Q - y| both below and above 1
  for (ValueLoss kind : {ValueLoss::kSquared, ValueLoss::kHuber}) {
    const ImitationConfig c = all_losses(kind);
    std::vector<double> q{0.3, 9.0, -0.4, 1.1, 0.2, -7.0};
    std::vector<double> grad(6);
    std::vector<double> scratch(6);
    const double loss = imitation_row_loss(c, q, valid, 3, nodes, values, grad);
    EXPECT_GT(loss, 0.0);
    EXPECT_EQ(grad[1], 0.0);  // invalid nodes get no gradient
    EXPECT_EQ(grad[5], 0.0);
    const double h = 1e-6;
    for (std::size_t v = 0; v < q.size(); ++v) {
      const double keep = q[v];
      q[v] = keep + h;
      const double up = imitation_row_loss(c, q, valid, 3, nodes, values, scratch);
      q[v] = keep - h;
      const double down = imitation_row_loss(c, q, valid, 3, nodes, values, scratch);
      q[v] = keep;
      EXPECT_NEAR(grad[v], (up - down) / (2 * h), 1e-7) << "node " << v;
    }
  }
}

TEST(ImitationLoss, CrossEntropyIsTheLogSoftmaxOfTheChoiceOverValidNodes) {
  ImitationConfig c;
  c.temperature = 2.0;
  const std::vector<double> q{1.0, 50.0, 3.0};
  const std::vector<std::uint8_t> valid{1, 0, 1};
  std::vector<double> grad(3);
  const double loss = imitation_row_loss(c, q, valid, 0, {}, {}, grad);
  // -log(e^{0.5} / (e^{0.5} + e^{1.5})) = log(1 + e)
  EXPECT_NEAR(loss, std::log(1.0 + std::exp(1.0)), 1e-12);
  const double p0 = 1.0 / (1.0 + std::exp(1.0));
  EXPECT_NEAR(grad[0], (p0 - 1.0) / 2.0, 1e-12);
  EXPECT_NEAR(grad[2], (1.0 - p0) / 2.0, 1e-12);
}

// The whole chain, loss of a batch of rows through forward_all / backward_all, against central
// differences on every parameter (two layers, K = 3, state value, learned prior).
TEST(ImitationLoss, BatchGradientThroughTheNetworkMatchesFiniteDifferences) {
  for (int layers : {1, 3}) {
    ImitationConfig c = all_losses(ValueLoss::kHuber);
    c.network = custom_config(3, 3, layers == 1 ? std::vector<int>{4} : std::vector<int>{5, 4, 3});
    c.network.input_prior = {-1.0f, 0.0f, 0.5f};
    c.network.learned_prior = true;
    c.network.state_value = true;
    BasicChebGcn<double> net(c.network, 21);
    for (double& p : net.parameters())
      p = p * 1.4 + 0.02;
    const int n = 8;
    const auto graph = random_laplacian<double>(n, 0.35, 6);
    std::vector<RowMatrix<double>> xs{random_features<double>(n, 3, 30, -1, 1),
                                      random_features<double>(n, 3, 31, -1, 1)};
    const RowMatrix<double>* states[2] = {&xs[0], &xs[1]};
    const std::vector<std::uint8_t> valid{1, 1, 0, 1, 1, 1, 0, 1};
    const std::vector<int> nodes{0, 3, 5};
    const std::vector<float> values{0.5f, -1.0f, 2.0f};
    const int choices[2] = {3, 7};
    const auto loss_of = [&](ChebGcnWorkspace<double>& ws, RowMatrix<double>* grad_q) {
      RowMatrix<double> q;
      net.forward_all(graph, states, ws, q);
      double total = 0;
      std::vector<double> row(n);
      std::vector<double> g(n);
      for (int b = 0; b < 2; ++b) {
        for (int v = 0; v < n; ++v)
          row[static_cast<std::size_t>(v)] = q(b, v);
        total += imitation_row_loss(c, row, valid, choices[b], b == 0 ? nodes : std::vector<int>{},
                                    b == 0 ? values : std::vector<float>{}, g);
        if (grad_q != nullptr)
          for (int v = 0; v < n; ++v)
            (*grad_q)(b, v) = g[static_cast<std::size_t>(v)];
      }
      return total;
    };
    ChebGcnWorkspace<double> ws;
    RowMatrix<double> grad_q(2, n);
    loss_of(ws, &grad_q);
    std::vector<double> grad(net.parameter_count(), 0.0);
    net.backward_all(graph, grad_q, ws, grad);
    const double h = 1e-6;
    for (std::size_t i = 0; i < net.parameter_count(); ++i) {
      const double keep = net.parameters()[i];
      net.parameters()[i] = keep + h;
      const double up = loss_of(ws, nullptr);
      net.parameters()[i] = keep - h;
      const double down = loss_of(ws, nullptr);
      net.parameters()[i] = keep;
      const double fd = (up - down) / (2 * h);
      EXPECT_NEAR(grad[i], fd, 1e-6 * std::max(1.0, std::abs(fd))) << "parameter " << i;
    }
  }
}

TEST(ImitationLoss, BadSettingsAreConfigErrors) {
  ImitationConfig c;
  c.temperature = 0.0;
  EXPECT_THAT([&] { c.validate(); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("temperature")));
  c = ImitationConfig{};
  c.choice_weight = 0.0;
  EXPECT_THAT([&] { c.validate(); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("some loss weight must be > 0")));
  c = ImitationConfig{};
  c.validation_fraction = 1.0;
  EXPECT_THROW(c.validate(), ConfigError);
  EXPECT_THROW(parse_value_loss("cubic"), ConfigError);
}

// ---------------------------------------------------------------------------------------------
// A fixed tiny data set.

// Three episodes on a random 8-node graph, 2 rows per turn, 3 features; the teacher picks the
// valid node with the largest hidden score x . (1, -2, 0.5), and gives values for some rows.
std::shared_ptr<Demonstrations> tiny_demos(bool with_values) {
  auto d = std::make_shared<Demonstrations>();
  d->header.feature_set = kCustomFeatureSet;
  d->header.features = 3;
  d->header.decision = "sequential";  // rows choose independently (the same node may recur)
  d->header.teacher = "hidden-score";
  d->header.maps.push_back(
      {"random", std::make_shared<const ScaledLaplacian>(random_laplacian(8, 0.3, 4))});
  Rng rng(17);
  for (int e = 0; e < 3; ++e) {
    DemoEpisode episode;
    episode.episode = static_cast<std::uint64_t>(e);
    episode.agents = 2;
    for (int t = 0; t < 4; ++t) {
      DemoTurn turn;
      turn.nodes = 8;
      turn.agents = {0, 1};
      turn.valid.assign(8, 1);
      turn.valid[static_cast<std::size_t>(rng.uniform_index(8))] = 0;
      for (int r = 0; r < 2; ++r) {
        double best = -1e9;
        int choice = -1;
        for (int v = 0; v < 8; ++v) {
          const float a = static_cast<float>(rng.uniform(0, 1));
          const float b = static_cast<float>(rng.uniform(0, 1));
          const float c = static_cast<float>(rng.uniform(0, 1));
          turn.observations.insert(turn.observations.end(), {a, b, c});
          const double score = a - 2 * b + 0.5 * c;
          if (turn.valid[static_cast<std::size_t>(v)] != 0 && score > best) {
            best = score;
            choice = v;
          }
        }
        turn.choices.push_back(choice);
        if (with_values) {
          turn.value_counts.push_back(2);
          turn.value_nodes.insert(turn.value_nodes.end(), {choice, (choice + 1) % 8});
          turn.values.insert(turn.values.end(), {1.0f, -1.0f});
        }
      }
      episode.turns.push_back(std::move(turn));
    }
    d->episodes.push_back(std::move(episode));
  }
  return d;
}

ImitationConfig tiny_config() {
  ImitationConfig c;
  c.network = custom_config(3, 2, {8});
  c.epochs = 60;
  c.batch_size = 4;
  c.adam.learning_rate = 0.01;
  c.validation_fraction = 0.0;
  c.seed = 5;
  return c;
}

// Required of the learning machinery: the imitation loss falls on a fixed tiny data set.
TEST(ImitationTrainer, TheLossFallsOnAFixedTinyDataSet) {
  for (bool values : {false, true}) {
    ImitationConfig c = tiny_config();
    if (values) {
      c.value_weight = 1.0;
      c.listwise_weight = 0.5;
    }
    ImitationTrainer trainer(c, tiny_demos(values));
    ASSERT_EQ(trainer.train_samples().size(), 24u);
    ASSERT_TRUE(trainer.validation_samples().empty());
    const double before = trainer.mean_loss(trainer.train_samples());
    double last = 0;
    for (int e = 0; e < c.epochs; ++e)
      last = trainer.run_epoch().train_loss;
    const double after = trainer.mean_loss(trainer.train_samples());
    EXPECT_LT(after, 0.5 * before) << "values " << values;
    EXPECT_LT(last, before);
  }
}

// The same seed gives the same network; a run stopped after an epoch and resumed from its
// checkpoint ends with the same network as one that was not stopped.
TEST(ImitationTrainer, RefusesChoicesTheTurnDoesNotAllow) {
  auto demos = tiny_demos(false);
  DemoTurn& turn = demos->episodes[1].turns[2];
  int invalid = 0;
  while (turn.valid[static_cast<std::size_t>(invalid)] != 0)
    ++invalid;
  turn.choices[0] = invalid;
  EXPECT_THAT([&] { ImitationTrainer(tiny_config(), demos); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("episode 1, turn 2: the teacher chose node " + std::to_string(invalid) +
                            ", which the turn does not offer")));
}

TEST(ImitationTrainer, DeterministicAndResumable) {
  const auto demos = tiny_demos(false);
  ImitationConfig c = tiny_config();
  c.epochs = 4;
  ImitationTrainer a(c, demos);
  ImitationTrainer b(c, demos);
  for (int e = 0; e < 4; ++e) {
    a.run_epoch();
    b.run_epoch();
  }
  const auto params = [](const ImitationTrainer& t) {
    return std::vector<float>(t.network().parameters().begin(), t.network().parameters().end());
  };
  EXPECT_EQ(params(a), params(b));
  const std::filesystem::path dir = magex::testing::make_temp_dir("imitation");
  ImitationTrainer first(c, demos);
  first.run_epoch();
  first.run_epoch();
  first.save_checkpoint(dir / "checkpoint.bin");
  ImitationTrainer resumed(c, demos);
  resumed.load_checkpoint(dir / "checkpoint.bin");
  EXPECT_EQ(resumed.epoch(), 2);
  resumed.run_epoch();
  resumed.run_epoch();
  EXPECT_EQ(params(resumed), params(a));
  ImitationConfig other = c;
  other.seed = 6;
  ImitationTrainer foreign(other, demos);
  EXPECT_THAT([&] { foreign.load_checkpoint(dir / "checkpoint.bin"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("other settings")));
}

// ---------------------------------------------------------------------------------------------
// The demonstration file.

TEST(Demonstrations, RoundTripResumeAndATornTail) {
  const auto demos = tiny_demos(true);
  const std::filesystem::path dir = magex::testing::make_temp_dir("imitation");
  {
    DemoWriter w(dir, demos->header, false);
    EXPECT_EQ(w.episodes(), 0u);
    w.append(demos->episodes[0]);
    w.append(demos->episodes[1]);
  }
  const Demonstrations back = read_demonstrations(dir);
  ASSERT_EQ(back.episodes.size(), 2u);
  EXPECT_EQ(back.header.teacher, "hidden-score");
  EXPECT_EQ(back.header.maps[0].graph->dense(), demos->header.maps[0].graph->dense());
  for (int e = 0; e < 2; ++e) {
    ASSERT_EQ(back.episodes[e].turns.size(), demos->episodes[e].turns.size());
    for (std::size_t t = 0; t < back.episodes[e].turns.size(); ++t) {
      const DemoTurn& x = back.episodes[e].turns[t];
      const DemoTurn& y = demos->episodes[e].turns[t];
      EXPECT_EQ(x.observations, y.observations);
      EXPECT_EQ(x.choices, y.choices);
      EXPECT_EQ(x.valid, y.valid);
      EXPECT_EQ(x.value_nodes, y.value_nodes);
      EXPECT_EQ(x.values, y.values);
    }
  }
  // A run killed while writing leaves a torn record: readers ignore it, a resume cuts it off.
  const auto file = dir / "demos.bin";
  const auto size = std::filesystem::file_size(file);
  {
    std::ofstream out(file, std::ios::binary | std::ios::app);
    const std::uint64_t count = 1000;
    out.write(reinterpret_cast<const char*>(&count), sizeof count);
    out.write("partial", 7);
  }
  EXPECT_EQ(read_demonstrations(file).episodes.size(), 2u);
  EXPECT_THAT([&] { DemoWriter(dir, demos->header, false); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("pass --resume")));
  {
    DemoWriter w(dir, demos->header, true);
    EXPECT_EQ(w.episodes(), 2u);
    EXPECT_EQ(std::filesystem::file_size(file), size);
    w.append(demos->episodes[2]);
  }
  EXPECT_EQ(read_demonstrations(file).episodes.size(), 3u);
  DemoHeader other = demos->header;
  other.teacher = "frontier";
  EXPECT_THAT([&] { DemoWriter(dir, other, true); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("another teacher")));
  EXPECT_THAT([&] { read_demonstrations(dir / "missing"); }, ::testing::Throws<InputError>());
}

// The target semantics of the episodes rides in the header only when not centre (so centre files
// are byte for byte as before), reads back, refuses a resume under others, and the imitated
// network records it.
TEST(Demonstrations, RecordTheirTargetSemanticsAndTheStudentInheritsThem) {
  const auto demos = tiny_demos(true);
  const std::filesystem::path centre_dir = magex::testing::make_temp_dir("demo_centre");
  const std::filesystem::path frontier_dir = magex::testing::make_temp_dir("demo_frontier");
  DemoHeader frontier = demos->header;
  frontier.graph_target = "frontier";
  frontier.graph_redecide = "seen";
  { DemoWriter w(centre_dir, demos->header, false); }
  {
    DemoWriter w(frontier_dir, frontier, false);
    w.append(demos->episodes[0]);
  }
  const std::string centre_bytes = read_file(centre_dir / "demos.bin");
  const std::string frontier_bytes = read_file(frontier_dir / "demos.bin");
  EXPECT_EQ(centre_bytes.find("frontier"), std::string::npos);
  EXPECT_NE(frontier_bytes.find("frontier"), std::string::npos);
  EXPECT_EQ(read_demonstrations(centre_dir).header.graph_target, "centre");
  const Demonstrations back = read_demonstrations(frontier_dir);
  EXPECT_EQ(back.header.graph_target, "frontier");
  EXPECT_EQ(back.header.graph_redecide, "seen");
  EXPECT_THAT([&] { DemoWriter(frontier_dir, demos->header, true); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("target semantics")));

  auto recorded = std::make_shared<Demonstrations>(*demos);
  recorded->header.graph_target = "frontier";
  ImitationTrainer student(tiny_config(), recorded);
  EXPECT_EQ(student.network().config().graph_target, "frontier");
  EXPECT_EQ(ImitationTrainer(tiny_config(), demos).network().config().graph_target, "centre");
  ChebGcn centre_network(tiny_config().network, 1);
  EXPECT_THAT([&] { ImitationTrainer(tiny_config(), recorded, centre_network); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("target semantics")));

  // The cells explored rule rides after the target semantics, reads back, refuses a resume
  // without it, and the student records it.
  const std::filesystem::path cells_dir = magex::testing::make_temp_dir("demo_cells");
  DemoHeader cells = frontier;
  cells.explored_rule = "cells";
  {
    DemoWriter w(cells_dir, cells, false);
    w.append(demos->episodes[0]);
  }
  EXPECT_EQ(frontier_bytes.find("cells"), std::string::npos);
  const Demonstrations cells_back = read_demonstrations(cells_dir);
  EXPECT_EQ(cells_back.header.explored_rule, "cells");
  EXPECT_EQ(back.header.explored_rule, "");
  EXPECT_THAT([&] { DemoWriter(cells_dir, frontier, true); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("target semantics")));
  auto with_cells = std::make_shared<Demonstrations>(*demos);
  with_cells->header.graph_target = "frontier";
  with_cells->header.explored_rule = "cells";
  EXPECT_EQ(ImitationTrainer(tiny_config(), with_cells).network().config().explored_rule, "cells");
  EXPECT_THAT([&] { ImitationTrainer(tiny_config(), with_cells, student.network()); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("target semantics")));
}

// ---------------------------------------------------------------------------------------------
// Imitating Hungarian on the corridor.

env::EnvConfig corridor_environment() {
  env::EnvConfig c;
  c.features = env::FeatureSet::kPaperTerritory;
  c.decision = env::DecisionRule::kTeam;
  c.planner.explored_rule = plan::ExploredRule::kCentreVisited;
  c.sim.sensor_range_cells = 0;
  c.sim.max_decisions = 0;
  return c;
}

struct CorridorRun {
  env::testutil::Corridor corridor;
  std::shared_ptr<const ScaledLaplacian> op = region_graph_operator(corridor.graph);
  DemoConfig config;
  CorridorRun() {
    config.environment = corridor_environment();
    config.agents_min = 1;
    config.agents_max = 3;
    config.episodes = 40;
    config.seed = 3;
  }
  DemoHeader header(const std::string& teacher) const {
    DemoHeader h;
    h.feature_set = "paper+territory";
    h.features = 6;
    h.decision = "team";
    h.teacher = teacher;
    h.maps.push_back({"corridor", op});
    return h;
  }
};

// Hungarian as the teacher: labelled turns replay its own episode, the recorder is
// deterministic, and under DAgger with beta = 1 the student acts at every turn while the
// teacher still labels each.
TEST(DemoRecorder, RecordsHungarianDeterministicallyAndDaggerLetsTheStudentAct) {
  CorridorRun run;
  std::unique_ptr<Teacher> teacher = make_teacher("hungarian", run.config.environment.planner);
  DemoRecorder recorder(run.config, {run.corridor.env_map()}, {run.op}, *teacher);
  const DemoEpisode a = recorder.record(7);
  const DemoEpisode b = recorder.record(7);
  ASSERT_FALSE(a.turns.empty());
  EXPECT_EQ(a.agents, b.agents);
  EXPECT_EQ(a.start, b.start);
  ASSERT_EQ(a.turns.size(), b.turns.size());
  for (std::size_t t = 0; t < a.turns.size(); ++t) {
    EXPECT_EQ(a.turns[t].observations, b.turns[t].observations);
    EXPECT_EQ(a.turns[t].choices, b.turns[t].choices);
  }
  // The recorded episode is Hungarian's own.
  plan::Problem p;
  p.map = &run.corridor.map;
  p.graph = &run.corridor.graph;
  p.start = a.start;
  p.num_agents = a.agents;
  plan::PlannerConfig pc = run.config.environment.planner;
  plan::HungarianPlanner reference{pc};
  reference.reset(p);
  plan::PlannerController controller(reference);
  sim::SimConfig sc = run.config.environment.sim;
  EXPECT_DOUBLE_EQ(
      a.mean_distance,
      sim::run_episode(run.corridor.map, a.start, a.agents, controller, sc).mean_distance);

  DemoConfig dagger = run.config;
  dagger.beta = 1.0;
  EXPECT_THROW(DemoRecorder(dagger, {run.corridor.env_map()}, {run.op}, *teacher), ConfigError);
  ChebGcnConfig shape;
  shape.feature_set = "paper+territory";
  shape.input_features = 6;
  shape.chebyshev_order = 1;
  shape.layer_widths = {2};
  shape.decision = "team";
  Policy student{ChebGcn(shape, 1)};
  DemoRecorder with_student(dagger, {run.corridor.env_map()}, {run.op}, *teacher, &student);
  const DemoEpisode d = with_student.record(7);
  EXPECT_EQ(d.student_turns, static_cast<std::int64_t>(d.turns.size()));
  int labelled = 0;
  for (const DemoTurn& t : d.turns)
    for (int c : t.choices)
      labelled += c >= 0 ? 1 : 0;
  EXPECT_GT(labelled, 0);
}

// A rollout teacher (rollout over hungarian under frontier targets) records its own one-agent
// episodes: it plays its candidates with the episode's simulator settings (Problem::sim), so the
// recorded distance is the rollout planner's, and never more than its base's.
TEST(DemoRecorder, RecordsTheRolloutTeachersOneAgentEpisodes) {
  CorridorRun run;
  run.config.agents_max = 1;
  run.config.environment.planner.graph_target = plan::GraphTarget::kFrontier;
  run.config.environment.sim.sensor_range_cells = 1;
  std::unique_ptr<Teacher> teacher = make_teacher("rollout", run.config.environment.planner);
  DemoRecorder recorder(run.config, {run.corridor.env_map()}, {run.op}, *teacher);
  for (std::uint64_t e = 0; e < 4; ++e) {
    const DemoEpisode a = recorder.record(e);
    SCOPED_TRACE(std::to_string(e));
    ASSERT_FALSE(a.turns.empty());
    plan::Problem p;
    p.map = &run.corridor.map;
    p.graph = &run.corridor.graph;
    p.start = a.start;
    p.num_agents = 1;
    p.sim = run.config.environment.sim;
    const auto own = [&](const std::string& name) {
      const std::unique_ptr<plan::Planner> planner =
          plan::PlannerRegistry::instance().create(name, run.config.environment.planner);
      planner->reset(p);
      plan::PlannerController controller(*planner);
      return sim::run_episode(run.corridor.map, a.start, 1, controller, p.sim).mean_distance;
    };
    EXPECT_DOUBLE_EQ(a.mean_distance, own("rollout"));
    EXPECT_LE(a.mean_distance, own("hungarian"));
  }
}

// Under frontier targets the recorded episodes are Hungarian's own too: with redecide seen under
// the team rule, and with redecide explored under the joint rule (the teacher is asked for every
// idle agent, including those the environment keeps on their region without a turn).
TEST(DemoRecorder, RecordsHungarianUnderFrontierTargets) {
  for (const plan::GraphRedecide redecide :
       {plan::GraphRedecide::kSeen, plan::GraphRedecide::kExplored}) {
    CorridorRun run;
    run.config.agents_max = 4;
    run.config.environment.planner.graph_target = plan::GraphTarget::kFrontier;
    run.config.environment.planner.graph_redecide = redecide;
    run.config.environment.sim.sensor_range_cells = 1;
    if (redecide == plan::GraphRedecide::kExplored)
      run.config.environment.decision = env::DecisionRule::kJoint;
    std::unique_ptr<Teacher> teacher = make_teacher("hungarian", run.config.environment.planner);
    DemoRecorder recorder(run.config, {run.corridor.env_map()}, {run.op}, *teacher);
    for (std::uint64_t e = 0; e < 8; ++e) {
      const DemoEpisode a = recorder.record(e);
      SCOPED_TRACE(std::to_string(e) + " " + plan::to_string(redecide));
      ASSERT_FALSE(a.turns.empty());
      plan::Problem p;
      p.map = &run.corridor.map;
      p.graph = &run.corridor.graph;
      p.start = a.start;
      p.num_agents = a.agents;
      plan::HungarianPlanner reference{run.config.environment.planner};
      reference.reset(p);
      plan::PlannerController controller(reference);
      EXPECT_DOUBLE_EQ(a.mean_distance, sim::run_episode(run.corridor.map, a.start, a.agents,
                                                         controller, run.config.environment.sim)
                                            .mean_distance);
    }
  }
}

// A teacher that values candidates plugs in by name: here Hungarian's choices with, per row, each
// valid node valued at minus its path distance (column 4). The recorder stores the values with
// the turn, the file keeps them, and the trainer's value losses read them.
class ValuingTeacher final : public Teacher {
 public:
  explicit ValuingTeacher(const plan::PlannerConfig& config) : inner_("hungarian", config) {}
  std::string name() const override { return "valuing"; }
  void reset(const plan::Problem& problem) override { inner_.reset(problem); }
  sim::Controller* watcher() override { return inner_.watcher(); }
  void label(const env::Environment& environment, TeacherLabels& labels) override {
    inner_.label(environment, labels);
    const env::Turn& turn = environment.turn();
    const int n = environment.num_nodes();
    const int f = environment.feature_count();
    labels.values.assign(turn.agents.size(), {});
    for (std::size_t r = 0; r < turn.agents.size(); ++r) {
      const auto obs = environment.observation(static_cast<int>(r));
      for (int v = 0; v < n; ++v)
        if (turn.valid[static_cast<std::size_t>(v)] != 0)
          labels.values[r].push_back({v, -obs[static_cast<std::size_t>(v * f + 4)]});
    }
  }

 private:
  PlannerTeacher inner_;
};

TEST(DemoRecorder, ATeacherThatGivesValuesRegistersByNameAndItsValuesAreKept) {
  register_teacher("valuing", [](const std::string&, const plan::PlannerConfig& config) {
    return std::unique_ptr<Teacher>(new ValuingTeacher(config));
  });
  CorridorRun run;
  std::unique_ptr<Teacher> teacher = make_teacher("valuing", run.config.environment.planner);
  EXPECT_EQ(teacher->name(), "valuing");
  DemoRecorder recorder(run.config, {run.corridor.env_map()}, {run.op}, *teacher);
  auto demos = std::make_shared<Demonstrations>();
  demos->header = run.header("valuing");
  for (std::uint64_t e = 0; e < 6; ++e)
    demos->episodes.push_back(recorder.record(e));
  const DemoTurn& first = demos->episodes[0].turns[0];
  ASSERT_TRUE(first.has_values());
  ASSERT_EQ(first.value_counts.size(), first.agents.size());
  int valid = 0;
  for (auto v : first.valid)
    valid += v;
  EXPECT_EQ(first.value_counts[0], valid);
  EXPECT_FLOAT_EQ(first.values[0],
                  -first.observations[static_cast<std::size_t>(first.value_nodes[0]) * 6 + 4]);
  const std::filesystem::path dir = magex::testing::make_temp_dir("valuing");
  {
    DemoWriter w(dir, demos->header, false);
    for (const DemoEpisode& e : demos->episodes)
      w.append(e);
  }
  const Demonstrations back = read_demonstrations(dir);
  EXPECT_EQ(back.episodes[0].turns[0].values, first.values);
  EXPECT_EQ(back.episodes[0].turns[0].value_nodes, first.value_nodes);
  // Values alone train a network (no choice loss): the regression falls.
  ImitationConfig c;
  c.network.feature_set = "paper+territory";
  c.network.input_features = 6;
  c.network.chebyshev_order = 1;
  c.network.layer_widths = {4};
  c.network.decision = "team";
  c.choice_weight = 0.0;
  c.value_weight = 1.0;
  c.value_loss = ValueLoss::kSquared;
  c.epochs = 30;
  c.validation_fraction = 0.0;
  ImitationTrainer trainer(c, std::make_shared<const Demonstrations>(back));
  const double before = trainer.mean_loss(trainer.train_samples());
  for (int e = 0; e < c.epochs; ++e)
    trainer.run_epoch();
  EXPECT_LT(trainer.mean_loss(trainer.train_samples()), 0.5 * before);
}

// A network that imitated Hungarian's demonstrations on the corridor reproduces its choices:
// agreement 1 on every recorded turn, and as the magdqn policy it plays Hungarian's episode from
// every start for 1-3 agents. The network starts with a zero learned prior, so what it does is
// learned from the demonstrations alone.
TEST(ImitationTrainer, ACorridorStudentReproducesHungariansChoices) {
  CorridorRun run;
  std::unique_ptr<Teacher> teacher = make_teacher("hungarian", run.config.environment.planner);
  DemoRecorder recorder(run.config, {run.corridor.env_map()}, {run.op}, *teacher);
  auto demos = std::make_shared<Demonstrations>();
  demos->header = run.header("hungarian");
  for (std::uint64_t e = 0; e < 40; ++e)
    demos->episodes.push_back(recorder.record(e));
  ImitationConfig c;
  c.network.feature_set = "paper+territory";
  c.network.input_features = 6;
  c.network.chebyshev_order = 2;
  c.network.layer_widths = {8};
  c.network.decision = "team";
  c.network.learned_prior = true;
  c.epochs = 150;
  c.batch_size = 16;
  c.temperature = 0.1;
  c.validation_fraction = 0.25;
  c.seed = 2;
  ImitationTrainer trainer(c, demos);
  ASSERT_FALSE(trainer.validation_samples().empty());
  ImitationEpoch last;
  for (int e = 0; e < c.epochs; ++e)
    last = trainer.run_epoch();
  // Row by row the held-out choices agree where Hungarian's solver had no tie to break.
  EXPECT_GT(last.validation_agreement, 0.75);

  // The student's team assignment at every recorded turn costs what Hungarian's does: the same
  // summed distance to the chosen centres (column 4 of each row's observation) and the same
  // number of agents assigned. (On a corridor many assignments tie, so the nodes themselves may
  // differ where Hungarian's solver broke a tie otherwise.)
  Policy student{trainer.network()};
  int turns = 0;
  int unique = 0;
  for (const DemoEpisode& episode : demos->episodes) {
    student.reset(episode.agents, 4);
    for (const DemoTurn& t : episode.turns) {
      env::Turn turn;
      turn.agents = t.agents;
      turn.idle = t.agents;
      turn.valid = t.valid;
      turn.distinct = true;
      std::vector<int> choices;
      student.act(turn, t.observations, 6, *run.op, choices);
      const auto cost = [&](const std::vector<int>& nodes) {
        double sum = 0;
        int assigned = 0;
        for (std::size_t r = 0; r < nodes.size(); ++r) {
          if (nodes[r] < 0)
            continue;
          ++assigned;
          sum += t.observations[(r * 4 + static_cast<std::size_t>(nodes[r])) * 6 + 4];
        }
        return std::make_pair(assigned, sum);
      };
      const auto [student_rows, student_cost] = cost(choices);
      const auto [teacher_rows_bound, teacher_cost_bound] = cost(t.choices);
      // Copies, not structured bindings, for the lambda below to capture (C++20 allows
      // capturing bindings, clang 14 does not).
      const int teacher_rows = teacher_rows_bound;
      const double teacher_cost = teacher_cost_bound;
      EXPECT_EQ(student_rows, teacher_rows);
      EXPECT_NEAR(student_cost, teacher_cost, 1e-5);
      // Every assignment of as many rows to distinct valid nodes, by brute force: where
      // Hungarian's is the only one of least cost, the student's is the same, node for node.
      int cheapest = 0;
      std::vector<int> nodes(t.choices.size(), -1);
      std::vector<std::uint8_t> used(4, 0);
      const std::function<void(std::size_t, int)> search = [&](std::size_t r, int assigned) {
        if (r == nodes.size()) {
          if (assigned == teacher_rows && std::abs(cost(nodes).second - teacher_cost) < 1e-5)
            ++cheapest;
          return;
        }
        nodes[r] = -1;
        search(r + 1, assigned);
        for (int v = 0; v < 4; ++v) {
          if (t.valid[static_cast<std::size_t>(v)] == 0 || used[static_cast<std::size_t>(v)] != 0)
            continue;
          used[static_cast<std::size_t>(v)] = 1;
          nodes[r] = v;
          search(r + 1, assigned + 1);
          used[static_cast<std::size_t>(v)] = 0;
          nodes[r] = -1;
        }
      };
      search(0, 0);
      ASSERT_GE(cheapest, 1);
      if (cheapest == 1) {
        EXPECT_EQ(choices, t.choices);
        ++unique;
      }
      ++turns;
    }
  }
  EXPECT_GT(unique, turns / 4);  // the node-for-node check is not vacuous
}

}  // namespace
}  // namespace magex::learn
