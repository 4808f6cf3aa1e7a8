// SPDX-License-Identifier: MIT
#include "magex/learn/dqn_learner.hpp"

#include <algorithm>
#include <limits>
#include <string>
#include <utility>

#include "magex/core/check.hpp"
#include "magex/core/error.hpp"
#include "magex/learn/action_selection.hpp"

#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

namespace magex::learn {
namespace {

// Adam's first moments of parameters whose gradient is zero (dead ReLUs) decay by 0.9 per update
// into subnormal floats within a few hundred updates, and subnormal arithmetic is 10-100 times
// slower on x86. Flush-to-zero and denormals-are-zero for the duration of an update; the caller's
// floating-point mode is restored on exit. Affects only values below 1.2e-38.
class FlushSubnormals {
 public:
#if defined(__SSE2__)
  FlushSubnormals() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | 0x8040u); }
  ~FlushSubnormals() { _mm_setcsr(saved_); }

 private:
  unsigned int saved_;
#endif
};

}  // namespace

void DqnConfig::validate() const {
  adam.validate();
  if (!(huber_delta > 0.0)) {
    throw ConfigError("huber_delta", std::to_string(huber_delta), "must be > 0");
  }
  if (batch_size < 1) throw ConfigError("batch_size", std::to_string(batch_size), "must be >= 1");
  if (replay_capacity < 1) {
    throw ConfigError("replay_capacity", std::to_string(replay_capacity), "must be >= 1");
  }
  if (target_sync_updates < 1) {
    throw ConfigError("target_sync_updates", std::to_string(target_sync_updates), "must be >= 1");
  }
  if (!(discount >= 0.0 && discount <= 1.0)) {
    throw ConfigError("discount", std::to_string(discount), "must be in [0, 1]");
  }
}

DqnLearner::DqnLearner(const ChebGcnConfig& network, const DqnConfig& config, std::uint64_t seed)
    : DqnLearner(ChebGcn(network, seed), config) {}

DqnLearner::DqnLearner(ChebGcn network, const DqnConfig& config)
    : config_(config),
      online_(std::move(network)),
      target_(online_),
      adam_(config.adam, online_.parameter_count()),
      gradient_(online_.parameter_count(), 0.0f) {
  config_.validate();
}

void DqnLearner::sync_target() {
  std::copy(online_.parameters().begin(), online_.parameters().end(),
            target_.parameters().begin());
}

void DqnLearner::group_by_graph(std::span<const Transition* const> batch) {
  group_graphs_.clear();
  group_of_.resize(batch.size());
  for (std::size_t i = 0; i < batch.size(); ++i) {
    const ScaledLaplacian* graph = batch[i]->graph.get();
    MAGEX_CHECK(graph != nullptr);
    const auto found = std::find(group_graphs_.begin(), group_graphs_.end(), graph);
    group_of_[i] = static_cast<int>(found - group_graphs_.begin());
    if (found == group_graphs_.end()) group_graphs_.push_back(graph);
  }
  if (group_members_.size() < group_graphs_.size()) group_members_.resize(group_graphs_.size());
  for (std::size_t g = 0; g < group_graphs_.size(); ++g) group_members_[g].clear();
  for (std::size_t i = 0; i < batch.size(); ++i) group_members_[group_of_[i]].push_back(static_cast<int>(i));
}

void DqnLearner::td_targets(std::span<const Transition* const> batch, std::span<float> targets) {
  MAGEX_CHECK_EQ(targets.size(), batch.size());
  group_by_graph(batch);
  for (std::size_t g = 0; g < group_graphs_.size(); ++g) {
    const ScaledLaplacian& graph = *group_graphs_[g];
    const int n = graph.nodes();
    // Terminal transitions need no bootstrap, so only the others enter the forward pass.
    members_.clear();
    states_.clear();
    masks_.clear();
    for (int i : group_members_[g]) {
      targets[i] = batch[i]->reward;
      if (!batch[i]->done) {
        members_.push_back(i);
        states_.push_back(&batch[i]->next_state);
        masks_.emplace_back(batch[i]->next_valid);
      }
    }
    if (members_.empty()) continue;
    // With masking, invalid nodes never enter the max, so they need not be evaluated.
    const std::span<const std::span<const std::uint8_t>> masks =
        config_.mask_invalid_actions ? std::span<const std::span<const std::uint8_t>>(masks_)
                                     : std::span<const std::span<const std::uint8_t>>();
    target_.q_values_batch(graph, states_, eval_workspace_, q_next_, masks);
    if (config_.double_dqn) {
      online_.q_values_batch(graph, states_, eval_online_workspace_, q_next_online_, masks);
    }
    for (std::size_t j = 0; j < members_.size(); ++j) {
      const Transition& t = *batch[members_[j]];
      const std::span<const std::uint8_t> valid =
          config_.mask_invalid_actions ? std::span<const std::uint8_t>(t.next_valid)
                                       : std::span<const std::uint8_t>();
      const std::span<const float> q_target(&q_next_(static_cast<Eigen::Index>(j), 0),
                                            static_cast<std::size_t>(n));
      std::optional<float> value;
      if (config_.double_dqn) {
        const std::span<const float> q_online(&q_next_online_(static_cast<Eigen::Index>(j), 0),
                                              static_cast<std::size_t>(n));
        const std::optional<int> best = masked_argmax(q_online, valid);
        if (best) value = q_target[static_cast<std::size_t>(*best)];
      } else {
        value = masked_max(q_target, valid);
      }
      // With a state value the Q-values above are advantages; the target's V(s') completes them.
      if (value) *value += target_.state_value(t.next_state);
      targets[members_[j]] += t.discount * value.value_or(0.0f);
    }
  }
}

double DqnLearner::update(std::span<const Transition* const> batch) {
  MAGEX_CHECK(!batch.empty());
  const FlushSubnormals flush;
  targets_.resize(batch.size());
  q_.resize(batch.size());
  grad_q_.resize(batch.size());
  td_targets(batch, targets_);  // also groups the batch by graph
  if (train_workspaces_.size() < group_graphs_.size()) train_workspaces_.resize(group_graphs_.size());
  for (std::size_t g = 0; g < group_graphs_.size(); ++g) {
    states_.clear();
    actions_.clear();
    for (int i : group_members_[g]) {
      states_.push_back(&batch[i]->state);
      actions_.push_back(batch[i]->action);
    }
    online_.forward_chosen(*group_graphs_[g], states_, actions_, train_workspaces_[g], q_chosen_);
    for (std::size_t j = 0; j < group_members_[g].size(); ++j) {
      q_[group_members_[g][j]] = q_chosen_(static_cast<Eigen::Index>(j));
    }
  }
  const double loss = td_loss(config_.loss, q_, targets_, grad_q_, config_.huber_delta);
  std::fill(gradient_.begin(), gradient_.end(), 0.0f);
  for (std::size_t g = 0; g < group_graphs_.size(); ++g) {
    q_chosen_.resize(static_cast<Eigen::Index>(group_members_[g].size()));
    for (std::size_t j = 0; j < group_members_[g].size(); ++j) {
      q_chosen_(static_cast<Eigen::Index>(j)) = grad_q_[group_members_[g][j]];
    }
    online_.backward_chosen(*group_graphs_[g],
                            std::span<const float>(q_chosen_.data(), group_members_[g].size()),
                            train_workspaces_[g], gradient_);
  }
  last_gradient_norm_ = adam_.step(online_.parameters(), gradient_);
  ++updates_;
  if (updates_ % config_.target_sync_updates == 0) sync_target();
  return loss;
}

bool adds_only_a_constant(const ChebGcn& network, const ReplayBuffer& memory,
                          std::size_t samples) {
  const std::size_t count = std::min(samples, memory.size());
  if (count == 0) return false;
  // The prior's term alone: the same network with its head zeroed, so that the two Q-values
  // differ by the learned part, with the prior computed by the same code.
  ChebGcn prior_only = network;
  prior_only.zero_head();
  ChebGcnWorkspace<float> ws;
  ChebGcn::Vector q;
  ChebGcn::Vector q_prior;
  float low = std::numeric_limits<float>::infinity();
  float high = -std::numeric_limits<float>::infinity();
  float scale = 1.0f;
  for (std::size_t i = 0; i < count; ++i) {
    const Transition& t = memory.at(i);
    network.q_values(*t.graph, t.state, ws, q);
    prior_only.q_values(*t.graph, t.state, ws, q_prior);
    const ChebGcn::Vector learned = q - q_prior;
    low = std::min(low, learned.minCoeff());
    high = std::max(high, learned.maxCoeff());
    scale = std::max(scale, learned.cwiseAbs().maxCoeff());
  }
  return high - low <= 1e-5f * scale;
}

}  // namespace magex::learn
