// SPDX-License-Identifier: MIT
#include "magex/learn/cheb_gcn.hpp"

#include <cmath>
#include <string>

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
                        "must be one of: paper, paper+distance, extended, custom");
    }
    if (feature_count(set) != input_features) {
      throw ConfigError("input_features", std::to_string(input_features),
                        "feature set '" + feature_set + "' has " +
                            std::to_string(feature_count(set)) + " features");
    }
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
  return count + static_cast<std::size_t>(in) + 1;
}

namespace {

/// dst(v, b, :) += alpha * sum_u L~(v, u) src(u, b, :), where X(v, b, f) is stored at
/// X[(v * batch + b) * stride + f]. src and dst are distinct column blocks of width `width`.
template <typename Scalar>
void spmm_add(const BasicScaledLaplacian<Scalar>& graph, Scalar alpha, const Scalar* src,
              Scalar* dst, int batch, int width, int stride) {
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
        for (int f = 0; f < width; ++f) db[f] += w * sb[f];
      }
    }
  }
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
  MAGEX_CHECK_EQ(head_ + in + 1, parameters_.size());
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
                                    Vector& q) const {
  const Matrix* states[1] = {&features};
  prepare(graph, 1, ws);
  stack_inputs(states, ws);
  forward_layers(graph, static_cast<int>(layers_.size()), ws);
  const Eigen::Map<const Vector> w(parameters_.data() + head_, layers_.back().out);
  q.resize(graph.nodes());
  q.noalias() = ws.head_in * w;
  q.array() += parameters_[head_ + layers_.back().out];
}

template <typename Scalar>
void BasicChebGcn<Scalar>::q_values_batch(const Laplacian& graph,
                                          std::span<const Matrix* const> states, Workspace& ws,
                                          Matrix& q) const {
  const int batch = static_cast<int>(states.size());
  prepare(graph, batch, ws);
  stack_inputs(states, ws);
  forward_layers(graph, static_cast<int>(layers_.size()), ws);
  const Eigen::Map<const Vector> w(parameters_.data() + head_, layers_.back().out);
  ws.q.resize(ws.head_in.rows());
  ws.q.noalias() = ws.head_in * w;
  ws.q.array() += parameters_[head_ + layers_.back().out];
  // ws.q holds node-major n x B; callers want one row per state.
  q = Eigen::Map<const Matrix>(ws.q.data(), graph.nodes(), batch).transpose();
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
  forward_layers(graph, last, ws);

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
  // gathered(b, k F + f) = sum_v T_k(a_b, v) H(v B + b, f) for the last layer's input H.
  const LayerView& layer = layers_[last];
  const Matrix& input = ws.stacked[last];
  const Eigen::Index stride = input.cols();
  ws.gathered.setZero(batch, static_cast<Eigen::Index>(order) * layer.in);
  for (int b = 0; b < batch; ++b) {
    for (int k = 0; k < order; ++k) {
      Scalar* __restrict g = &ws.gathered(b, k * layer.in);
      const Scalar* r = &ws.rows(b * order + k, 0);
      for (int v = 0; v < n; ++v) {
        if (r[v] == Scalar(0)) continue;
        const Scalar* __restrict h = input.data() + (static_cast<Eigen::Index>(v) * batch + b) * stride;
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

  // Head: q_b = h_b . w + c.
  const LayerView& top = layers_[last];
  const Eigen::Map<const Vector> w(parameters_.data() + head_, top.out);
  Eigen::Map<Vector>(gradient.data() + head_, top.out).noalias() += ws.head_in.transpose() * dq;
  gradient[head_ + top.out] += dq.sum();

  // Last Chebyshev layer, evaluated at the chosen nodes only.
  Matrix& grad_top = ws.grad_pre[last];
  grad_top.noalias() = dq * w.transpose();
  grad_top.array() *= relu_mask<Scalar>(ws.pre[last]);
  Eigen::Map<Matrix>(gradient.data() + top.theta, static_cast<Eigen::Index>(order) * top.in,
                     top.out)
      .noalias() += ws.gathered.transpose() * grad_top;
  Eigen::Map<Vector>(gradient.data() + top.bias, top.out) += grad_top.colwise().sum().transpose();
  if (last == 0) return;

  const Eigen::Map<const Matrix> theta_top(parameters_.data() + top.theta,
                                           static_cast<Eigen::Index>(order) * top.in, top.out);
  ws.grad_gathered.noalias() = grad_top * theta_top.transpose();
  // d H(v B + b, f) = sum_k T_k(a_b, v) d gathered(b, k F + f).
  Matrix& grad_h = ws.grad_pre[last - 1];
  grad_h.setZero(static_cast<Eigen::Index>(n) * batch, top.in);
  for (int b = 0; b < batch; ++b) {
    for (int k = 0; k < order; ++k) {
      const Scalar* __restrict g = &ws.grad_gathered(b, k * top.in);
      const Scalar* r = &ws.rows(b * order + k, 0);
      for (int v = 0; v < n; ++v) {
        if (r[v] == Scalar(0)) continue;
        Scalar* __restrict h = &grad_h(static_cast<Eigen::Index>(v) * batch + b, 0);
        for (int f = 0; f < top.in; ++f) h[f] += r[v] * g[f];
      }
    }
  }
  grad_h.array() *= relu_mask<Scalar>(ws.pre[last - 1]);

  for (int l = last - 1; l >= 0; --l) {
    const LayerView& layer = layers_[l];
    const Matrix& grad_pre = ws.grad_pre[l];
    Eigen::Map<Matrix>(gradient.data() + layer.theta,
                       static_cast<Eigen::Index>(order) * layer.in, layer.out)
        .noalias() += ws.stacked[l].transpose() * grad_pre;
    Eigen::Map<Vector>(gradient.data() + layer.bias, layer.out) +=
        grad_pre.colwise().sum().transpose();
    if (l == 0) break;
    const Eigen::Map<const Matrix> theta(parameters_.data() + layer.theta,
                                         static_cast<Eigen::Index>(order) * layer.in, layer.out);
    Matrix& grad_stacked = ws.grad_stacked[l];
    grad_stacked.noalias() = grad_pre * theta.transpose();
    chebyshev_backward<Scalar>(graph, grad_stacked, batch, layer.in, order);
    ws.grad_pre[l - 1] = grad_stacked.leftCols(layer.in).array() * relu_mask<Scalar>(ws.pre[l - 1]);
  }
}

template class BasicChebGcn<float>;
template class BasicChebGcn<double>;

}  // namespace magex::learn
