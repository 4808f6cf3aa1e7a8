// SPDX-License-Identifier: MIT
#pragma once

#include <span>
#include <string>

namespace magex::learn {

/// Which function of the TD error delta = Q(s, a) - y the learner minimises.
enum class TdLoss {
  kSquared,  ///< delta^2 / 2 (the paper's loss, with the square the print lacks)
  kHuber,    ///< delta^2 / 2 for |delta| <= kappa, kappa (|delta| - kappa / 2) beyond (Huber 1964)
};

/// "squared" or "huber".
std::string td_loss_name(TdLoss loss);
/// Parses "squared" or "huber"; throws ConfigError naming the key 'loss' and the known names.
TdLoss parse_td_loss(const std::string& name);

/// The batch loss (1/B) sum_b l(q_b - y_b) and its gradient d loss / d q_b written to grad_q.
/// Precondition: q, targets and grad_q have the same size B >= 1; huber_delta > 0.
double td_loss(TdLoss loss, std::span<const float> q, std::span<const float> targets,
               std::span<float> grad_q, double huber_delta = 1.0);

}  // namespace magex::learn
