// SPDX-License-Identifier: MIT
#include "magex/learn/td_loss.hpp"

#include <cmath>

#include "magex/core/check.hpp"
#include "magex/core/error.hpp"

namespace magex::learn {

std::string td_loss_name(TdLoss loss) { return loss == TdLoss::kSquared ? "squared" : "huber"; }

TdLoss parse_td_loss(const std::string& name) {
  if (name == "squared") return TdLoss::kSquared;
  if (name == "huber") return TdLoss::kHuber;
  throw ConfigError("loss", name, "must be one of squared, huber");
}

double td_loss(TdLoss loss, std::span<const float> q, std::span<const float> targets,
               std::span<float> grad_q, double huber_delta) {
  MAGEX_CHECK_EQ(q.size(), targets.size());
  MAGEX_CHECK_EQ(q.size(), grad_q.size());
  MAGEX_CHECK(!q.empty());
  MAGEX_CHECK(huber_delta > 0.0);
  const double inv_batch = 1.0 / static_cast<double>(q.size());
  double total = 0.0;
  for (std::size_t b = 0; b < q.size(); ++b) {
    const double delta = static_cast<double>(q[b]) - static_cast<double>(targets[b]);
    double grad = delta;
    if (loss == TdLoss::kHuber && std::abs(delta) > huber_delta) {
      total += huber_delta * (std::abs(delta) - 0.5 * huber_delta);
      grad = delta > 0.0 ? huber_delta : -huber_delta;
    } else {
      total += 0.5 * delta * delta;
    }
    grad_q[b] = static_cast<float>(grad * inv_batch);
  }
  return total * inv_batch;
}

}  // namespace magex::learn
