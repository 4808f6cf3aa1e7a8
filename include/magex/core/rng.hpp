// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <initializer_list>
#include <span>
#include <string_view>
#include <vector>

#include "magex/core/check.hpp"

namespace magex {

/// Mixes a root seed with stream ids (trial, agent, ...) into an independent seed. The one fixed
/// mixing function for every per-trial and per-agent stream (SplitMix64 finaliser, Steele et al.
/// 2014). Seed 0 is an ordinary seed.
std::uint64_t mix_seed(std::uint64_t root, std::initializer_list<std::uint64_t> ids);

/// Mixes a string (a map name, say) into a 64-bit id with FNV-1a, for use with `mix_seed`.
std::uint64_t hash_string(std::string_view text);

/// Pseudo-random generator xoshiro256** (Blackman and Vigna 2018) with its own distributions, so
/// that the same seed gives the same numbers on every compiler and standard library (the std
/// distributions are implementation-defined). Not thread-safe: one Rng per thread or trial.
class Rng {
 public:
  explicit Rng(std::uint64_t seed);

  /// Next raw 64-bit value. Inline with `uniform_index`: the planners' local searches draw
  /// once per move.
  std::uint64_t next_u64() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  /// Uniform integer in [0, n), n > 0, without modulo bias (Lemire 2019).
  std::uint64_t uniform_index(std::uint64_t n) {
    MAGEX_CHECK(n > 0);
    std::uint64_t x = next_u64();
    __uint128_t m = static_cast<__uint128_t>(x) * n;
    auto low = static_cast<std::uint64_t>(m);
    if (low < n) {
      const std::uint64_t threshold = (0 - n) % n;
      while (low < threshold) {
        x = next_u64();
        m = static_cast<__uint128_t>(x) * n;
        low = static_cast<std::uint64_t>(m);
      }
    }
    return static_cast<std::uint64_t>(m >> 64);
  }
  /// Uniform integer in [lo, hi], lo <= hi.
  std::int64_t uniform_int(std::int64_t lo, std::int64_t hi);
  /// Uniform double in [0, 1) with 53 random bits.
  double uniform01();
  /// Uniform double in [lo, hi).
  double uniform(double lo, double hi);
  /// True with probability p.
  bool bernoulli(double p);
  /// Standard normal deviate (Box-Muller, no cached second value).
  double normal();

  /// Fisher-Yates shuffle of a span.
  template <typename T>
  void shuffle(std::span<T> items) {
    for (std::size_t i = items.size(); i > 1; --i) {
      std::size_t j = uniform_index(i);
      std::swap(items[i - 1], items[j]);
    }
  }
  template <typename T>
  void shuffle(std::vector<T>& items) {
    shuffle(std::span<T>(items));
  }

  /// k distinct indices from [0, n), in increasing order (Floyd's algorithm then sort).
  std::vector<std::size_t> sample_indices(std::size_t n, std::size_t k);

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

  std::uint64_t s_[4];
};

}  // namespace magex
