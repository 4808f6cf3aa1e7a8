// SPDX-License-Identifier: MIT
#include "magex/learn/transition_io.hpp"

#include <string>
#include <vector>

namespace magex::learn {

void write_transition(BinaryWriter& out, std::uint32_t map_index, const Transition& t) {
  out.put<std::uint32_t>(map_index);
  out.put<std::int32_t>(static_cast<std::int32_t>(t.state.cols()));
  out.put_span(std::span<const float>(t.state.data(), static_cast<std::size_t>(t.state.size())));
  out.put_span(
      std::span<const float>(t.next_state.data(), static_cast<std::size_t>(t.next_state.size())));
  out.put<std::int32_t>(t.action);
  out.put<float>(t.reward);
  out.put<float>(t.discount);
  out.put<std::uint8_t>(t.done ? 1 : 0);
  out.put_span(std::span<const std::uint8_t>(t.next_valid));
}

Transition read_transition(BinaryReader& in,
                           std::span<const std::shared_ptr<const ScaledLaplacian>> graphs,
                           int width, std::uint32_t& map_index) {
  map_index = in.get<std::uint32_t>();
  if (map_index >= graphs.size())
    in.fail("bad transition map index " + std::to_string(map_index));
  Transition t;
  t.graph = graphs[map_index];
  const int n = t.graph->nodes();
  const auto cols = in.get<std::int32_t>();
  if (cols != width) {
    in.fail("bad transition feature width " + std::to_string(cols) + ", expected " +
            std::to_string(width));
  }
  const auto size = static_cast<std::uint64_t>(n) * static_cast<std::uint64_t>(cols);
  const auto state = in.get_vector<float>(size);
  const auto next_state = in.get_vector<float>(size);
  if (state.size() != size || next_state.size() != size)
    in.fail("bad transition state size");
  t.state = Eigen::Map<const FeatureMatrix>(state.data(), n, cols);
  t.next_state = Eigen::Map<const FeatureMatrix>(next_state.data(), n, cols);
  t.action = in.get<std::int32_t>();
  t.reward = in.get<float>();
  t.discount = in.get<float>();
  t.done = in.get<std::uint8_t>() != 0;
  t.next_valid = in.get_vector<std::uint8_t>(static_cast<std::uint64_t>(n));
  if (t.action < 0 || t.action >= n || !(t.discount >= 0.0f && t.discount <= 1.0f) ||
      (!t.next_valid.empty() && t.next_valid.size() != static_cast<std::size_t>(n))) {
    in.fail("bad transition");
  }
  return t;
}

}  // namespace magex::learn
