// SPDX-License-Identifier: MIT
#include "magex/learn/imitation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "magex/core/binary_io.hpp"
#include "magex/core/check.hpp"
#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "magex/core/rng.hpp"
#include "magex/learn/action_selection.hpp"
#include "magex/learn/node_features.hpp"

namespace magex::learn {
namespace {

// `network` with the target semantics of the demonstrations' episodes.
ChebGcnConfig with_demo_semantics(ChebGcnConfig network,
                                  const std::shared_ptr<const Demonstrations>& demos) {
  MAGEX_CHECK(demos != nullptr);
  network.graph_target = demos->header.graph_target;
  network.graph_redecide = demos->header.graph_redecide;
  network.explored_rule = demos->header.explored_rule;
  return network;
}

constexpr const char* kCheckpointFormat = "magex-imitation-checkpoint";

// The rows of a turn that have something to learn from.
bool learnable(const DemoTurn& t, std::size_t row) {
  return t.choices[row] >= 0 || (t.has_values() && t.value_counts[row] > 0);
}

// Offsets of each row's values in a turn.
std::vector<int> value_offsets(const DemoTurn& t) {
  std::vector<int> out(t.agents.size() + 1, 0);
  for (std::size_t r = 0; r < t.value_counts.size(); ++r)
    out[r + 1] = out[r] + t.value_counts[r];
  return out;
}

void fill_state(const DemoTurn& t, std::size_t row, int features, FeatureMatrix& x) {
  x.resize(t.nodes, features);
  const std::size_t size = static_cast<std::size_t>(t.nodes) * static_cast<std::size_t>(features);
  std::copy_n(t.observations.begin() + static_cast<std::ptrdiff_t>(row * size), size, x.data());
}

}  // namespace

std::string to_string(ValueLoss loss) {
  return loss == ValueLoss::kSquared ? "squared" : "huber";
}

ValueLoss parse_value_loss(const std::string& name) {
  if (name == "squared")
    return ValueLoss::kSquared;
  if (name == "huber")
    return ValueLoss::kHuber;
  throw ConfigError("value_loss", name, "must be 'squared' or 'huber'");
}

void ImitationConfig::validate() const {
  network.validate();
  adam.validate();
  if (epochs < 1)
    throw ConfigError("epochs", std::to_string(epochs), "must be >= 1");
  if (batch_size < 1)
    throw ConfigError("batch", std::to_string(batch_size), "must be >= 1");
  if (!(temperature > 0.0) || !std::isfinite(temperature))
    throw ConfigError("temperature", std::to_string(temperature), "must be a finite number > 0");
  const auto weight = [](const char* key, double w) {
    if (!(w >= 0.0) || !std::isfinite(w))
      throw ConfigError(key, std::to_string(w), "must be a finite number >= 0");
  };
  weight("choice_weight", choice_weight);
  weight("value_weight", value_weight);
  weight("listwise_weight", listwise_weight);
  if (choice_weight == 0.0 && value_weight == 0.0 && listwise_weight == 0.0)
    throw ConfigError("choice_weight", "0", "some loss weight must be > 0");
  if (!(validation_fraction >= 0.0 && validation_fraction < 1.0))
    throw ConfigError("validation_fraction", std::to_string(validation_fraction),
                      "must be in [0, 1)");
}

double imitation_row_loss(const ImitationConfig& config, std::span<const double> q,
                          std::span<const std::uint8_t> valid, int choice,
                          std::span<const int> value_nodes, std::span<const float> values,
                          std::span<double> grad) {
  MAGEX_CHECK_EQ(q.size(), valid.size());
  MAGEX_CHECK_EQ(grad.size(), q.size());
  MAGEX_CHECK_EQ(value_nodes.size(), values.size());
  std::fill(grad.begin(), grad.end(), 0.0);
  const double t = config.temperature;
  double loss = 0.0;
  // Cross-entropy of the teacher's choice under softmax(Q / T) over the valid nodes.
  if (config.choice_weight > 0.0 && choice >= 0) {
    MAGEX_CHECK(valid[static_cast<std::size_t>(choice)] != 0);
    double top = -std::numeric_limits<double>::infinity();
    for (std::size_t v = 0; v < q.size(); ++v)
      if (valid[v] != 0)
        top = std::max(top, q[v] / t);
    double z = 0.0;
    for (std::size_t v = 0; v < q.size(); ++v)
      if (valid[v] != 0)
        z += std::exp(q[v] / t - top);
    const double log_z = top + std::log(z);
    loss += config.choice_weight * (log_z - q[static_cast<std::size_t>(choice)] / t);
    for (std::size_t v = 0; v < q.size(); ++v) {
      if (valid[v] == 0)
        continue;
      const double p = std::exp(q[v] / t - log_z);
      grad[v] += config.choice_weight * (p - (static_cast<int>(v) == choice ? 1.0 : 0.0)) / t;
    }
  }
  const std::size_t k = values.size();
  if (k == 0)
    return loss;
  // Regression of Q(s, v) on the teacher's values, mean over the row's candidates.
  if (config.value_weight > 0.0) {
    for (std::size_t i = 0; i < k; ++i) {
      const auto v = static_cast<std::size_t>(value_nodes[i]);
      const double d = q[v] - static_cast<double>(values[i]);
      double l = 0.0;
      double g = 0.0;
      if (config.value_loss == ValueLoss::kSquared || std::abs(d) <= 1.0) {
        l = 0.5 * d * d;
        g = d;
      } else {
        l = std::abs(d) - 0.5;
        g = d > 0 ? 1.0 : -1.0;
      }
      loss += config.value_weight * l / static_cast<double>(k);
      grad[v] += config.value_weight * g / static_cast<double>(k);
    }
  }
  // Listwise: cross-entropy between softmax(values / T) and softmax(Q / T) on the candidates.
  if (config.listwise_weight > 0.0 && k >= 2) {
    double top_y = -std::numeric_limits<double>::infinity();
    double top_q = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < k; ++i) {
      top_y = std::max(top_y, static_cast<double>(values[i]) / t);
      top_q = std::max(top_q, q[static_cast<std::size_t>(value_nodes[i])] / t);
    }
    double zy = 0.0;
    double zq = 0.0;
    for (std::size_t i = 0; i < k; ++i) {
      zy += std::exp(static_cast<double>(values[i]) / t - top_y);
      zq += std::exp(q[static_cast<std::size_t>(value_nodes[i])] / t - top_q);
    }
    const double log_zq = top_q + std::log(zq);
    for (std::size_t i = 0; i < k; ++i) {
      const auto v = static_cast<std::size_t>(value_nodes[i]);
      const double target = std::exp(static_cast<double>(values[i]) / t - top_y) / zy;
      const double p = std::exp(q[v] / t - log_zq);
      loss += config.listwise_weight * target * (log_zq - q[v] / t);
      grad[v] += config.listwise_weight * (p - target) / t;
    }
  }
  return loss;
}

std::pair<Demonstrations, std::vector<bool>> merge_demonstrations(Demonstrations a,
                                                                  Demonstrations b,
                                                                  const std::string& b_source) {
  if (a.header.graph_target != b.header.graph_target ||
      a.header.graph_redecide != b.header.graph_redecide ||
      a.header.explored_rule != b.header.explored_rule) {
    throw InputError(b_source, "recorded under target semantics '" + b.header.graph_target + "/" +
                                   b.header.graph_redecide +
                                   "', the training demonstrations under '" +
                                   a.header.graph_target + "/" + a.header.graph_redecide + "'");
  }
  if (a.header.feature_set != b.header.feature_set || a.header.features != b.header.features ||
      a.header.decision != b.header.decision)
    throw InputError(b_source, "recorded with feature set '" + b.header.feature_set +
                                   "' and decision rule '" + b.header.decision +
                                   "', the training demonstrations with '" + a.header.feature_set +
                                   "' and '" + a.header.decision + "'");
  std::vector<bool> from_b(a.episodes.size(), false);
  const auto offset = static_cast<std::uint32_t>(a.header.maps.size());
  for (DemoMap& m : b.header.maps)
    a.header.maps.push_back(std::move(m));
  for (DemoEpisode& e : b.episodes) {
    e.map += offset;
    a.episodes.push_back(std::move(e));
    from_b.push_back(true);
  }
  return {std::move(a), std::move(from_b)};
}

ImitationTrainer::ImitationTrainer(const ImitationConfig& config,
                                   std::shared_ptr<const Demonstrations> demos,
                                   std::optional<ChebGcn> initial,
                                   std::optional<std::vector<bool>> held_out)
    : config_(config),
      demos_(std::move(demos)),
      network_(initial ? std::move(*initial)
                       : ChebGcn(with_demo_semantics(config.network, demos_),
                                 mix_seed(config.seed, {hash_string("network")}))),
      adam_(config.adam, network_.parameter_count()) {
  config_.validate();
  MAGEX_CHECK(demos_ != nullptr);
  const DemoHeader& h = demos_->header;
  // The model records the target semantics the teacher's episodes were played under.
  config_.network = with_demo_semantics(config_.network, demos_);
  if (network_.config().graph_target != h.graph_target ||
      network_.config().graph_redecide != h.graph_redecide ||
      network_.config().explored_rule != h.explored_rule) {
    throw ConfigError("graph_target",
                      network_.config().graph_target + "/" + network_.config().graph_redecide,
                      "the initial network must be trained under the demonstrations' target "
                      "semantics ('" +
                          h.graph_target + "/" + h.graph_redecide + "')");
  }
  if (config_.network.feature_set != h.feature_set || config_.network.input_features != h.features)
    throw ConfigError("features", config_.network.feature_set,
                      "the demonstrations were recorded with feature set '" + h.feature_set +
                          "' (" + std::to_string(h.features) + " features)");
  if (!(network_.config() == config_.network))
    throw ConfigError("model", "the initial network", "must have the options' shape");
  if (!initial && (!config_.network.input_prior.empty() || config_.network.learned_prior))
    network_.zero_head();
  gradient_.assign(network_.parameter_count(), 0.0f);
  distinct_ = h.decision != "sequential";
  if (held_out)
    MAGEX_CHECK_EQ(held_out->size(), demos_->episodes.size());
  for (std::size_t e = 0; e < demos_->episodes.size(); ++e) {
    const DemoEpisode& episode = demos_->episodes[e];
    Rng held(mix_seed(config_.seed, {hash_string("validation"), episode.episode}));
    const bool validation =
        held_out ? (*held_out)[e] : held.uniform01() < config_.validation_fraction;
    for (std::size_t t = 0; t < episode.turns.size(); ++t) {
      const DemoTurn& turn = episode.turns[t];
      std::vector<std::uint8_t> seen(static_cast<std::size_t>(turn.nodes), 0);
      for (int choice : turn.choices) {
        if (choice < 0)
          continue;
        const auto v = static_cast<std::size_t>(choice);
        if (turn.valid[v] == 0 || (distinct_ && seen[v] != 0))
          throw InputError("demonstrations",
                           "episode " + std::to_string(episode.episode) + ", turn " +
                               std::to_string(t) + ": the teacher chose node " +
                               std::to_string(choice) +
                               (turn.valid[v] == 0 ? ", which the turn does not offer"
                                                   : " for two rows of a turn of distinct nodes"));
        seen[v] = 1;
      }
      bool any = false;
      for (std::size_t r = 0; r < turn.agents.size(); ++r)
        any = any || learnable(turn, r);
      for (std::size_t r = 0; r < turn.agents.size(); ++r) {
        // Under a distinct rule the rows the teacher left without a node stay: they compete
        // for the assigned nodes (batch_loss's column term).
        if (!learnable(turn, r) && !(distinct_ && any))
          continue;
        const ImitationSample s{static_cast<std::uint32_t>(e), static_cast<std::uint32_t>(t),
                                static_cast<std::uint32_t>(r)};
        (validation ? validation_ : train_).push_back(s);
      }
    }
  }
}

double ImitationTrainer::batch_loss(std::uint32_t map, std::span<const ImitationSample> samples,
                                    std::span<float> gradient, ChebGcn::Workspace& ws) const {
  const ScaledLaplacian& graph = *demos_->header.maps[map].graph;
  const int n = graph.nodes();
  const int features = config_.network.input_features;
  std::vector<FeatureMatrix> states(samples.size());
  std::vector<const FeatureMatrix*> pointers(samples.size());
  for (std::size_t b = 0; b < samples.size(); ++b) {
    const DemoTurn& t = demos_->episodes[samples[b].episode].turns[samples[b].turn];
    fill_state(t, samples[b].row, features, states[b]);
    pointers[b] = &states[b];
  }
  FeatureMatrix q;
  network_.forward_all(graph, pointers, ws, q);
  FeatureMatrix grad_q(static_cast<Eigen::Index>(samples.size()), n);
  std::vector<double> qd(static_cast<std::size_t>(n));
  std::vector<double> gd(static_cast<std::size_t>(n));
  double sum = 0.0;
  const double scale = 1.0 / static_cast<double>(samples.size());
  for (std::size_t b = 0; b < samples.size(); ++b) {
    const DemoTurn& t = demos_->episodes[samples[b].episode].turns[samples[b].turn];
    const std::size_t r = samples[b].row;
    for (int v = 0; v < n; ++v)
      qd[static_cast<std::size_t>(v)] = q(static_cast<Eigen::Index>(b), v);
    std::span<const int> nodes;
    std::span<const float> values;
    if (t.has_values()) {
      const std::vector<int> offsets = value_offsets(t);
      nodes = std::span<const int>(t.value_nodes)
                  .subspan(static_cast<std::size_t>(offsets[r]),
                           static_cast<std::size_t>(t.value_counts[r]));
      values = std::span<const float>(t.values).subspan(
          static_cast<std::size_t>(offsets[r]), static_cast<std::size_t>(t.value_counts[r]));
    }
    // Under a rule of distinct nodes the teacher's choices form one assignment: row r's choice
    // is scored against the valid nodes that no other row of the turn was given (the
    // assignment's pseudo-likelihood), as an optimal assignment's row is the best of those.
    std::span<const std::uint8_t> mask = t.valid;
    if (distinct_) {
      mask_.assign(t.valid.begin(), t.valid.end());
      for (std::size_t o = 0; o < t.choices.size(); ++o)
        if (o != r && t.choices[o] >= 0)
          mask_[static_cast<std::size_t>(t.choices[o])] = 0;
      mask = mask_;
    }
    sum += imitation_row_loss(config_, qd, mask, t.choices[r], nodes, values, gd);
    for (int v = 0; v < n; ++v)
      grad_q(static_cast<Eigen::Index>(b), v) =
          static_cast<float>(gd[static_cast<std::size_t>(v)] * scale);
  }
  // Column term (distinct rules): the node the teacher gave row r goes to r rather than to a row
  // it left without a node: cross-entropy of r under softmax(Q(s_x, v) / T) over x in {r} and
  // those rows, the assignment's other single-move condition.
  if (distinct_ && config_.choice_weight > 0.0) {
    const double t = config_.temperature;
    for (std::size_t i = 0; i < samples.size();) {
      std::size_t j = i + 1;
      while (j < samples.size() && samples[j].episode == samples[i].episode &&
             samples[j].turn == samples[i].turn)
        ++j;
      const DemoTurn& turn = demos_->episodes[samples[i].episode].turns[samples[i].turn];
      std::vector<std::size_t> free;
      for (std::size_t b = i; b < j; ++b)
        if (turn.choices[samples[b].row] < 0)
          free.push_back(b);
      for (std::size_t b = i; b < j && !free.empty(); ++b) {
        const int v = turn.choices[samples[b].row];
        if (v < 0)
          continue;
        double top = q(static_cast<Eigen::Index>(b), v) / t;
        for (std::size_t x : free)
          top = std::max(top, static_cast<double>(q(static_cast<Eigen::Index>(x), v)) / t);
        double z = std::exp(q(static_cast<Eigen::Index>(b), v) / t - top);
        for (std::size_t x : free)
          z += std::exp(q(static_cast<Eigen::Index>(x), v) / t - top);
        const double log_z = top + std::log(z);
        sum += config_.choice_weight * (log_z - q(static_cast<Eigen::Index>(b), v) / t);
        const auto add = [&](std::size_t x, double target) {
          const double p = std::exp(q(static_cast<Eigen::Index>(x), v) / t - log_z);
          grad_q(static_cast<Eigen::Index>(x), v) +=
              static_cast<float>(config_.choice_weight * (p - target) / t * scale);
        };
        add(b, 1.0);
        for (std::size_t x : free)
          add(x, 0.0);
      }
      i = j;
    }
  }
  if (!gradient.empty())
    network_.backward_all(graph, grad_q, ws, gradient);
  return sum;
}

double ImitationTrainer::mean_loss(std::span<const ImitationSample> samples) const {
  if (samples.empty())
    return 0.0;
  std::map<std::uint32_t, std::vector<ImitationSample>> by_map;
  for (const ImitationSample& s : samples)
    by_map[demos_->episodes[s.episode].map].push_back(s);
  double sum = 0.0;
  const auto batch = static_cast<std::size_t>(config_.batch_size);
  for (const auto& [map, list] : by_map) {
    for (std::size_t i = 0; i < list.size();) {
      std::size_t j = std::min(i + batch, list.size());
      while (j < list.size() && list[j].episode == list[j - 1].episode &&
             list[j].turn == list[j - 1].turn)
        ++j;  // whole turns
      sum +=
          batch_loss(map, std::span<const ImitationSample>(list).subspan(i, j - i), {}, workspace_);
      i = j;
    }
  }
  return sum / static_cast<double>(samples.size());
}

ImitationEpoch ImitationTrainer::evaluate() const {
  ImitationEpoch out;
  out.epoch = epoch_;
  out.train_rows = static_cast<std::int64_t>(train_.size());
  out.validation_rows = static_cast<std::int64_t>(validation_.size());
  out.validation_loss = mean_loss(validation_);
  // Agreement: the student's decision at each held-out turn, as the planner makes it.
  const bool distinct = demos_->header.decision != "sequential";
  const int features = config_.network.input_features;
  std::int64_t agree = 0;
  std::int64_t labelled = 0;
  std::uint32_t last_episode = std::numeric_limits<std::uint32_t>::max();
  std::uint32_t last_turn = std::numeric_limits<std::uint32_t>::max();
  std::vector<FeatureMatrix> states;
  std::vector<const FeatureMatrix*> pointers;
  std::vector<float> qrows;
  std::vector<int> nodes;
  FeatureMatrix q;
  for (const ImitationSample& s : validation_) {
    if (s.episode == last_episode && s.turn == last_turn)
      continue;
    last_episode = s.episode;
    last_turn = s.turn;
    const DemoEpisode& episode = demos_->episodes[s.episode];
    const DemoTurn& t = episode.turns[s.turn];
    const ScaledLaplacian& graph = *demos_->header.maps[episode.map].graph;
    const int rows = t.rows();
    states.resize(static_cast<std::size_t>(rows));
    pointers.resize(static_cast<std::size_t>(rows));
    for (int r = 0; r < rows; ++r) {
      fill_state(t, static_cast<std::size_t>(r), features, states[static_cast<std::size_t>(r)]);
      pointers[static_cast<std::size_t>(r)] = &states[static_cast<std::size_t>(r)];
    }
    network_.forward_all(graph, pointers, workspace_, q);
    std::vector<int> decided(static_cast<std::size_t>(rows), -1);
    if (distinct && rows > 1) {
      nodes.clear();
      for (int v = 0; v < t.nodes; ++v)
        if (t.valid[static_cast<std::size_t>(v)] != 0)
          nodes.push_back(v);
      qrows.assign(q.data(), q.data() + q.size());
      decided = max_q_assignment(qrows, rows, t.nodes, nodes);
    } else {
      for (int r = 0; r < rows; ++r) {
        const std::span<const float> row(q.data() + static_cast<std::ptrdiff_t>(r) * t.nodes,
                                         static_cast<std::size_t>(t.nodes));
        decided[static_cast<std::size_t>(r)] = masked_argmax(row, t.valid).value_or(-1);
      }
    }
    for (int r = 0; r < rows; ++r) {
      if (t.choices[static_cast<std::size_t>(r)] < 0)
        continue;
      ++labelled;
      if (decided[static_cast<std::size_t>(r)] == t.choices[static_cast<std::size_t>(r)])
        ++agree;
    }
  }
  out.validation_agreement =
      labelled == 0 ? 0.0 : static_cast<double>(agree) / static_cast<double>(labelled);
  return out;
}

ImitationEpoch ImitationTrainer::run_epoch() {
  Rng rng(
      mix_seed(config_.seed, {hash_string("imitation-epoch"), static_cast<std::uint64_t>(epoch_)}));
  std::map<std::uint32_t, std::vector<ImitationSample>> by_map;
  for (const ImitationSample& s : train_)
    by_map[demos_->episodes[s.episode].map].push_back(s);
  struct Batch {
    std::uint32_t map;
    std::size_t begin;
    std::size_t count;
  };
  std::vector<Batch> batches;
  const auto size = static_cast<std::size_t>(config_.batch_size);
  for (auto& [map, list] : by_map) {
    // Whole turns, shuffled, packed into minibatches of at least `size` rows.
    std::vector<std::pair<std::size_t, std::size_t>> units;
    for (std::size_t i = 0; i < list.size();) {
      std::size_t j = i + 1;
      while (j < list.size() && list[j].episode == list[i].episode && list[j].turn == list[i].turn)
        ++j;
      units.emplace_back(i, j - i);
      i = j;
    }
    rng.shuffle(units);
    std::vector<ImitationSample> ordered;
    ordered.reserve(list.size());
    std::size_t begin = 0;
    for (const auto& [at, count] : units) {
      ordered.insert(ordered.end(), list.begin() + static_cast<std::ptrdiff_t>(at),
                     list.begin() + static_cast<std::ptrdiff_t>(at + count));
      if (ordered.size() - begin >= size) {
        batches.push_back({map, begin, ordered.size() - begin});
        begin = ordered.size();
      }
    }
    if (ordered.size() > begin)
      batches.push_back({map, begin, ordered.size() - begin});
    list = std::move(ordered);
  }
  rng.shuffle(batches);
  double sum = 0.0;
  for (const Batch& b : batches) {
    std::fill(gradient_.begin(), gradient_.end(), 0.0f);
    const std::span<const ImitationSample> samples =
        std::span<const ImitationSample>(by_map[b.map]).subspan(b.begin, b.count);
    sum += batch_loss(b.map, samples, gradient_, workspace_);
    adam_.step(network_.parameters(), gradient_);
  }
  ++epoch_;
  ImitationEpoch out = evaluate();
  out.train_loss = train_.empty() ? 0.0 : sum / static_cast<double>(train_.size());
  return out;
}

namespace {
std::string identity(const ImitationConfig& c, const Demonstrations& d) {
  std::ostringstream out;
  out << c.network.feature_set << ' ' << c.network.chebyshev_order << ' '
      << c.network.layer_widths.size() << ' ' << c.network.learned_prior << ' '
      << c.network.state_value << ' ' << c.seed << ' ' << c.batch_size << ' ' << c.temperature
      << ' ' << c.choice_weight << ' ' << c.value_weight << ' ' << c.listwise_weight << ' '
      << c.validation_fraction << ' ' << c.adam.learning_rate << ' ' << d.episodes.size();
  for (int w : c.network.layer_widths)
    out << ' ' << w;
  return out.str();
}
}  // namespace

void ImitationTrainer::save_checkpoint(const std::filesystem::path& path) const {
  BinaryWriter w;
  w.put_string(kCheckpointFormat);
  w.put_string(identity(config_, *demos_));
  w.put<std::int32_t>(epoch_);
  w.put_span(network_.parameters());
  w.put<std::int64_t>(adam_.steps());
  w.put_span(adam_.first_moment());
  w.put_span(adam_.second_moment());
  write_file_atomic(path, w.bytes());
}

void ImitationTrainer::load_checkpoint(const std::filesystem::path& path) {
  BinaryReader r(read_file(path), path.string(), "not a usable imitation checkpoint");
  if (r.get_string(64) != kCheckpointFormat)
    r.fail("format is not '" + std::string(kCheckpointFormat) + "'");
  if (r.get_string(4096) != identity(config_, *demos_))
    r.fail("written by a run with other settings or demonstrations");
  const auto epoch = r.get<std::int32_t>();
  const std::size_t count = network_.parameter_count();
  const auto params = r.get_vector<float>(count);
  const auto steps = r.get<std::int64_t>();
  const auto first = r.get_vector<float>(count);
  const auto second = r.get_vector<float>(count);
  if (params.size() != count || first.size() != count || second.size() != count || !r.at_end())
    r.fail("sizes do not fit the network");
  std::copy(params.begin(), params.end(), network_.parameters().begin());
  adam_.restore(steps, first, second);
  epoch_ = epoch;
}

}  // namespace magex::learn
