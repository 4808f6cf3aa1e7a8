// SPDX-License-Identifier: MIT
#include "magex/learn/n_step_returns.hpp"

#include <utility>

namespace magex::learn {
namespace {

// The first of q's transitions with the next count - 1 folded in: r_0 + g_0 r_1 + g_0 g_1 r_2
// + ..., the discount g_0 ... g_{count-1} (0 when the last is terminal), the last's s'.
// The front is taken over (the caller pops it next); the last stays for the returns after it.
Transition folded(std::deque<Transition>& q, std::size_t count) {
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

}  // namespace

void NStepReturns::push(int agent, Transition transition, std::vector<Transition>& out) {
  std::deque<Transition>& q = pending_[static_cast<std::size_t>(agent)];
  const bool done = transition.done;
  q.push_back(std::move(transition));
  if (done) {
    flush(agent, out);
  } else if (n_ > 0 && q.size() >= static_cast<std::size_t>(n_)) {
    out.push_back(folded(q, static_cast<std::size_t>(n_)));
    q.pop_front();
  }
}

void NStepReturns::flush(int agent, std::vector<Transition>& out) {
  std::deque<Transition>& q = pending_[static_cast<std::size_t>(agent)];
  while (!q.empty()) {
    out.push_back(folded(q, q.size()));
    q.pop_front();
  }
}

}  // namespace magex::learn
