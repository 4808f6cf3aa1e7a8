// SPDX-License-Identifier: MIT
#include "magex/learn/policy.hpp"

#include <algorithm>
#include <utility>

#include "magex/core/check.hpp"
#include "magex/learn/action_selection.hpp"

namespace magex::learn {
namespace {

// The network that decides by default: the one network, or a switched model's sparse half.
ChebGcn& first_network(std::variant<ChebGcn, SwitchedModel>& model) {
  if (auto* switched = std::get_if<SwitchedModel>(&model))
    return switched->sparse;
  return std::get<ChebGcn>(model);
}

}  // namespace

void QChooser::choose(const env::Turn& turn, std::span<const float> observations, int width,
                      const ScaledLaplacian& op, const NetworkOf& network_of, double epsilon,
                      Rng* rng, std::vector<int>& out) {
  const int rows = static_cast<int>(turn.agents.size());
  const int n = static_cast<int>(turn.valid.size());
  const auto size = static_cast<std::size_t>(n) * static_cast<std::size_t>(width);
  MAGEX_CHECK_EQ(observations.size(), static_cast<std::size_t>(rows) * size);
  MAGEX_CHECK(epsilon == 0.0 || rng != nullptr);
  states_.resize(static_cast<std::size_t>(rows));
  for (int r = 0; r < rows; ++r) {
    states_[static_cast<std::size_t>(r)] = Eigen::Map<const FeatureMatrix>(
        observations.data() + static_cast<std::size_t>(r) * size, n, width);
  }
  const std::span<const std::uint8_t> valid = turn.valid;
  out.assign(static_cast<std::size_t>(rows), -1);
  if (!turn.distinct) {
    MAGEX_CHECK_EQ(rows, 1);
    network_of(turn.agents.front()).q_values(op, states_.front(), workspace_, q_, valid);
    const std::span<const float> q(q_.data(), static_cast<std::size_t>(q_.size()));
    const std::optional<int> action =
        epsilon > 0.0 ? epsilon_greedy(q, valid, epsilon, *rng) : masked_argmax(q, valid);
    out.front() = action.value_or(-1);
    return;
  }
  out = greedy_joint_choice(
      [&](int r) -> const ChebGcn& { return network_of(turn.agents[static_cast<std::size_t>(r)]); },
      op, states_, valid, workspace_, q_, team_q_);
  if (!(epsilon > 0.0))
    return;
  nodes_.clear();
  for (int v = 0; v < n; ++v) {
    if (valid[static_cast<std::size_t>(v)] != 0)
      nodes_.push_back(v);
  }
  for (int r = 0; r < rows; ++r) {
    const int agent = turn.agents[static_cast<std::size_t>(r)];
    if (std::find(turn.idle.begin(), turn.idle.end(), agent) == turn.idle.end() ||
        !rng->bernoulli(epsilon))
      continue;
    free_.clear();
    for (int v : nodes_) {
      bool taken = false;
      for (int k = 0; k < rows && !taken; ++k)
        taken = k != r && out[static_cast<std::size_t>(k)] == v;
      if (!taken)
        free_.push_back(v);
    }
    if (!free_.empty())
      out[static_cast<std::size_t>(r)] = free_[rng->uniform_index(free_.size())];
  }
}

std::vector<int> greedy_joint_choice(const std::function<const ChebGcn&(int)>& network_of,
                                     const ScaledLaplacian& op,
                                     const std::vector<FeatureMatrix>& states,
                                     std::span<const std::uint8_t> valid, ChebGcn::Workspace& ws,
                                     ChebGcn::Vector& q, std::vector<float>& matrix) {
  const int rows = static_cast<int>(states.size());
  const int n = static_cast<int>(valid.size());
  std::vector<int> nodes;
  for (int v = 0; v < n; ++v) {
    if (valid[static_cast<std::size_t>(v)] != 0)
      nodes.push_back(v);
  }
  matrix.resize(static_cast<std::size_t>(rows) * static_cast<std::size_t>(n));
  for (int r = 0; r < rows; ++r) {
    network_of(r).q_values(op, states[static_cast<std::size_t>(r)], ws, q, valid);
    std::copy(q.data(), q.data() + n, matrix.begin() + static_cast<std::ptrdiff_t>(r) * n);
  }
  return max_q_assignment(matrix, rows, n, nodes);
}

Policy::Policy(ChebGcn network) : network_(std::move(network)) {}

Policy::Policy(std::variant<ChebGcn, SwitchedModel> model)
    : network_(std::move(first_network(model))) {
  if (auto* switched = std::get_if<SwitchedModel>(&model)) {
    crowded_network_ = std::move(switched->crowded);
    crowding_threshold_ = switched->threshold;
  }
}

Policy Policy::load(const std::filesystem::path& path,
                    const std::optional<ChebGcnConfig>& expected) {
  std::variant<ChebGcn, SwitchedModel> model = load_any_model(path, expected);
  const bool switched = std::holds_alternative<SwitchedModel>(model);
  Policy policy(std::move(model));
  if (switched || path.filename() != "model.json")
    return policy;  // no per-agent networks beside a switched model
  // A decentralised model: model-agent<k>.json beside model.json holds agent k's network (as
  // `magex train --mode decentralised` writes them), the same shape as agent 0's.
  for (int k = 1;; ++k) {
    const auto sibling = path.parent_path() / ("model-agent" + std::to_string(k) + ".json");
    if (!std::filesystem::exists(sibling))
      break;
    policy.agent_networks_.push_back(load_model(sibling, policy.network_.config()));
  }
  return policy;
}

const ChebGcn& Policy::network_for(int agent) const {
  if (crowded_)
    return *crowded_network_;
  if (agent >= 1 && agent <= static_cast<int>(agent_networks_.size()))
    return agent_networks_[static_cast<std::size_t>(agent - 1)];
  return network_;
}

env::DecisionRule Policy::decision() const {
  return env::parse_decision_rule(network_.config().decision);
}

void Policy::reset(int num_agents, int num_nodes) {
  crowded_ =
      crowded_network_.has_value() &&
      static_cast<double>(num_agents) >= crowding_threshold_ * static_cast<double>(num_nodes);
}

void Policy::act(const env::Turn& turn, std::span<const float> observations, int width,
                 const ScaledLaplacian& op, std::vector<int>& out) {
  chooser_.choose(
      turn, observations, width, op,
      [this](int agent) -> const ChebGcn& { return network_for(agent); }, 0.0, nullptr, out);
}

}  // namespace magex::learn
