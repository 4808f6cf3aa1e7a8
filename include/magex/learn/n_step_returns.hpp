// SPDX-License-Identifier: MIT
#pragma once

#include <deque>
#include <vector>

#include "magex/learn/replay_buffer.hpp"

namespace magex::learn {

/// n-step returns over each agent's chain of transitions (Sutton and Barto 2018, section 7.1;
/// Mnih et al. 2016 for n-step Q-learning): agent i's one-step transitions wait until n of them
/// follow one another; the oldest then leaves with r_0 + g_0 r_1 + g_0 g_1 r_2 + ... (g_j its
/// j-th discount), the discount g_0 ... g_{n-1} and the n-th's s' to bootstrap from. n = 0 waits
/// for the episode's end (Monte Carlo returns). A terminal transition, or a break in the chain
/// (the agent found no node), sends every waiting one on with what it has. A value type; one per
/// episode.
class NStepReturns {
 public:
  /// `n` >= 0 transitions per return (1 passes each transition on as it is).
  NStepReturns(int n, int num_agents) : n_(n), pending_(static_cast<std::size_t>(num_agents)) {}
  /// Takes agent's next closed transition; appends the returns now complete to `out`, oldest
  /// first.
  void push(int agent, Transition transition, std::vector<Transition>& out);
  /// The agent's chain breaks: every waiting return leaves with what it has, into `out`.
  void flush(int agent, std::vector<Transition>& out);

 private:
  int n_;
  std::vector<std::deque<Transition>> pending_;  ///< per agent: closed, awaiting their return
};

}  // namespace magex::learn
