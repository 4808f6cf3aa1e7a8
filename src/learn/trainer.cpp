// SPDX-License-Identifier: MIT
#include "magex/learn/trainer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>
#include <optional>
#include <string_view>
#include <utility>

#include "magex/core/check.hpp"
#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "magex/core/rng.hpp"
#include "magex/learn/action_selection.hpp"
#include "magex/learn/magdqn_planner.hpp"
#include "magex/plan/hungarian_planner.hpp"

namespace magex::learn {
namespace {

template <typename Enum, std::size_t N>
Enum parse_named(const std::string& key, const std::string& text,
                 const std::pair<const char*, Enum> (&names)[N]) {
  std::string known;
  for (const auto& [name, value] : names) {
    if (text == name)
      return value;
    known += (known.empty() ? "" : ", ") + std::string(name);
  }
  throw ConfigError(key, text, "must be one of " + known);
}

constexpr std::pair<const char*, RewardKind> kRewards[] = {
    {"team", RewardKind::kTeam},
    {"agent", RewardKind::kAgent},
    {"distance", RewardKind::kDistance},
    {"team-distance", RewardKind::kTeamDistance},
    {"team-mean-distance", RewardKind::kTeamMeanDistance}};
constexpr std::pair<const char*, DiscountMode> kDiscounts[] = {
    {"decision", DiscountMode::kPerDecision}, {"elapsed", DiscountMode::kElapsed}};
constexpr std::pair<const char*, TrainMode> kModes[] = {
    {"centralised", TrainMode::kCentralised}, {"decentralised", TrainMode::kDecentralised}};

template <typename Enum, std::size_t N>
std::string name_of(Enum value, const std::pair<const char*, Enum> (&names)[N]) {
  for (const auto& [name, v] : names) {
    if (v == value)
      return name;
  }
  return "?";
}

// Free cells inside some segment: the cells a start may be drawn from.
std::vector<Cell> start_cells(const TrainingMap& m) {
  std::vector<Cell> cells;
  for (int y = 0; y < m.graph->height; ++y) {
    for (int x = 0; x < m.graph->width; ++x) {
      const Cell c{x, y};
      if (m.graph->label(c) >= 0 && m.map->is_free(c))
        cells.push_back(c);
    }
  }
  return cells;
}

// Binary checkpoint helpers.
class Writer {
 public:
  template <typename T>
  void put(const T& value) {
    const auto* p = reinterpret_cast<const char*>(&value);
    data_.append(p, sizeof(T));
  }
  template <typename T>
  void put_span(std::span<const T> values) {
    put<std::uint64_t>(values.size());
    data_.append(reinterpret_cast<const char*>(values.data()), values.size_bytes());
  }
  void put_string(const std::string& s) { put_span(std::span<const char>(s.data(), s.size())); }
  const std::string& data() const { return data_; }

 private:
  std::string data_;
};

class Reader {
 public:
  Reader(std::string data, std::filesystem::path path)
      : data_(std::move(data)), path_(std::move(path)) {}
  template <typename T>
  T get() {
    need(sizeof(T));
    T value;
    std::memcpy(&value, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }
  template <typename T>
  std::vector<T> get_vector(std::uint64_t max_count) {
    const auto count = get<std::uint64_t>();
    if (count > max_count)
      fail("implausible element count " + std::to_string(count));
    need(count * sizeof(T));
    std::vector<T> out(count);
    if (count > 0)
      std::memcpy(out.data(), data_.data() + pos_, count * sizeof(T));
    pos_ += count * sizeof(T);
    return out;
  }
  std::string get_string() {
    const auto v = get_vector<char>(1 << 20);
    return std::string(v.begin(), v.end());
  }
  bool at_end() const { return pos_ == data_.size(); }
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(path_.string(), "not a usable training checkpoint: " + what);
  }

 private:
  void need(std::uint64_t bytes) const {
    if (bytes > data_.size() - pos_)
      fail("truncated");
  }
  std::string data_;
  std::filesystem::path path_;
  std::size_t pos_ = 0;
};

constexpr std::string_view kCheckpointMagic = "magex-train-checkpoint";
constexpr std::uint32_t kCheckpointVersion = 1;

}  // namespace

std::string to_string(RewardKind kind) {
  return name_of(kind, kRewards);
}
RewardKind parse_reward(const std::string& name) {
  return parse_named("reward", name, kRewards);
}
std::string to_string(DiscountMode mode) {
  return name_of(mode, kDiscounts);
}
DiscountMode parse_discount_mode(const std::string& name) {
  return parse_named("discount_mode", name, kDiscounts);
}
std::string to_string(TrainMode mode) {
  return name_of(mode, kModes);
}
TrainMode parse_train_mode(const std::string& name) {
  return parse_named("mode", name, kModes);
}

void TrainConfig::validate() const {
  network.validate();
  parse_feature_set(network.feature_set);
  dqn.validate();
  if (episodes < 1)
    throw ConfigError("episodes", std::to_string(episodes), "must be >= 1");
  epsilon().validate();
  if (agents_min < 1 || agents_max < agents_min) {
    throw ConfigError("agents", std::to_string(agents_min) + "-" + std::to_string(agents_max),
                      "must be 1 <= min <= max");
  }
  if (!(min_agents_per_node >= 0.0) || !std::isfinite(min_agents_per_node)) {
    throw ConfigError("min_agents_per_node", std::to_string(min_agents_per_node),
                      "must be a finite number of agents per node >= 0");
  }
  if (!(coverage_weight >= 0.0) || !std::isfinite(coverage_weight)) {
    throw ConfigError("coverage_weight", std::to_string(coverage_weight), "must be >= 0");
  }
  if (!std::isfinite(terminal_bonus)) {
    throw ConfigError("terminal_bonus", std::to_string(terminal_bonus), "must be finite");
  }
  if (max_decisions < 0) {
    throw ConfigError("max_decisions", std::to_string(max_decisions), "must be >= 0");
  }
  if (!train_decision.empty() && !is_decision_rule(train_decision)) {
    throw ConfigError("train_decision", train_decision, "must be 'sequential', 'joint' or 'team'");
  }
  if (updates_per_transition < 0) {
    throw ConfigError("updates_per_transition", std::to_string(updates_per_transition),
                      "must be >= 0");
  }
  if (n_step < 0) {
    throw ConfigError(
        "n_step", std::to_string(n_step),
        "must be >= 1 (transitions per return) or 0 (the return to the episode's end)");
  }
  if (learning_rate_end && !(*learning_rate_end > 0.0 && std::isfinite(*learning_rate_end))) {
    throw ConfigError("learning_rate_end", std::to_string(*learning_rate_end),
                      "must be a finite learning rate > 0");
  }
  planner.validate();
  sim.validate();
}

EpsilonSchedule TrainConfig::epsilon() const {
  EpsilonSchedule s;
  s.start = epsilon_start;
  s.end = epsilon_end;
  s.episodes = episodes;
  return s;
}

double TrainConfig::learning_rate(std::int64_t episode) const {
  if (!learning_rate_end)
    return dqn.adam.learning_rate;
  return linear_schedule(dqn.adam.learning_rate, *learning_rate_end, episodes, episode);
}

// One episode's bookkeeping: the decision hook that closes and opens transitions.
class Trainer::Session final : public DecisionHook {
 public:
  Session(const Trainer& trainer, Trainer* learning, std::size_t map_index, int agents,
          double epsilon, Rng& rng)
      : trainer_(&trainer),
        learning_(learning),
        map_(map_index),
        epsilon_(epsilon),
        rng_(&rng),
        open_(static_cast<std::size_t>(agents)),
        own_cells_(static_cast<std::size_t>(agents), 0.0),
        pending_(static_cast<std::size_t>(agents)),
        last_distance_(static_cast<std::size_t>(agents), 0.0) {}

  std::optional<int> choose(const sim::World& world, int agent, const FeatureMatrix& state,
                            std::span<const std::uint8_t> valid) override {
    close(agent, world.time(), &state, valid, /*done=*/false, 0.0);
    const ChebGcn& net = trainer_->network(trainer_->network_for(agent));
    net.q_values(*trainer_->operators_[map_], state, workspace_, q_, valid);
    const std::span<const float> q(q_.data(), static_cast<std::size_t>(q_.size()));
    const std::optional<int> action =
        epsilon_ > 0.0 ? epsilon_greedy(q, valid, epsilon_, *rng_) : masked_argmax(q, valid);
    if (action)
      open(world, agent, state, *action);
    else
      flush(agent);  // its next transition will not start from this s'
    return action;
  }

  // The joint and team rules: the greedy assignment over the agents' Q-values; each idle agent
  // then explores with probability epsilon (a uniformly random valid node no other row got). A
  // transition runs from one choice of a node to the next choice of another node (or the end),
  // so an agent that keeps its target at an event continues its transition.
  std::vector<int> choose_jointly(const sim::World& world, std::span<const int> agents,
                                  std::span<const int> idle,
                                  const std::vector<FeatureMatrix>& states,
                                  std::span<const std::uint8_t> valid) override {
    const int rows = static_cast<int>(agents.size());
    const int n = static_cast<int>(valid.size());
    nodes_.clear();
    for (int v = 0; v < n; ++v) {
      if (valid[static_cast<std::size_t>(v)] != 0)
        nodes_.push_back(v);
    }
    std::vector<int> choice = greedy_joint_choice(
        [&](int r) -> const ChebGcn& {
          return trainer_->network(trainer_->network_for(agents[static_cast<std::size_t>(r)]));
        },
        *trainer_->operators_[map_], states, valid, workspace_, q_, team_q_);
    if (epsilon_ > 0.0) {
      for (int r = 0; r < rows; ++r) {
        const int agent = agents[static_cast<std::size_t>(r)];
        if (std::find(idle.begin(), idle.end(), agent) == idle.end() || !rng_->bernoulli(epsilon_))
          continue;
        free_.clear();
        for (int v : nodes_) {
          bool taken = false;
          for (int k = 0; k < rows && !taken; ++k)
            taken = k != r && choice[static_cast<std::size_t>(k)] == v;
          if (!taken)
            free_.push_back(v);
        }
        if (!free_.empty())
          choice[static_cast<std::size_t>(r)] = free_[rng_->uniform_index(free_.size())];
      }
    }
    for (int r = 0; r < rows; ++r) {
      const int agent = agents[static_cast<std::size_t>(r)];
      const int node = choice[static_cast<std::size_t>(r)];
      const Open& o = open_[static_cast<std::size_t>(agent)];
      if (node < 0 || (o.active && o.action == node))
        continue;
      close(agent, world.time(), &states[static_cast<std::size_t>(r)], valid, /*done=*/false, 0.0);
      open(world, agent, states[static_cast<std::size_t>(r)], node);
    }
    return choice;
  }

  // Credits each newly detected cell to the agent that detected it: detection happens when an
  // agent enters a cell, so the cells first detected now, within the sensor range of an agent
  // that moved since the last event, are that agent's (the lowest index on a tie).
  void on_event(const sim::World& world) override {
    const double now = world.time();
    const int r = world.lidar().range_cells();
    const map::GridMap& m = world.map();
    if (credited_.empty()) {
      credited_.assign(m.width() * static_cast<std::size_t>(m.height()), 0);
      positions_.assign(open_.size(), world.start());
    }
    for (int j = 0; j < world.num_agents(); ++j) {
      const Cell p = world.agent(j).position;
      if (p == positions_[static_cast<std::size_t>(j)])
        continue;
      positions_[static_cast<std::size_t>(j)] = p;
      for (int y = std::max(0, p.y - r); y <= std::min(m.height() - 1, p.y + r); ++y) {
        for (int x = std::max(0, p.x - r); x <= std::min(m.width() - 1, p.x + r); ++x) {
          const std::size_t idx = m.index(Cell{x, y});
          if (credited_[idx] || world.first_detected()[idx] != now)
            continue;
          credited_[idx] = 1;
          own_cells_[static_cast<std::size_t>(j)] += 1.0;
        }
      }
    }
    sync(world);
  }

  void on_all_explored(const sim::World& world) override {
    on_event(world);
    close_all(world.time(), config().terminal_bonus);
  }

  // Closes what is still open after the episode (a cap was hit): terminal, no bonus.
  void finish() { close_all(last_time_, 0.0); }

  double episode_return() const { return return_; }
  std::int64_t transitions() const { return transitions_; }
  std::int64_t updates() const { return updates_; }
  double mean_loss() const { return updates_ == 0 ? 0.0 : loss_sum_ / updates_; }
  std::vector<TransitionRecord>& records() { return records_; }
  /// Collect closed transitions into `out` instead of learning (an actor's episode).
  void set_collect(std::vector<CollectedTransition>* out) { collect_ = out; }

 private:
  struct Open {
    bool active = false;
    FeatureMatrix state;
    int action = 0;
    double time = 0.0;
    double distance = 0.0;
    double team_distance = 0.0;  ///< summed over the team
    double team_cells = 0.0;
    double own_cells = 0.0;
  };

  const TrainConfig& config() const { return trainer_->config_; }

  static double sum_of(const std::vector<double>& distances) {
    double sum = 0.0;
    for (double d : distances)
      sum += d;
    return sum;
  }

  void open(const sim::World& world, int agent, const FeatureMatrix& state, int action) {
    Open& o = open_[static_cast<std::size_t>(agent)];
    o.active = true;
    o.state = state;
    o.action = action;
    o.time = world.time();
    o.distance = world.agent(agent).distance;
    o.team_distance = 0.0;
    for (int j = 0; j < world.num_agents(); ++j)
      o.team_distance += world.agent(j).distance;
    o.team_cells = static_cast<double>(world.detected_count());
    o.own_cells = own_cells_[static_cast<std::size_t>(agent)];
  }

  void sync(const sim::World& world) {
    for (int j = 0; j < world.num_agents(); ++j) {
      last_distance_[static_cast<std::size_t>(j)] = world.agent(j).distance;
    }
    last_detected_ = static_cast<double>(world.detected_count());
    last_time_ = world.time();
  }

  void close_all(double time, double bonus) {
    for (std::size_t i = 0; i < open_.size(); ++i) {
      close(static_cast<int>(i), time, nullptr, {}, /*done=*/true, bonus);
    }
  }

  void close(int agent, double time, const FeatureMatrix* next, std::span<const std::uint8_t> valid,
             bool done, double bonus) {
    Open& o = open_[static_cast<std::size_t>(agent)];
    if (!o.active)
      return;
    o.active = false;
    const double d_scale = trainer_->distance_scale_[map_];
    const double c_scale = trainer_->cell_scale_[map_];
    const bool team_walk = config().reward == RewardKind::kTeamDistance ||
                           config().reward == RewardKind::kTeamMeanDistance;
    double walked =
        team_walk ? (sum_of(last_distance_) - o.team_distance) / d_scale
                  : (last_distance_[static_cast<std::size_t>(agent)] - o.distance) / d_scale;
    if (config().reward == RewardKind::kTeamMeanDistance) {
      walked /= static_cast<double>(last_distance_.size());
    }
    double cells = 0.0;
    if (config().reward == RewardKind::kTeam)
      cells = last_detected_ - o.team_cells;
    if (config().reward == RewardKind::kAgent) {
      cells = own_cells_[static_cast<std::size_t>(agent)] - o.own_cells;
    }
    const double reward = -walked + config().coverage_weight * cells / c_scale + bonus;
    const double gamma = config().dqn.discount;
    const double discount = done ? 0.0
                            : config().discount_mode == DiscountMode::kPerDecision
                                ? gamma
                                : std::pow(gamma, std::max(time - o.time, 0.0) / d_scale);
    TransitionRecord rec;
    rec.agent = agent;
    rec.action = o.action;
    rec.start_time = o.time;
    rec.end_time = time;
    rec.reward = reward;
    rec.discount = discount;
    rec.done = done;
    records_.push_back(rec);
    return_ += reward;
    ++transitions_;
    if (learning_ == nullptr && collect_ == nullptr)
      return;
    Transition t;
    t.graph = trainer_->operators_[map_];
    t.action = o.action;
    t.reward = static_cast<float>(reward);
    t.discount = static_cast<float>(discount);
    t.done = done;
    t.next_state = next != nullptr ? *next : o.state;
    if (!done)
      t.next_valid.assign(valid.begin(), valid.end());
    t.state = std::move(o.state);
    queue(agent, std::move(t));
  }

  // n-step returns (TrainConfig::n_step): agent i's closed transitions wait until n of them
  // follow one another; the oldest then leaves with their discounted rewards summed and the
  // n-th's s' to bootstrap from. A terminal transition, or a break in the agent's chain (it
  // found no node), sends every waiting one on with what it has.
  void queue(int agent, Transition t) {
    const int n = config().n_step;
    std::deque<Transition>& q = pending_[static_cast<std::size_t>(agent)];
    const bool done = t.done;
    q.push_back(std::move(t));
    if (done) {
      flush(agent);
    } else if (n > 0 && q.size() >= static_cast<std::size_t>(n)) {
      emit(agent, n_step_transition(q, static_cast<std::size_t>(n)));
      q.pop_front();
    }
  }

  void flush(int agent) {
    std::deque<Transition>& q = pending_[static_cast<std::size_t>(agent)];
    while (!q.empty()) {
      emit(agent, n_step_transition(q, q.size()));
      q.pop_front();
    }
  }

  // The first of q's transitions with the next count - 1 folded in: r_0 + g_0 r_1 + g_0 g_1 r_2
  // + ..., the discount g_0 ... g_{count-1} (0 when the last is terminal), the last's s'.
  // The front is taken over (the caller pops it next); the last stays for the returns after it.
  static Transition n_step_transition(std::deque<Transition>& q, std::size_t count) {
    double reward = 0.0;
    double weight = 1.0;
    for (std::size_t j = 0; j < count; ++j) {
      reward += weight * q[j].reward;
      weight *= q[j].discount;
    }
    Transition t = std::move(q.front());
    t.reward = static_cast<float>(reward);
    t.discount = static_cast<float>(weight);
    if (count > 1) {
      const Transition& last = q[count - 1];
      t.done = last.done;
      t.next_state = last.next_state;
      t.next_valid = last.next_valid;
    }
    return t;
  }

  void emit(int agent, Transition t) {
    CollectedTransition c{trainer_->network_for(agent), static_cast<std::uint32_t>(map_),
                          std::move(t)};
    if (collect_ != nullptr) {
      collect_->push_back(std::move(c));
      return;
    }
    updates_ += learning_->learn(std::move(c), *rng_, loss_sum_);
  }

  const Trainer* trainer_;
  Trainer* learning_;
  std::size_t map_;
  double epsilon_;
  Rng* rng_;
  std::vector<Open> open_;
  std::vector<double> own_cells_;
  std::vector<std::deque<Transition>> pending_;  // per agent: closed, awaiting their return
  std::vector<double> last_distance_;
  std::vector<std::uint8_t> credited_;  // per cell: credited to an agent
  std::vector<Cell> positions_;         // per agent: position at the last event
  double last_detected_ = 0.0;
  double last_time_ = 0.0;
  double return_ = 0.0;
  double loss_sum_ = 0.0;
  std::int64_t transitions_ = 0;
  std::int64_t updates_ = 0;
  std::vector<TransitionRecord> records_;
  std::vector<CollectedTransition>* collect_ = nullptr;
  ChebGcn::Workspace workspace_;
  ChebGcn::Vector q_;
  std::vector<int> nodes_;
  std::vector<int> free_;
  std::vector<float> team_q_;
};

Trainer::Trainer(const TrainConfig& config, std::vector<TrainingMap> maps)
    : config_(config), maps_(std::move(maps)) {
  config_.validate();
  if (maps_.empty())
    throw ConfigError("maps", "", "training needs at least one map");
  for (const TrainingMap& m : maps_) {
    MAGEX_CHECK(m.map != nullptr && m.graph != nullptr);
    operators_.push_back(region_graph_operator(*m.graph));
    distance_scale_.push_back(mean_edge_length(*m.graph));
    double cells = 0.0;
    for (const seg::RegionNode& node : m.graph->nodes)
      cells += node.cells;
    cell_scale_.push_back(std::max(cells / m.graph->num_nodes(), 1.0));
  }
  const int networks = config_.mode == TrainMode::kCentralised ? 1 : config_.agents_max;
  for (int k = 0; k < networks; ++k) {
    const std::uint64_t seed =
        mix_seed(config_.seed, {hash_string("network"), static_cast<std::uint64_t>(k)});
    learners_.push_back(std::make_unique<DqnLearner>(config_.network, config_.dqn, seed));
    if (!config_.network.input_prior.empty()) {
      // With a prior the untrained policy is the prior exactly; the network learns corrections.
      learners_.back()->online().zero_head();
      learners_.back()->sync_target();
    }
    replays_.push_back(std::make_unique<ReplayBuffer>(config_.dqn.replay_capacity));
  }
}

Trainer::~Trainer() = default;

void Trainer::set_initial_network(const ChebGcn& network) {
  for (auto& l : learners_) {
    MAGEX_CHECK_EQ(network.parameter_count(), l->online().parameter_count());
    std::copy(network.parameters().begin(), network.parameters().end(),
              l->online().parameters().begin());
    l->sync_target();
  }
}

int Trainer::network_for(int agent) const {
  return config_.mode == TrainMode::kCentralised ? 0 : std::min(agent, num_networks() - 1);
}

const ChebGcn& Trainer::network(int index) const {
  MAGEX_CHECK(index >= 0 && index < num_networks());
  return learners_[static_cast<std::size_t>(index)]->online();
}

std::vector<int> Trainer::constant_networks() const {
  constexpr std::size_t kSamples = 256;
  std::vector<int> out;
  for (int i = 0; i < num_networks(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (adds_only_a_constant(learners_[k]->online(), *replays_[k], kSamples))
      out.push_back(i);
  }
  return out;
}

EpisodeLog Trainer::run_episode() {
  EpisodeLog log = play(episode_, this, nullptr, &records_);
  ++episode_;
  return log;
}

EpisodeLog Trainer::collect_episode(std::int64_t episode,
                                    std::vector<CollectedTransition>& out) const {
  return play(episode, nullptr, &out, nullptr);
}

std::int64_t Trainer::learn(CollectedTransition transition, Rng& rng, double& loss_sum) {
  MAGEX_CHECK(transition.network >= 0 && transition.network < num_networks());
  MAGEX_CHECK_LT(transition.map, operators_.size());
  transition.transition.graph = operators_[transition.map];
  const auto k = static_cast<std::size_t>(transition.network);
  ReplayBuffer& replay = *replays_[k];
  replay.push(std::move(transition.transition));
  const auto batch = static_cast<std::size_t>(config_.dqn.batch_size);
  if (replay.size() < batch)
    return 0;
  if (config_.learning_rate_end)
    learners_[k]->optimizer().set_learning_rate(config_.learning_rate(episode_));
  for (int u = 0; u < config_.updates_per_transition; ++u) {
    replay.sample(batch, rng, batch_);
    loss_sum += learners_[k]->update(batch_);
  }
  return config_.updates_per_transition;
}

std::vector<float> Trainer::parameters() const {
  std::vector<float> out;
  for (const auto& l : learners_) {
    out.insert(out.end(), l->online().parameters().begin(), l->online().parameters().end());
  }
  return out;
}

void Trainer::set_parameters(std::span<const float> values) {
  std::size_t offset = 0;
  for (auto& l : learners_) {
    const std::span<float> p = l->online().parameters();
    MAGEX_CHECK_LE(offset + p.size(), values.size());
    std::copy(values.begin() + static_cast<std::ptrdiff_t>(offset),
              values.begin() + static_cast<std::ptrdiff_t>(offset + p.size()), p.begin());
    offset += p.size();
  }
  MAGEX_CHECK_EQ(offset, values.size());
}

EpisodeLog Trainer::play(std::int64_t episode, Trainer* learning,
                         std::vector<CollectedTransition>* collect,
                         std::vector<TransitionRecord>* records) const {
  Rng rng(mix_seed(config_.seed, {hash_string("episode"), static_cast<std::uint64_t>(episode)}));
  const std::size_t m = rng.uniform_index(maps_.size());
  // The least team size with at least min_agents_per_node agents per node (the comparison the
  // switched model's planner makes), within [agents_min, agents_max].
  int fewest = config_.agents_min;
  const double nodes = static_cast<double>(maps_[m].graph->num_nodes());
  while (fewest < config_.agents_max &&
         static_cast<double>(fewest) < config_.min_agents_per_node * nodes)
    ++fewest;
  const int agents = static_cast<int>(rng.uniform_int(fewest, config_.agents_max));
  const std::vector<Cell> starts = start_cells(maps_[m]);
  if (starts.empty())
    throw PlanningError("map '" + maps_[m].name + "' has no start cell");
  Cell start = starts[rng.uniform_index(starts.size())];
  if (config_.start) {
    start = *config_.start;
    if (std::find(starts.begin(), starts.end(), start) == starts.end()) {
      throw PlanningError("map '" + maps_[m].name + "': the start (" + std::to_string(start.x) +
                          ", " + std::to_string(start.y) + ") is not a free cell of a segment");
    }
  }
  const double epsilon = config_.epsilon().value(episode);

  Session session(*this, learning, m, agents, epsilon, rng);
  session.set_collect(collect);
  MagDqnPlanner planner(config_.planner, network(0), &session);
  if (!config_.train_decision.empty())
    planner.set_decision_rule(config_.train_decision);
  planner.set_operator(maps_[m].graph, operators_[m]);
  plan::Problem problem;
  problem.map = maps_[m].map;
  problem.graph = maps_[m].graph;
  problem.start = start;
  problem.num_agents = agents;
  problem.seed = rng.next_u64();
  planner.reset(problem);
  plan::PlannerController controller(planner);
  sim::SimConfig sim = config_.sim;
  sim.max_decisions = config_.max_decisions;
  sim.record_trace = false;
  const sim::EpisodeResult result = sim::run_episode(*maps_[m].map, start, agents, controller, sim);
  session.finish();

  EpisodeLog log;
  log.episode = episode;
  log.map = maps_[m].name;
  log.agents = agents;
  log.epsilon = epsilon;
  log.episode_return = session.episode_return();
  log.mean_distance = result.mean_distance;
  log.coverage = result.coverage;
  log.loss = session.mean_loss();
  log.transitions = session.transitions();
  log.updates = session.updates();
  log.status = result.status;
  if (records != nullptr)
    *records = std::move(session.records());
  return log;
}

std::vector<EvalRow> Trainer::evaluate(int trials, const std::vector<int>& team_sizes) const {
  std::vector<EvalRow> rows;
  sim::SimConfig sim = config_.sim;
  sim.max_decisions = 0;
  sim.record_trace = false;
  for (std::size_t m = 0; m < maps_.size(); ++m) {
    const std::vector<Cell> starts = start_cells(maps_[m]);
    if (starts.empty())
      continue;
    for (int agents : team_sizes) {
      for (int trial = 0; trial < trials; ++trial) {
        Rng rng(mix_seed(config_.seed, {hash_string("eval"), m, static_cast<std::uint64_t>(agents),
                                        static_cast<std::uint64_t>(trial)}));
        const Cell start = starts[rng.uniform_index(starts.size())];
        plan::Problem problem;
        problem.map = maps_[m].map;
        problem.graph = maps_[m].graph;
        problem.start = start;
        problem.num_agents = agents;
        EvalRow row;
        row.map = maps_[m].name;
        row.agents = agents;
        row.trial = trial;
        {
          Session greedy(*this, nullptr, m, agents, 0.0, rng);
          MagDqnPlanner planner(config_.planner, network(0), &greedy);
          planner.set_operator(maps_[m].graph, operators_[m]);
          planner.reset(problem);
          plan::PlannerController controller(planner);
          const auto r = sim::run_episode(*maps_[m].map, start, agents, controller, sim);
          row.magdqn_distance = r.mean_distance;
          row.magdqn_coverage = r.coverage;
        }
        {
          plan::HungarianPlanner planner(config_.planner);
          planner.reset(problem);
          plan::PlannerController controller(planner);
          row.hungarian_distance =
              sim::run_episode(*maps_[m].map, start, agents, controller, sim).mean_distance;
        }
        rows.push_back(row);
      }
    }
  }
  return rows;
}

void Trainer::save_checkpoint(const std::filesystem::path& path) const {
  Writer w;
  w.put_string(std::string(kCheckpointMagic));
  w.put<std::uint32_t>(kCheckpointVersion);
  w.put<std::uint64_t>(config_.seed);
  w.put_string(config_.network.feature_set + "/" + to_string(config_.mode));
  w.put<std::uint64_t>(maps_.size());
  for (const TrainingMap& m : maps_)
    w.put_string(m.name);
  w.put<std::int64_t>(episode_);
  w.put<std::uint64_t>(learners_.size());
  for (std::size_t k = 0; k < learners_.size(); ++k) {
    const DqnLearner& l = *learners_[k];
    w.put_span(l.online().parameters());
    w.put_span(l.target().parameters());
    w.put<std::int64_t>(l.updates());
    w.put<std::int64_t>(l.optimizer().steps());
    w.put_span(l.optimizer().first_moment());
    w.put_span(l.optimizer().second_moment());
    const ReplayBuffer& r = *replays_[k];
    w.put<std::uint64_t>(r.next_slot());
    w.put<std::uint64_t>(r.pushed());
    w.put<std::uint64_t>(r.slots().size());
    for (const Transition& t : r.slots()) {
      std::uint32_t map_index = 0;
      while (map_index < operators_.size() && operators_[map_index] != t.graph)
        ++map_index;
      MAGEX_CHECK_LT(map_index, operators_.size());
      w.put<std::uint32_t>(map_index);
      w.put<std::int32_t>(static_cast<std::int32_t>(t.state.cols()));
      w.put_span(std::span<const float>(t.state.data(), static_cast<std::size_t>(t.state.size())));
      w.put_span(std::span<const float>(t.next_state.data(),
                                        static_cast<std::size_t>(t.next_state.size())));
      w.put<std::int32_t>(t.action);
      w.put<float>(t.reward);
      w.put<float>(t.discount);
      w.put<std::uint8_t>(t.done ? 1 : 0);
      w.put_span(std::span<const std::uint8_t>(t.next_valid));
    }
  }
  write_file_atomic(path, w.data());
}

void Trainer::load_checkpoint(const std::filesystem::path& path) {
  Reader r(read_file(path), path);
  if (r.get_string() != kCheckpointMagic)
    r.fail("wrong format");
  if (r.get<std::uint32_t>() != kCheckpointVersion)
    r.fail("unsupported version");
  if (r.get<std::uint64_t>() != config_.seed)
    r.fail("written for another --seed");
  if (r.get_string() != config_.network.feature_set + "/" + to_string(config_.mode)) {
    r.fail("written for another feature set or mode");
  }
  if (r.get<std::uint64_t>() != maps_.size())
    r.fail("written for another list of maps");
  for (const TrainingMap& m : maps_) {
    if (r.get_string() != m.name)
      r.fail("written for another list of maps");
  }
  const auto episode = r.get<std::int64_t>();
  if (r.get<std::uint64_t>() != learners_.size())
    r.fail("written for another number of networks");
  const std::size_t params = learners_.front()->online().parameter_count();
  // Any count the file can hold is read, so that a network of another shape is named as such.
  constexpr std::uint64_t kAnyCount = std::uint64_t{1} << 32;
  for (std::size_t k = 0; k < learners_.size(); ++k) {
    DqnLearner& l = *learners_[k];
    const auto online = r.get_vector<float>(kAnyCount);
    const auto target = r.get_vector<float>(kAnyCount);
    if (online.size() != params || target.size() != params) {
      r.fail("written for another network (" + std::to_string(online.size()) +
             " parameters, this one has " + std::to_string(params) + ")");
    }
    const auto updates = r.get<std::int64_t>();
    const auto steps = r.get<std::int64_t>();
    const auto first = r.get_vector<float>(params);
    const auto second = r.get_vector<float>(params);
    if (first.size() != params || second.size() != params)
      r.fail("bad optimiser state");
    const auto next = r.get<std::uint64_t>();
    const auto pushed = r.get<std::uint64_t>();
    const auto count = r.get<std::uint64_t>();
    if (count > replays_[k]->capacity() || (next != 0 && next >= count))
      r.fail("bad replay");
    std::vector<Transition> slots(count);
    for (Transition& t : slots) {
      const auto map_index = r.get<std::uint32_t>();
      if (map_index >= operators_.size())
        r.fail("bad replay map index");
      t.graph = operators_[map_index];
      const int n = t.graph->nodes();
      const auto cols = r.get<std::int32_t>();
      if (cols != config_.network.input_features)
        r.fail("bad replay feature width");
      const auto size = static_cast<std::uint64_t>(n) * static_cast<std::uint64_t>(cols);
      const auto state = r.get_vector<float>(size);
      const auto next_state = r.get_vector<float>(size);
      if (state.size() != size || next_state.size() != size)
        r.fail("bad replay state size");
      t.state = Eigen::Map<const FeatureMatrix>(state.data(), n, cols);
      t.next_state = Eigen::Map<const FeatureMatrix>(next_state.data(), n, cols);
      t.action = r.get<std::int32_t>();
      t.reward = r.get<float>();
      t.discount = r.get<float>();
      t.done = r.get<std::uint8_t>() != 0;
      t.next_valid = r.get_vector<std::uint8_t>(static_cast<std::uint64_t>(n));
      if (t.action < 0 || t.action >= n || !(t.discount >= 0.0f && t.discount <= 1.0f) ||
          (!t.next_valid.empty() && t.next_valid.size() != static_cast<std::size_t>(n))) {
        r.fail("bad replay transition");
      }
    }
    std::copy(online.begin(), online.end(), l.online().parameters().begin());
    std::copy(target.begin(), target.end(), l.target().parameters().begin());
    l.restore_updates(updates);
    l.optimizer().restore(steps, first, second);
    replays_[k]->restore(std::move(slots), next, pushed);
  }
  if (!r.at_end())
    r.fail("trailing bytes");
  episode_ = episode;
}

}  // namespace magex::learn
