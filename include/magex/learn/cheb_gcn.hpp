// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "magex/learn/scaled_laplacian.hpp"

namespace magex::learn {

/// Feature-set name for inputs that are none of the named node feature sets (any count).
inline constexpr const char* kCustomFeatureSet = "custom";
/// ChebGcnConfig::decision values.
inline constexpr const char* kSequentialDecision = "sequential";
inline constexpr const char* kJointDecision = "joint";
inline constexpr const char* kTeamDecision = "team";
/// True for "sequential", "joint" and "team".
inline bool is_decision_rule(const std::string& rule) {
  return rule == kSequentialDecision || rule == kJointDecision || rule == kTeamDecision;
}

/// Shape of a Chebyshev graph-convolution Q-network.
struct ChebGcnConfig {
  /// Node feature set ("paper", "paper+distance", "extended", or "custom"), recorded in model files.
  std::string feature_set = "paper";
  int input_features = 4;              ///< F_0, features per node
  int chebyshev_order = 3;             ///< K: filters are polynomials of degree K - 1 in L~
  std::vector<int> layer_widths{32, 32};  ///< output width of each Chebyshev layer, in order
  /// A fixed (not learned) prior added to every output: Q(s, v) += X[v] . input_prior. Empty
  /// (the default) means none; otherwise one finite weight per input feature. With
  /// "paper+territory" and -kTerritoryUnits on column 4 it is minus the path distance in mean
  /// edge lengths, the distance reward of reaching v, so the network learns the rest.
  std::vector<float> input_prior;
  /// The prior's weights are parameters of the network (the last F_0 of the flat vector),
  /// initialised from input_prior (zero when it is empty) and trained with everything else:
  /// Q(s, v) += X[v] . p with p learned, "a learned residual on a classical score" learned
  /// through and through. Recorded in model files as "learned_prior"; off by default (the fixed
  /// prior of the committed models).
  bool learned_prior = false;
  /// How the planner turns Q-values into targets, recorded in model files (absent = sequential):
  /// "sequential" (the paper's: idle agents pick their argmax in index order), "joint" (the idle
  /// agents of an event together, maximising the sum of their Q-values) or "team" (at every
  /// decision event the whole team is re-assigned, maximising the sum of Q(s_i, v_i) over
  /// distinct unexplored nodes, as the Hungarian baseline minimises the sum of distances).
  std::string decision = "sequential";
  /// A learned state value V(s) = u . (the mean row of X), one weight per input feature, added to
  /// the Q-values the loss sees (Q = A + V, the dueling split of Wang et al. 2016, "Dueling
  /// network architectures for deep reinforcement learning", ICML). The mean row holds what the
  /// whole state shares (the fractions of unexplored and explored nodes, the mean distances), so
  /// V can absorb the part of a return that belongs to the state and not to the node, which the
  /// per-node layers could otherwise only fit through their node-wise inputs. V is the same for
  /// every node of one agent's state, so decisions use A alone (q_values, q_values_batch): it
  /// cannot change an agent's argmax, nor, under the joint and team rules, which agents wait.
  /// Bootstrapped TD targets add the target network's V(s') (DqnLearner). Off by default.
  bool state_value = false;
  /// The target semantics the network was trained under (plan::GraphTarget's name: "centre", the
  /// paper's, or "frontier"), recorded in model files when not "centre"; the magdqn planner
  /// follows it when the options name none and refuses another (with_model_semantics).
  std::string graph_target = "centre";
  /// Under graph_target "frontier", when an agent is asked again (plan::GraphRedecide's name:
  /// "seen" or "explored"); recorded with graph_target, "seen" under "centre" (where it plays no
  /// part).
  std::string graph_redecide = "seen";
  /// The explored rule the network was trained under when it is "cells"
  /// (plan::ExploredRule::kCellsDetected, recorded in model files); empty when not recorded (the
  /// other rules: the options' rule applies, as for files written before the field existed).
  std::string explored_rule;
  /// Throws ConfigError for a count below 1 or unlike the named feature set's, an unknown set, an
  /// order below 1, an empty or non-positive width, a prior of the wrong size, an unknown
  /// decision rule or target semantics.
  void validate() const;
  /// Number of parameters: sum over layers of K F_in F_out + F_out, plus F_last + 1 for the head,
  /// plus F_0 for the state value when state_value is set, plus F_0 for a learned prior.
  std::size_t parameter_count() const;
  bool operator==(const ChebGcnConfig&) const = default;
};

/// Row-major dynamic matrix; node features are n x F (row v = node v).
template <typename Scalar>
using RowMatrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
/// Node feature matrix in float, n x F.
using FeatureMatrix = RowMatrix<float>;

/// Scratch space for one ChebGcn evaluation at a time: caches of the last forward pass (read by
/// backward) and buffers reused between calls, so that repeated calls on graphs and batches of
/// the same size allocate nothing. One per thread; never shared between concurrent calls.
template <typename Scalar>
struct ChebGcnWorkspace {
  std::vector<RowMatrix<Scalar>> stacked;  ///< per layer: [T_0 H | ... | T_{K-1} H], nB x K F_in
  std::vector<RowMatrix<Scalar>> pre;      ///< per layer: pre-activation, nB x F_out (or B x F)
  RowMatrix<Scalar> rows;                  ///< rows of T_k(L~) at the chosen nodes, B K x n
  RowMatrix<Scalar> gathered;              ///< last layer input seen through those rows, B x K F
  std::vector<RowMatrix<Scalar>> grad_pre;      ///< per layer: d loss / d pre-activation
  std::vector<RowMatrix<Scalar>> grad_stacked;  ///< per layer: d loss / d stacked input
  RowMatrix<Scalar> grad_gathered;              ///< d loss / d gathered
  std::vector<int> support;                ///< rows v B + b evaluated by a row-subset layer
  std::vector<int> compact_index;          ///< row v B + b -> its index in support, or -1
  RowMatrix<Scalar> support_in;            ///< stacked input rows of the support
  RowMatrix<Scalar> support_h;             ///< layer output on the support
  RowMatrix<Scalar> grad_support_in;       ///< d loss / d support_in
  RowMatrix<Scalar> head_in;               ///< activations entering the head
  RowMatrix<Scalar> q_rows;                ///< masked single-state output
  RowMatrix<Scalar> state_means;           ///< per state of the last forward_chosen: its mean row
  RowMatrix<Scalar> chosen_inputs;         ///< forward_chosen with a learned prior: X_b[a_b]
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> q;  ///< head output
  int nodes = 0;
  int batch = 0;
};

/// Chebyshev spectral graph convolutional Q-network (Defferrard, Bresson and Vandergheynst 2016,
/// NeurIPS, "Convolutional neural networks on graphs with fast localized spectral filtering"), as
/// used by MAG-DQN (Luo et al. 2019): layers y = sum_{k<K} T_k(L~) X Theta_k + b with ReLU after
/// every Chebyshev layer, then a per-node linear head Q(s, v) = h_v . w + c. The weights do not
/// depend on the number of nodes, so one network serves every graph and team size.
///
/// Batches: B states on one graph are stacked column-wise into an n x (B F) row-major matrix
/// (memory-identical to an nB x F matrix with row v B + b), so each Chebyshev order is one
/// sparse-times-dense product and each layer's weight product one GEMM. The loss path evaluates
/// the last Chebyshev layer only at the chosen node of each sample, through row a of T_k(L~).
///
/// Parameters live in one flat vector: per layer Theta (K F_in x F_out, row-major, row k F_in + f)
/// then the bias; then the head weights w (F_last) and offset c; then, with a state value, its
/// weights u (F_0). Const methods are thread-safe given distinct workspaces.
template <typename Scalar>
class BasicChebGcn {
 public:
  using Matrix = RowMatrix<Scalar>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Laplacian = BasicScaledLaplacian<Scalar>;
  using Workspace = ChebGcnWorkspace<Scalar>;

  /// Glorot-uniform weights (Glorot and Bengio 2010) from `seed`, zero biases. Validates config.
  BasicChebGcn(const ChebGcnConfig& config, std::uint64_t seed);

  const ChebGcnConfig& config() const { return config_; }
  std::span<Scalar> parameters() { return parameters_; }
  std::span<const Scalar> parameters() const { return parameters_; }
  std::size_t parameter_count() const { return parameters_.size(); }
  /// Sets the head's weights and offset (and the state value's weights) to zero, so every output
  /// is the input prior alone (a learned prior keeps its current weights).
  void zero_head() {
    std::fill(parameters_.begin() + static_cast<std::ptrdiff_t>(head_),
              parameters_.begin() + static_cast<std::ptrdiff_t>(prior_offset_), Scalar(0));
  }
  /// The prior's weights as they act now: the learned ones (ChebGcnConfig::learned_prior), the
  /// fixed input_prior, or empty for none.
  std::vector<Scalar> prior_weights() const {
    const auto p = prior_vector();
    return std::vector<Scalar>(p.data(), p.data() + p.size());
  }

  /// Q(s, v) for every node v of one state: `features` is n x F_0; q becomes size n. With a
  /// non-empty `valid` mask (size n, 1 = valid) only valid nodes are evaluated; the others are
  /// -infinity. With ChebGcnConfig::state_value these are the advantages A (Q without V(s)).
  /// The same holds for q_values_batch.
  void q_values(const Laplacian& graph, const Matrix& features, Workspace& ws, Vector& q,
                std::span<const std::uint8_t> valid = {}) const;

  /// Q for B states sharing one graph: states[b] is n x F_0; q becomes B x n (row b = state b).
  /// With `valid` (one mask per state, 1 = valid; an empty mask = all valid), the last layer and
  /// the head run only at valid nodes and invalid entries are -infinity: the same values at the
  /// valid nodes for less work.
  void q_values_batch(const Laplacian& graph, std::span<const Matrix* const> states,
                      Workspace& ws, Matrix& q,
                      std::span<const std::span<const std::uint8_t>> valid = {}) const;

  /// The state value V(s) of one state (0 without ChebGcnConfig::state_value).
  Scalar state_value(const Matrix& features) const;

  /// Q(s_b, a_b) for B states sharing one graph, keeping in `ws` what backward_chosen needs.
  /// Precondition: 0 <= actions[b] < n. q becomes size B. With a state value, q_b includes
  /// V(s_b).
  void forward_chosen(const Laplacian& graph, std::span<const Matrix* const> states,
                      std::span<const int> actions, Workspace& ws, Vector& q) const;

  /// Adds d loss / d parameters to `gradient` (size parameter_count()), given d loss / d q_b for
  /// the last forward_chosen call on `ws` (same graph, which must still be alive).
  void backward_chosen(const Laplacian& graph, std::span<const Scalar> grad_q, Workspace& ws,
                       std::span<Scalar> gradient) const;

  /// Q(s_b, v) at every node of B states sharing one graph, keeping in `ws` what backward_all
  /// needs: q becomes B x n (row b = state b), with the state value V(s_b) included (unlike
  /// q_values_batch, whose rows are the advantages). For losses over every node of a state
  /// (imitation: a softmax over the valid nodes, a regression on teacher values).
  void forward_all(const Laplacian& graph, std::span<const Matrix* const> states, Workspace& ws,
                   Matrix& q) const;

  /// Adds d loss / d parameters to `gradient`, given d loss / d q (B x n, as forward_all's q)
  /// for the last forward_all call on `ws` (same graph).
  void backward_all(const Laplacian& graph, const Matrix& grad_q, Workspace& ws,
                    std::span<Scalar> gradient) const;

 private:
  struct LayerView {
    std::size_t theta = 0;  ///< offset of Theta in parameters_
    std::size_t bias = 0;   ///< offset of the bias
    int in = 0;
    int out = 0;
  };
  void stack_inputs(std::span<const Matrix* const> states, Workspace& ws) const;
  void forward_layers(const Laplacian& graph, int full_layers, Workspace& ws) const;
  void prepare(const Laplacian& graph, int batch, Workspace& ws) const;
  void subset_layer(int l, Workspace& ws) const;

  ChebGcnConfig config_;
  std::vector<LayerView> layers_;
  std::size_t head_ = 0;  ///< offset of the head weights; the offset c follows them
  std::size_t value_ = 0;  ///< offset of the state value's weights u (with state_value)
  /// Offset of a learned prior's weights (parameters_.size() without one).
  std::size_t prior_offset_ = 0;
  std::vector<Scalar> parameters_;
  std::vector<Scalar> prior_;  ///< config_.input_prior in Scalar (fixed prior only)
  bool has_prior() const { return config_.learned_prior || !prior_.empty(); }
  Eigen::Map<const Vector> prior_vector() const {
    if (config_.learned_prior)
      return Eigen::Map<const Vector>(parameters_.data() + prior_offset_, config_.input_features);
    return Eigen::Map<const Vector>(prior_.data(), static_cast<Eigen::Index>(prior_.size()));
  }
  /// The state value's weights u (only with ChebGcnConfig::state_value).
  Eigen::Map<const Vector> value_vector() const {
    return Eigen::Map<const Vector>(parameters_.data() + value_, config_.input_features);
  }
};

/// The float network used for learning and decisions.
using ChebGcn = BasicChebGcn<float>;

extern template class BasicChebGcn<float>;
extern template class BasicChebGcn<double>;

/// `network` as a network of Chebyshev order `order` >= its own K that computes the same
/// Q-values: each layer keeps its Theta_0 .. Theta_{K-1} and bias, the added Theta_K ..
/// Theta_{order-1} (the weights of T_K(L~) ..) are zero, the head and state value are kept. A
/// fine-tuning start for a higher order. Throws ConfigError (key 'chebyshev_order') for an order
/// below the network's.
ChebGcn with_chebyshev_order(const ChebGcn& network, int order);

}  // namespace magex::learn
