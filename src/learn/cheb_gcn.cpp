// SPDX-License-Identifier: MIT
#include "magex/learn/cheb_gcn.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "magex/core/check.hpp"
#include "magex/core/error.hpp"
#include "magex/core/rng.hpp"
#include "magex/learn/node_features.hpp"

namespace magex::learn {

void ChebGcnConfig::validate() const {
  if (input_features < 1) {
    throw ConfigError("input_features", std::to_string(input_features), "must be >= 1");
  }
  if (feature_set != kCustomFeatureSet) {
    FeatureSet set{};
    try {
      set = parse_feature_set(feature_set);
    } catch (const ConfigError&) {
      throw ConfigError("feature_set", feature_set,
                        "must be one of: " + std::string(kFeatureSetNames) + ", custom");
    }
    if (feature_count(set) != input_features) {
      throw ConfigError("input_features", std::to_string(input_features),
                        "feature set '" + feature_set + "' has " +
                            std::to_string(feature_count(set)) + " features");
    }
  }
  if (!input_prior.empty() && input_prior.size() != static_cast<std::size_t>(input_features)) {
    throw ConfigError("input_prior", std::to_string(input_prior.size()) + " weights",
                      "must be empty or one weight per input feature (" +
                          std::to_string(input_features) + ")");
  }
  for (float w : input_prior) {
    if (!std::isfinite(w)) throw ConfigError("input_prior", std::to_string(w), "must be finite");
  }
  if (!is_decision_rule(decision)) {
    throw ConfigError("decision", decision, "must be 'sequential', 'joint' or 'team'");
  }
  if (graph_target != "centre" && graph_target != "frontier" && graph_target != "view")
    throw ConfigError("graph_target", graph_target, "must be 'centre', 'frontier' or 'view'");
  if (graph_redecide != "seen" && graph_redecide != "explored")
    throw ConfigError("graph_redecide", graph_redecide, "must be 'seen' or 'explored'");
  if (!explored_rule.empty() && explored_rule != "cells")
    throw ConfigError("explored_rule", explored_rule, "must be 'cells' or absent");
  if (explored_rule == "cells" && graph_target == "centre")
    throw ConfigError("explored_rule", explored_rule, "needs graph_target 'frontier' or 'view'");
  if (graph_target == "centre" && graph_redecide != "seen") {
    throw ConfigError("graph_redecide", graph_redecide,
                      "must be 'seen' under graph_target 'centre' (it plays no part there)");
  }
  if (chebyshev_order < 1) {
    throw ConfigError("chebyshev_order", std::to_string(chebyshev_order), "must be >= 1");
  }
  if (layer_widths.empty()) {
    throw ConfigError("layer_widths", "[]", "must list at least one Chebyshev layer");
  }
  for (int width : layer_widths) {
    if (width < 1) throw ConfigError("layer_widths", std::to_string(width), "each must be >= 1");
  }
}

std::size_t ChebGcnConfig::parameter_count() const {
  std::size_t count = 0;
  int in = input_features;
  for (int out : layer_widths) {
    count += static_cast<std::size_t>(chebyshev_order) * in * out + out;
    in = out;
  }
  return count + static_cast<std::size_t>(in) + 1 +
         (state_value ? static_cast<std::size_t>(input_features) : 0) +
         (learned_prior ? static_cast<std::size_t>(input_features) : 0);
}

namespace {

/// dst(v, b, :) += alpha * sum_u L~(v, u) src(u, b, :), where X(v, b, f) is stored at
/// X[(v * batch + b) * stride + f]. src and dst are distinct column blocks of width `width`
/// (`Width` > 0 fixes it at compile time so the inner loop is fully vectorised).
template <typename Scalar, int Width>
void spmm_add_impl(const BasicScaledLaplacian<Scalar>& graph, Scalar alpha, const Scalar* src,
                   Scalar* dst, int batch, int width, int stride) {
  const int w_count = Width > 0 ? Width : width;
  const auto starts = graph.row_starts();
  const auto cols = graph.columns();
  const auto vals = graph.values();
  const std::ptrdiff_t node_stride = static_cast<std::ptrdiff_t>(batch) * stride;
  for (int v = 0; v < graph.nodes(); ++v) {
    Scalar* d = dst + v * node_stride;
    for (int i = starts[v]; i < starts[v + 1]; ++i) {
      const Scalar w = alpha * vals[i];
      const Scalar* s = src + cols[i] * node_stride;
      for (int b = 0; b < batch; ++b) {
        Scalar* __restrict db = d + static_cast<std::ptrdiff_t>(b) * stride;
        const Scalar* __restrict sb = s + static_cast<std::ptrdiff_t>(b) * stride;
        for (int f = 0; f < w_count; ++f) db[f] += w * sb[f];
      }
    }
  }
}

template <typename Scalar>
void spmm_add(const BasicScaledLaplacian<Scalar>& graph, Scalar alpha, const Scalar* src,
              Scalar* dst, int batch, int width, int stride) {
  switch (width) {
    case 4:
      return spmm_add_impl<Scalar, 4>(graph, alpha, src, dst, batch, width, stride);
    case 8:
      return spmm_add_impl<Scalar, 8>(graph, alpha, src, dst, batch, width, stride);
    case 16:
      return spmm_add_impl<Scalar, 16>(graph, alpha, src, dst, batch, width, stride);
    case 32:
      return spmm_add_impl<Scalar, 32>(graph, alpha, src, dst, batch, width, stride);
    case 64:
      return spmm_add_impl<Scalar, 64>(graph, alpha, src, dst, batch, width, stride);
    default:
      return spmm_add_impl<Scalar, 0>(graph, alpha, src, dst, batch, width, stride);
  }
}

/// Grows `m` to at least rows x cols (never shrinks rows), so that batches whose support sizes
/// vary reuse one allocation; callers use topRows().
template <typename Scalar>
void ensure_rows(RowMatrix<Scalar>& m, Eigen::Index rows, Eigen::Index cols) {
  if (m.cols() != cols || m.rows() < rows) m.resize(rows, cols);
}

/// Fills blocks 1..K-1 of `stacked` (nB x K F, block 0 holding H) with T_k(L~) H.
template <typename Scalar>
void chebyshev_forward(const BasicScaledLaplacian<Scalar>& graph, RowMatrix<Scalar>& stacked,
                       int batch, int width, int order) {
  const int stride = static_cast<int>(stacked.cols());
  Scalar* data = stacked.data();
  for (int k = 1; k < order; ++k) {
    if (k == 1) {
      stacked.middleCols(width, width).setZero();
      spmm_add<Scalar>(graph, Scalar(1), data, data + width, batch, width, stride);
    } else {
      stacked.middleCols(k * width, width) = -stacked.middleCols((k - 2) * width, width);
      spmm_add<Scalar>(graph, Scalar(2), data + (k - 1) * width, data + k * width, batch, width,
                       stride);
    }
  }
}

/// Back-propagates through chebyshev_forward in place: on entry block k holds d loss / d T_k H
/// from the weight product; on exit block 0 holds d loss / d H. Uses L~ = L~^T.
template <typename Scalar>
void chebyshev_backward(const BasicScaledLaplacian<Scalar>& graph, RowMatrix<Scalar>& grad,
                        int batch, int width, int order) {
  const int stride = static_cast<int>(grad.cols());
  Scalar* data = grad.data();
  for (int k = order - 1; k >= 1; --k) {
    if (k == 1) {
      spmm_add<Scalar>(graph, Scalar(1), data + width, data, batch, width, stride);
    } else {
      spmm_add<Scalar>(graph, Scalar(2), data + k * width, data + (k - 1) * width, batch, width,
                       stride);
      grad.middleCols((k - 2) * width, width) -= grad.middleCols(k * width, width);
    }
  }
}

template <typename Scalar>
auto relu_mask(const RowMatrix<Scalar>& pre) {
  return (pre.array() > Scalar(0)).template cast<Scalar>();
}

}  // namespace

template <typename Scalar>
BasicChebGcn<Scalar>::BasicChebGcn(const ChebGcnConfig& config, std::uint64_t seed)
    : config_(config) {
  config_.validate();
  parameters_.assign(config_.parameter_count(), Scalar(0));
  Rng rng(seed);
  const int order = config_.chebyshev_order;
  std::size_t offset = 0;
  int in = config_.input_features;
  auto glorot = [&](std::size_t start, std::size_t count, double fan_in, double fan_out) {
    const double limit = std::sqrt(6.0 / (fan_in + fan_out));
    for (std::size_t i = 0; i < count; ++i) {
      parameters_[start + i] = static_cast<Scalar>(rng.uniform(-limit, limit));
    }
  };
  for (int out : config_.layer_widths) {
    LayerView layer{offset, offset + static_cast<std::size_t>(order) * in * out, in, out};
    glorot(layer.theta, layer.bias - layer.theta, static_cast<double>(order) * in, out);
    layers_.push_back(layer);
    offset = layer.bias + out;
    in = out;
  }
  head_ = offset;
  glorot(head_, static_cast<std::size_t>(in), in, 1.0);
  value_ = head_ + static_cast<std::size_t>(in) + 1;  // u starts at zero: V(s) = 0
  prior_offset_ = value_ + (config_.state_value ? config_.input_features : 0);
  if (config_.learned_prior) {
    // The learned prior starts from the given one (zero without one).
    for (std::size_t f = 0; f < config_.input_prior.size(); ++f)
      parameters_[prior_offset_ + f] = static_cast<Scalar>(config_.input_prior[f]);
    MAGEX_CHECK_EQ(prior_offset_ + config_.input_features, parameters_.size());
  } else {
    prior_.assign(config_.input_prior.begin(), config_.input_prior.end());
    MAGEX_CHECK_EQ(prior_offset_, parameters_.size());
  }
}

template <typename Scalar>
Scalar BasicChebGcn<Scalar>::state_value(const Matrix& features) const {
  if (!config_.state_value || features.rows() == 0) return Scalar(0);
  return features.colwise().mean().dot(value_vector().transpose());
}

template <typename Scalar>
void BasicChebGcn<Scalar>::prepare(const Laplacian& graph, int batch, Workspace& ws) const {
  const std::size_t count = layers_.size();
  ws.stacked.resize(count);
  ws.pre.resize(count);
  ws.grad_pre.resize(count);
  ws.grad_stacked.resize(count);
  ws.nodes = graph.nodes();
  ws.batch = batch;
  const Eigen::Index rows = static_cast<Eigen::Index>(graph.nodes()) * batch;
  for (std::size_t l = 0; l < count; ++l) {
    ws.stacked[l].resize(rows, static_cast<Eigen::Index>(config_.chebyshev_order) * layers_[l].in);
  }
}

template <typename Scalar>
void BasicChebGcn<Scalar>::stack_inputs(std::span<const Matrix* const> states,
                                        Workspace& ws) const {
  const int batch = static_cast<int>(states.size());
  const int features = config_.input_features;
  Matrix& stacked = ws.stacked[0];
  for (int b = 0; b < batch; ++b) {
    const Matrix& x = *states[b];
    MAGEX_CHECK_EQ(x.rows(), ws.nodes);
    MAGEX_CHECK_EQ(x.cols(), features);
    for (int v = 0; v < ws.nodes; ++v) {
      stacked.row(static_cast<Eigen::Index>(v) * batch + b).head(features) = x.row(v);
    }
  }
}

template <typename Scalar>
void BasicChebGcn<Scalar>::forward_layers(const Laplacian& graph, int full_layers,
                                          Workspace& ws) const {
  const int order = config_.chebyshev_order;
  const std::size_t last = layers_.size() - 1;
  for (int l = 0; l < full_layers; ++l) {
    const LayerView& layer = layers_[l];
    chebyshev_forward<Scalar>(graph, ws.stacked[l], ws.batch, layer.in, order);
    const Eigen::Map<const Matrix> theta(parameters_.data() + layer.theta,
                                         static_cast<Eigen::Index>(order) * layer.in, layer.out);
    const Eigen::Map<const Vector> bias(parameters_.data() + layer.bias, layer.out);
    Matrix& pre = ws.pre[l];
    pre.resize(ws.stacked[l].rows(), layer.out);
    pre.noalias() = ws.stacked[l] * theta;
    pre.rowwise() += bias.transpose();
    if (static_cast<std::size_t>(l) < last) {
      ws.stacked[l + 1].leftCols(layer.out) = pre.cwiseMax(Scalar(0));
    } else {
      ws.head_in = pre.cwiseMax(Scalar(0));
    }
  }
}

template <typename Scalar>
void BasicChebGcn<Scalar>::q_values(const Laplacian& graph, const Matrix& features, Workspace& ws,
                                    Vector& q, std::span<const std::uint8_t> valid) const {
  const Matrix* states[1] = {&features};
  if (!valid.empty()) {
    const std::span<const std::uint8_t> masks[1] = {valid};
    q_values_batch(graph, states, ws, ws.q_rows, masks);
    q = ws.q_rows.row(0).transpose();
    return;
  }
  prepare(graph, 1, ws);
  stack_inputs(states, ws);
  forward_layers(graph, static_cast<int>(layers_.size()), ws);
  const Eigen::Map<const Vector> w(parameters_.data() + head_, layers_.back().out);
  q.resize(graph.nodes());
  q.noalias() = ws.head_in * w;
  q.array() += parameters_[head_ + layers_.back().out];
  if (has_prior())
    q.noalias() += features * prior_vector();
}

template <typename Scalar>
void BasicChebGcn<Scalar>::subset_layer(int l, Workspace& ws) const {
  const LayerView& layer = layers_[l];
  const Matrix& stacked = ws.stacked[l];
  const auto count = static_cast<Eigen::Index>(ws.support.size());
  const Eigen::Index capacity = stacked.rows();
  ensure_rows<Scalar>(ws.support_in, capacity, stacked.cols());
  ensure_rows<Scalar>(ws.pre[l], capacity, layer.out);
  ensure_rows<Scalar>(ws.support_h, capacity, layer.out);
  for (Eigen::Index i = 0; i < count; ++i) ws.support_in.row(i) = stacked.row(ws.support[i]);
  const Eigen::Map<const Matrix> theta(parameters_.data() + layer.theta, stacked.cols(), layer.out);
  const Eigen::Map<const Vector> bias(parameters_.data() + layer.bias, layer.out);
  auto pre = ws.pre[l].topRows(count);
  pre.noalias() = ws.support_in.topRows(count) * theta;
  pre.rowwise() += bias.transpose();
  ws.support_h.topRows(count) = pre.cwiseMax(Scalar(0));
}

template <typename Scalar>
void BasicChebGcn<Scalar>::q_values_batch(const Laplacian& graph,
                                          std::span<const Matrix* const> states, Workspace& ws,
                                          Matrix& q,
                                          std::span<const std::span<const std::uint8_t>> valid) const {
  const int batch = static_cast<int>(states.size());
  const int n = graph.nodes();
  const int last = static_cast<int>(layers_.size()) - 1;
  const Scalar c = parameters_[head_ + layers_.back().out];
  const Eigen::Map<const Vector> w(parameters_.data() + head_, layers_.back().out);
  prepare(graph, batch, ws);
  stack_inputs(states, ws);
  if (valid.empty()) {
    forward_layers(graph, last + 1, ws);
    ws.q.resize(ws.head_in.rows());
    ws.q.noalias() = ws.head_in * w;
    ws.q.array() += c;
    // ws.q holds node-major n x B; callers want one row per state.
    q = Eigen::Map<const Matrix>(ws.q.data(), n, batch).transpose();
    if (has_prior()) {
      for (int b = 0; b < batch; ++b) q.row(b).noalias() += (*states[b] * prior_vector()).transpose();
    }
    return;
  }
  // Masked: the last layer and the head only at the valid nodes.
  MAGEX_CHECK_EQ(valid.size(), states.size());
  forward_layers(graph, last, ws);
  chebyshev_forward<Scalar>(graph, ws.stacked[last], batch, layers_[last].in,
                            config_.chebyshev_order);
  ws.support.clear();
  for (int v = 0; v < n; ++v) {
    for (int b = 0; b < batch; ++b) {
      MAGEX_CHECK(valid[b].empty() || valid[b].size() == static_cast<std::size_t>(n));
      if (valid[b].empty() || valid[b][v] != 0) ws.support.push_back(v * batch + b);
    }
  }
  subset_layer(last, ws);
  ws.q.resize(static_cast<Eigen::Index>(ws.support.size()));
  ws.q.noalias() = ws.support_h.topRows(static_cast<Eigen::Index>(ws.support.size())) * w;
  q.setConstant(batch, n, -std::numeric_limits<Scalar>::infinity());
  for (std::size_t i = 0; i < ws.support.size(); ++i) {
    const int row = ws.support[i];
    q(row % batch, row / batch) = ws.q(static_cast<Eigen::Index>(i)) + c;
  }
  if (has_prior()) {
    for (std::size_t i = 0; i < ws.support.size(); ++i) {
      const int row = ws.support[i];
      q(row % batch, row / batch) += states[row % batch]->row(row / batch).dot(prior_vector());
    }
  }
}

template <typename Scalar>
void BasicChebGcn<Scalar>::forward_chosen(const Laplacian& graph,
                                          std::span<const Matrix* const> states,
                                          std::span<const int> actions, Workspace& ws,
                                          Vector& q) const {
  MAGEX_CHECK_EQ(states.size(), actions.size());
  const int batch = static_cast<int>(states.size());
  const int n = graph.nodes();
  const int order = config_.chebyshev_order;
  prepare(graph, batch, ws);
  stack_inputs(states, ws);
  const int last = static_cast<int>(layers_.size()) - 1;

  // Rows of T_k(L~) at each chosen node by the same recursion on unit vectors.
  ws.rows.setZero(static_cast<Eigen::Index>(batch) * order, n);
  const auto starts = graph.row_starts();
  const auto cols = graph.columns();
  const auto vals = graph.values();
  for (int b = 0; b < batch; ++b) {
    const int a = actions[b];
    MAGEX_CHECK(a >= 0 && a < n);
    ws.rows(b * order, a) = Scalar(1);
    for (int k = 1; k < order; ++k) {
      Scalar* r = &ws.rows(b * order + k, 0);
      const Scalar* prev = &ws.rows(b * order + k - 1, 0);
      const Scalar scale = k == 1 ? Scalar(1) : Scalar(2);
      for (int v = 0; v < n; ++v) {
        Scalar sum = 0;
        for (int i = starts[v]; i < starts[v + 1]; ++i) sum += vals[i] * prev[cols[i]];
        r[v] = scale * sum - (k >= 2 ? ws.rows(b * order + k - 2, v) : Scalar(0));
      }
    }
  }
  // The last layer reads its input H only where some row is nonzero (within K - 1 hops of the
  // chosen node), so the layer below is evaluated on those rows alone: its support.
  const LayerView& layer = layers_[last];
  const Scalar* input = nullptr;
  Eigen::Index input_stride = 0;
  ws.compact_index.assign(static_cast<std::size_t>(n) * batch, -1);
  if (last == 0) {
    input = ws.stacked[0].data();
    input_stride = ws.stacked[0].cols();
    for (int r = 0; r < n * batch; ++r) ws.compact_index[r] = r;
  } else {
    const int below = last - 1;
    forward_layers(graph, below, ws);
    chebyshev_forward<Scalar>(graph, ws.stacked[below], batch, layers_[below].in, order);
    ws.support.clear();
    for (int v = 0; v < n; ++v) {
      for (int b = 0; b < batch; ++b) {
        bool used = false;
        for (int k = 0; k < order && !used; ++k) used = ws.rows(b * order + k, v) != Scalar(0);
        if (!used) continue;
        ws.compact_index[static_cast<std::size_t>(v) * batch + b] =
            static_cast<int>(ws.support.size());
        ws.support.push_back(v * batch + b);
      }
    }
    subset_layer(below, ws);
    input = ws.support_h.data();
    input_stride = ws.support_h.cols();
  }
  // gathered(b, k F + f) = sum_v T_k(a_b, v) H(v B + b, f).
  ws.gathered.setZero(batch, static_cast<Eigen::Index>(order) * layer.in);
  for (int b = 0; b < batch; ++b) {
    for (int k = 0; k < order; ++k) {
      Scalar* __restrict g = &ws.gathered(b, k * layer.in);
      const Scalar* r = &ws.rows(b * order + k, 0);
      for (int v = 0; v < n; ++v) {
        if (r[v] == Scalar(0)) continue;
        const Scalar* __restrict h =
            input + ws.compact_index[static_cast<std::size_t>(v) * batch + b] * input_stride;
        for (int f = 0; f < layer.in; ++f) g[f] += r[v] * h[f];
      }
    }
  }
  const Eigen::Map<const Matrix> theta(parameters_.data() + layer.theta,
                                       static_cast<Eigen::Index>(order) * layer.in, layer.out);
  const Eigen::Map<const Vector> bias(parameters_.data() + layer.bias, layer.out);
  Matrix& pre = ws.pre[last];
  pre.resize(batch, layer.out);
  pre.noalias() = ws.gathered * theta;
  pre.rowwise() += bias.transpose();
  ws.head_in = pre.cwiseMax(Scalar(0));
  const Eigen::Map<const Vector> w(parameters_.data() + head_, layer.out);
  q.resize(batch);
  q.noalias() = ws.head_in * w;
  q.array() += parameters_[head_ + layer.out];
  if (has_prior()) {
    for (int b = 0; b < batch; ++b) q(b) += states[b]->row(actions[b]).dot(prior_vector());
  }
  if (config_.learned_prior) {
    ws.chosen_inputs.resize(batch, config_.input_features);
    for (int b = 0; b < batch; ++b)
      ws.chosen_inputs.row(b) = states[b]->row(actions[b]);
  }
  if (config_.state_value) {
    ws.state_means.resize(batch, config_.input_features);
    for (int b = 0; b < batch; ++b) {
      ws.state_means.row(b) = states[b]->colwise().mean();
      q(b) += ws.state_means.row(b).dot(value_vector().transpose());
    }
  }
}

template <typename Scalar>
void BasicChebGcn<Scalar>::backward_chosen(const Laplacian& graph, std::span<const Scalar> grad_q,
                                           Workspace& ws, std::span<Scalar> gradient) const {
  const int batch = ws.batch;
  const int n = ws.nodes;
  MAGEX_CHECK_EQ(graph.nodes(), n);
  MAGEX_CHECK_EQ(grad_q.size(), static_cast<std::size_t>(batch));
  MAGEX_CHECK_EQ(gradient.size(), parameters_.size());
  const int order = config_.chebyshev_order;
  const int last = static_cast<int>(layers_.size()) - 1;
  const Eigen::Map<const Vector> dq(grad_q.data(), batch);
  auto theta_of = [&](const LayerView& layer) {
    return Eigen::Map<const Matrix>(parameters_.data() + layer.theta,
                                    static_cast<Eigen::Index>(order) * layer.in, layer.out);
  };
  auto accumulate = [&](const LayerView& layer, const auto& input, const auto& grad_pre) {
    Eigen::Map<Matrix>(gradient.data() + layer.theta, static_cast<Eigen::Index>(order) * layer.in,
                       layer.out)
        .noalias() += input.transpose() * grad_pre;
    Eigen::Map<Vector>(gradient.data() + layer.bias, layer.out) +=
        grad_pre.colwise().sum().transpose();
  };

  // State value: q_b += mean row of s_b . u.
  if (config_.state_value) {
    MAGEX_CHECK_EQ(ws.state_means.rows(), batch);
    Eigen::Map<Vector>(gradient.data() + value_, config_.input_features).noalias() +=
        ws.state_means.transpose() * dq;
  }

  // Learned prior: q_b += X_b[a_b] . p; X_b[a_b] is block 0 of stacked[0]'s chosen rows.
  if (config_.learned_prior) {
    MAGEX_CHECK_EQ(ws.chosen_inputs.rows(), batch);
    Eigen::Map<Vector>(gradient.data() + prior_offset_, config_.input_features).noalias() +=
        ws.chosen_inputs.transpose() * dq;
  }

  // Head: q_b = h_b . w + c.
  const LayerView& top = layers_[last];
  const Eigen::Map<const Vector> w(parameters_.data() + head_, top.out);
  Eigen::Map<Vector>(gradient.data() + head_, top.out).noalias() += ws.head_in.transpose() * dq;
  gradient[head_ + top.out] += dq.sum();

  // Last Chebyshev layer, evaluated at the chosen nodes only.
  Matrix& grad_top = ws.grad_pre[last];
  grad_top.noalias() = dq * w.transpose();
  grad_top.array() *= relu_mask<Scalar>(ws.pre[last]);
  accumulate(top, ws.gathered, grad_top);
  if (last == 0) return;

  // The layer below, on its support rows: d H(row, f) = sum_k T_k(a_b, v) d gathered(b, k F + f).
  const int below = last - 1;
  ws.grad_gathered.noalias() = grad_top * theta_of(top).transpose();
  const auto count = static_cast<Eigen::Index>(ws.support.size());
  ensure_rows<Scalar>(ws.grad_pre[below], static_cast<Eigen::Index>(n) * batch, top.in);
  auto grad_support = ws.grad_pre[below].topRows(count);
  grad_support.setZero();
  for (int b = 0; b < batch; ++b) {
    for (int k = 0; k < order; ++k) {
      const Scalar* __restrict g = &ws.grad_gathered(b, k * top.in);
      const Scalar* r = &ws.rows(b * order + k, 0);
      for (int v = 0; v < n; ++v) {
        if (r[v] == Scalar(0)) continue;
        Scalar* __restrict h =
            &grad_support(ws.compact_index[static_cast<std::size_t>(v) * batch + b], 0);
        for (int f = 0; f < top.in; ++f) h[f] += r[v] * g[f];
      }
    }
  }
  grad_support.array() *= (ws.pre[below].topRows(count).array() > Scalar(0)).template cast<Scalar>();
  accumulate(layers_[below], ws.support_in.topRows(count), grad_support);
  if (below == 0) return;

  // Scatter d stacked input back to every node, then the full layers further down.
  const LayerView& below_layer = layers_[below];
  ensure_rows<Scalar>(ws.grad_support_in, static_cast<Eigen::Index>(n) * batch,
                     static_cast<Eigen::Index>(order) * below_layer.in);
  ws.grad_support_in.topRows(count).noalias() = grad_support * theta_of(below_layer).transpose();
  Matrix& grad_stacked = ws.grad_stacked[below];
  grad_stacked.setZero(static_cast<Eigen::Index>(n) * batch, ws.grad_support_in.cols());
  for (std::size_t i = 0; i < ws.support.size(); ++i) {
    grad_stacked.row(ws.support[i]) = ws.grad_support_in.row(static_cast<Eigen::Index>(i));
  }
  chebyshev_backward<Scalar>(graph, grad_stacked, batch, below_layer.in, order);
  ws.grad_pre[below - 1] =
      grad_stacked.leftCols(below_layer.in).array() * relu_mask<Scalar>(ws.pre[below - 1]);

  for (int l = below - 1; l >= 0; --l) {
    const LayerView& layer = layers_[l];
    accumulate(layer, ws.stacked[l], ws.grad_pre[l]);
    if (l == 0) break;
    Matrix& grad_in = ws.grad_stacked[l];
    grad_in.noalias() = ws.grad_pre[l] * theta_of(layer).transpose();
    chebyshev_backward<Scalar>(graph, grad_in, batch, layer.in, order);
    ws.grad_pre[l - 1] = grad_in.leftCols(layer.in).array() * relu_mask<Scalar>(ws.pre[l - 1]);
  }
}

template <typename Scalar>
void BasicChebGcn<Scalar>::forward_all(const Laplacian& graph,
                                       std::span<const Matrix* const> states, Workspace& ws,
                                       Matrix& q) const {
  const int batch = static_cast<int>(states.size());
  const int n = graph.nodes();
  const int features = config_.input_features;
  prepare(graph, batch, ws);
  stack_inputs(states, ws);
  forward_layers(graph, static_cast<int>(layers_.size()), ws);
  const int top = layers_.back().out;
  const Eigen::Map<const Vector> w(parameters_.data() + head_, top);
  ws.q.resize(ws.head_in.rows());
  ws.q.noalias() = ws.head_in * w;
  ws.q.array() += parameters_[head_ + top];
  q = Eigen::Map<const Matrix>(ws.q.data(), n, batch).transpose();
  ws.state_means.resize(batch, features);
  for (int b = 0; b < batch; ++b) {
    const Matrix& x = *states[b];
    if (has_prior())
      q.row(b).noalias() += (x * prior_vector()).transpose();
    ws.state_means.row(b) = x.colwise().mean();
    if (config_.state_value)
      q.row(b).array() += ws.state_means.row(b).dot(value_vector().transpose());
  }
}

template <typename Scalar>
void BasicChebGcn<Scalar>::backward_all(const Laplacian& graph, const Matrix& grad_q, Workspace& ws,
                                        std::span<Scalar> gradient) const {
  const int batch = ws.batch;
  const int n = ws.nodes;
  const int features = config_.input_features;
  MAGEX_CHECK_EQ(graph.nodes(), n);
  MAGEX_CHECK_EQ(grad_q.rows(), batch);
  MAGEX_CHECK_EQ(grad_q.cols(), n);
  MAGEX_CHECK_EQ(gradient.size(), parameters_.size());
  const int order = config_.chebyshev_order;
  const int last = static_cast<int>(layers_.size()) - 1;
  // Node-major d loss / d q: row v B + b, the layout of the stacked matrices.
  Vector dq(static_cast<Eigen::Index>(n) * batch);
  for (int v = 0; v < n; ++v)
    for (int b = 0; b < batch; ++b)
      dq(static_cast<Eigen::Index>(v) * batch + b) = grad_q(b, v);
  // State value: q(b, v) += mean row of s_b . u for every v. Learned prior: q(b, v) += X_b[v] . p,
  // and X_b[v] is row v B + b of block 0 of stacked[0].
  if (config_.state_value) {
    const Vector row_sums = grad_q.rowwise().sum();
    Eigen::Map<Vector>(gradient.data() + value_, features).noalias() +=
        ws.state_means.transpose() * row_sums;
  }
  if (config_.learned_prior) {
    Eigen::Map<Vector>(gradient.data() + prior_offset_, features).noalias() +=
        ws.stacked[0].leftCols(features).transpose() * dq;
  }
  const LayerView& top = layers_[last];
  const Eigen::Map<const Vector> w(parameters_.data() + head_, top.out);
  Eigen::Map<Vector>(gradient.data() + head_, top.out).noalias() += ws.head_in.transpose() * dq;
  gradient[head_ + top.out] += dq.sum();
  ws.grad_pre[last].noalias() = dq * w.transpose();
  ws.grad_pre[last].array() *= relu_mask<Scalar>(ws.pre[last]);
  for (int l = last; l >= 0; --l) {
    const LayerView& layer = layers_[l];
    const Eigen::Map<const Matrix> theta(parameters_.data() + layer.theta,
                                         static_cast<Eigen::Index>(order) * layer.in, layer.out);
    Eigen::Map<Matrix>(gradient.data() + layer.theta, static_cast<Eigen::Index>(order) * layer.in,
                       layer.out)
        .noalias() += ws.stacked[l].transpose() * ws.grad_pre[l];
    Eigen::Map<Vector>(gradient.data() + layer.bias, layer.out) +=
        ws.grad_pre[l].colwise().sum().transpose();
    if (l == 0)
      break;
    Matrix& grad_in = ws.grad_stacked[l];
    grad_in.noalias() = ws.grad_pre[l] * theta.transpose();
    chebyshev_backward<Scalar>(graph, grad_in, batch, layer.in, order);
    ws.grad_pre[l - 1] = grad_in.leftCols(layer.in).array() * relu_mask<Scalar>(ws.pre[l - 1]);
  }
}

template class BasicChebGcn<float>;
template class BasicChebGcn<double>;

ChebGcn with_chebyshev_order(const ChebGcn& network, int order) {
  const ChebGcnConfig& from = network.config();
  if (order < from.chebyshev_order) {
    throw ConfigError("chebyshev_order", std::to_string(order),
                      "must be >= the model's K = " + std::to_string(from.chebyshev_order));
  }
  ChebGcnConfig to = from;
  to.chebyshev_order = order;
  ChebGcn out(to, 0);
  const std::span<const float> p = network.parameters();
  std::vector<float> q;
  q.reserve(out.parameter_count());
  std::size_t at = 0;
  int in = from.input_features;
  for (int width : from.layer_widths) {
    // Theta is K F_in x F_out, row k F_in + f: the blocks of T_0 .. T_{K-1}, then the bias.
    const std::size_t block = static_cast<std::size_t>(in) * static_cast<std::size_t>(width);
    const std::size_t kept = static_cast<std::size_t>(from.chebyshev_order) * block;
    q.insert(q.end(), p.begin() + static_cast<std::ptrdiff_t>(at),
             p.begin() + static_cast<std::ptrdiff_t>(at + kept));
    q.insert(q.end(), static_cast<std::size_t>(order - from.chebyshev_order) * block, 0.0f);
    at += kept;
    q.insert(q.end(), p.begin() + static_cast<std::ptrdiff_t>(at),
             p.begin() + static_cast<std::ptrdiff_t>(at + static_cast<std::size_t>(width)));
    at += static_cast<std::size_t>(width);
    in = width;
  }
  q.insert(q.end(), p.begin() + static_cast<std::ptrdiff_t>(at), p.end());  // head, state value
  MAGEX_CHECK_EQ(q.size(), out.parameter_count());
  std::copy(q.begin(), q.end(), out.parameters().begin());
  return out;
}

}  // namespace magex::learn
