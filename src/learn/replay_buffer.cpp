// SPDX-License-Identifier: MIT
#include "magex/learn/replay_buffer.hpp"

#include <utility>

#include "magex/core/check.hpp"

namespace magex::learn {

ReplayBuffer::ReplayBuffer(std::size_t capacity) : capacity_(capacity) {
  MAGEX_CHECK(capacity >= 1);
  items_.reserve(capacity);
}

void ReplayBuffer::push(Transition transition) {
  MAGEX_CHECK(transition.graph != nullptr);
  const int n = transition.graph->nodes();
  MAGEX_CHECK_EQ(transition.state.rows(), n);
  MAGEX_CHECK_EQ(transition.next_state.rows(), n);
  MAGEX_CHECK_EQ(transition.state.cols(), transition.next_state.cols());
  MAGEX_CHECK(transition.action >= 0 && transition.action < n);
  MAGEX_CHECK(transition.next_valid.empty() ||
              transition.next_valid.size() == static_cast<std::size_t>(n));
  MAGEX_CHECK(transition.discount >= 0.0f && transition.discount <= 1.0f);
  ++pushed_;
  if (items_.size() < capacity_) {
    items_.push_back(std::move(transition));
    return;
  }
  items_[next_] = std::move(transition);
  next_ = (next_ + 1) % capacity_;
}

const Transition& ReplayBuffer::at(std::size_t i) const {
  MAGEX_CHECK_LT(i, items_.size());
  return items_[(next_ + i) % items_.size()];
}

void ReplayBuffer::sample(std::size_t count, Rng& rng, std::vector<const Transition*>& out) const {
  MAGEX_CHECK(!items_.empty());
  out.resize(count);
  for (std::size_t i = 0; i < count; ++i) out[i] = &items_[rng.uniform_index(items_.size())];
}

void ReplayBuffer::restore(std::vector<Transition> slots, std::size_t next, std::uint64_t pushed) {
  MAGEX_CHECK_LE(slots.size(), capacity_);
  MAGEX_CHECK(next == 0 || next < slots.size());
  items_ = std::move(slots);
  items_.reserve(capacity_);
  next_ = next;
  pushed_ = pushed;
}

}  // namespace magex::learn
