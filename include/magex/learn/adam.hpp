// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace magex::learn {

/// Settings of the Adam optimiser.
struct AdamConfig {
  double learning_rate = 0.01;  ///< the paper's learning rate
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
  double max_grad_norm = 0.0;  ///< clip the global L2 norm of the gradient to this; 0 = no clipping
  /// Throws ConfigError for a learning rate <= 0, betas outside [0, 1), epsilon <= 0 or a
  /// negative clipping norm.
  void validate() const;
};

/// Adam (Kingma and Ba 2015, ICLR, "Adam: a method for stochastic optimization") with bias
/// correction, over one flat parameter vector, with optional global gradient-norm clipping
/// applied before the moment updates. Allocation-free after construction.
class Adam {
 public:
  /// Validates config; moments sized for `parameter_count` parameters, all zero.
  Adam(const AdamConfig& config, std::size_t parameter_count);

  /// One step: params -= lr * m_hat / (sqrt(v_hat) + eps). Clips `gradient` in place when
  /// clipping is on. Returns the gradient's L2 norm before clipping.
  double step(std::span<float> parameters, std::span<float> gradient);

  const AdamConfig& config() const { return config_; }
  /// Changes the learning rate for the steps that follow (a schedule); throws ConfigError
  /// unless it is finite and > 0.
  void set_learning_rate(double learning_rate);
  /// Steps taken so far.
  std::int64_t steps() const { return steps_; }
  /// First and second moment estimates (for checkpoints).
  std::span<const float> first_moment() const { return m_; }
  std::span<const float> second_moment() const { return v_; }
  /// Restores a checkpointed state. Precondition: sizes equal parameter_count.
  void restore(std::int64_t steps, std::span<const float> first, std::span<const float> second);

 private:
  AdamConfig config_;
  std::int64_t steps_ = 0;
  std::vector<float> m_;
  std::vector<float> v_;
};

}  // namespace magex::learn
