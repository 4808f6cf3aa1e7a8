// SPDX-License-Identifier: MIT
#include "magex/learn/adam.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "magex/core/check.hpp"
#include "magex/core/error.hpp"

namespace magex::learn {

void AdamConfig::validate() const {
  if (!(learning_rate > 0.0 && std::isfinite(learning_rate))) {
    throw ConfigError("learning_rate", std::to_string(learning_rate), "must be finite and > 0");
  }
  if (!(beta1 >= 0.0 && beta1 < 1.0)) {
    throw ConfigError("beta1", std::to_string(beta1), "must be in [0, 1)");
  }
  if (!(beta2 >= 0.0 && beta2 < 1.0)) {
    throw ConfigError("beta2", std::to_string(beta2), "must be in [0, 1)");
  }
  if (!(epsilon > 0.0)) throw ConfigError("epsilon", std::to_string(epsilon), "must be > 0");
  if (!(max_grad_norm >= 0.0)) {
    throw ConfigError("max_grad_norm", std::to_string(max_grad_norm), "must be >= 0 (0 = off)");
  }
}

Adam::Adam(const AdamConfig& config, std::size_t parameter_count)
    : config_(config), m_(parameter_count, 0.0f), v_(parameter_count, 0.0f) {
  config_.validate();
}

void Adam::set_learning_rate(double learning_rate) {
  AdamConfig next = config_;
  next.learning_rate = learning_rate;
  next.validate();
  config_ = next;
}

double Adam::step(std::span<float> parameters, std::span<float> gradient) {
  MAGEX_CHECK_EQ(parameters.size(), m_.size());
  MAGEX_CHECK_EQ(gradient.size(), m_.size());
  double sum_sq = 0.0;
  for (float g : gradient) sum_sq += static_cast<double>(g) * g;
  const double norm = std::sqrt(sum_sq);
  if (config_.max_grad_norm > 0.0 && norm > config_.max_grad_norm) {
    const float scale = static_cast<float>(config_.max_grad_norm / norm);
    for (float& g : gradient) g *= scale;
  }
  ++steps_;
  // 1 - beta in double: 1.0f - 0.999f is off by 1.3e-5 relative.
  const auto b1 = static_cast<float>(config_.beta1);
  const auto b2 = static_cast<float>(config_.beta2);
  const auto one_minus_b1 = static_cast<float>(1.0 - config_.beta1);
  const auto one_minus_b2 = static_cast<float>(1.0 - config_.beta2);
  const double t = static_cast<double>(steps_);
  // Bias corrections folded into the step size (Kingma and Ba 2015, end of section 2).
  const auto step_size = static_cast<float>(config_.learning_rate *
                                            std::sqrt(1.0 - std::pow(config_.beta2, t)) /
                                            (1.0 - std::pow(config_.beta1, t)));
  const auto eps = static_cast<float>(config_.epsilon * std::sqrt(1.0 - std::pow(config_.beta2, t)));
  const std::size_t count = m_.size();
  for (std::size_t i = 0; i < count; ++i) {
    const float g = gradient[i];
    m_[i] = b1 * m_[i] + one_minus_b1 * g;
    v_[i] = b2 * v_[i] + one_minus_b2 * g * g;
    parameters[i] -= step_size * m_[i] / (std::sqrt(v_[i]) + eps);
  }
  return norm;
}

void Adam::restore(std::int64_t steps, std::span<const float> first,
                   std::span<const float> second) {
  MAGEX_CHECK_EQ(first.size(), m_.size());
  MAGEX_CHECK_EQ(second.size(), v_.size());
  steps_ = steps;
  std::copy(first.begin(), first.end(), m_.begin());
  std::copy(second.begin(), second.end(), v_.begin());
}

}  // namespace magex::learn
