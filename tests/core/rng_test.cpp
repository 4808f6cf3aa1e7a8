// SPDX-License-Identifier: MIT
#include "magex/core/rng.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <vector>

namespace magex {
namespace {

TEST(Rng, SameSeedGivesSameSequence) {
  Rng a(42);
  Rng b(42);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.next_u64(), b.next_u64());
}

TEST(Rng, SeedZeroIsAnOrdinarySeed) {
  Rng a(0);
  Rng b(1);
  std::set<std::uint64_t> values;
  for (int i = 0; i < 100; ++i) values.insert(a.next_u64());
  EXPECT_EQ(values.size(), 100u);
  EXPECT_NE(Rng(0).next_u64(), b.next_u64());
}

TEST(Rng, MatchesTheReferenceXoshiro256StarStar) {
  // Reference values from an independent implementation of SplitMix64 seeding followed by
  // xoshiro256** (Blackman and Vigna 2018); every seeded result in magex depends on this stream.
  Rng rng(12345);
  EXPECT_EQ(rng.next_u64(), 0xbe6a36374160d49bull);
  EXPECT_EQ(rng.next_u64(), 0x214aaa0637a688c6ull);
  EXPECT_EQ(rng.next_u64(), 0xf69d16de9954d388ull);
}

TEST(Rng, UniformIndexStaysInRangeAndHitsEveryValue) {
  Rng rng(7);
  std::vector<int> counts(7, 0);
  for (int i = 0; i < 7000; ++i) {
    const auto v = rng.uniform_index(7);
    ASSERT_LT(v, 7u);
    ++counts[v];
  }
  for (int c : counts) {
    EXPECT_GT(c, 850);
    EXPECT_LT(c, 1150);
  }
}

TEST(Rng, UniformIntIsInclusive) {
  Rng rng(3);
  bool saw_lo = false;
  bool saw_hi = false;
  for (int i = 0; i < 1000; ++i) {
    const auto v = rng.uniform_int(-2, 2);
    ASSERT_GE(v, -2);
    ASSERT_LE(v, 2);
    saw_lo |= v == -2;
    saw_hi |= v == 2;
  }
  EXPECT_TRUE(saw_lo && saw_hi);
}

TEST(Rng, Uniform01IsInUnitInterval) {
  Rng rng(9);
  double sum = 0.0;
  for (int i = 0; i < 10000; ++i) {
    const double u = rng.uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / 10000.0, 0.5, 0.02);
}

TEST(Rng, SampleIndicesAreDistinctSortedAndInRange) {
  Rng rng(11);
  const auto picks = rng.sample_indices(100, 30);
  ASSERT_EQ(picks.size(), 30u);
  EXPECT_TRUE(std::is_sorted(picks.begin(), picks.end()));
  EXPECT_EQ(std::set<std::size_t>(picks.begin(), picks.end()).size(), 30u);
  EXPECT_LT(picks.back(), 100u);
  EXPECT_EQ(rng.sample_indices(5, 5), (std::vector<std::size_t>{0, 1, 2, 3, 4}));
}

TEST(Rng, ShuffleIsAPermutation) {
  Rng rng(5);
  std::vector<int> items{1, 2, 3, 4, 5, 6, 7, 8};
  rng.shuffle(items);
  std::vector<int> sorted = items;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, (std::vector<int>{1, 2, 3, 4, 5, 6, 7, 8}));
}

TEST(MixSeed, DistinctStreamsGetDistinctSeeds) {
  std::set<std::uint64_t> seeds;
  for (std::uint64_t trial = 0; trial < 20; ++trial) {
    for (std::uint64_t agent = 0; agent < 10; ++agent) seeds.insert(mix_seed(1, {trial, agent}));
  }
  EXPECT_EQ(seeds.size(), 200u);
  EXPECT_EQ(mix_seed(1, {2, 3}), mix_seed(1, {2, 3}));
  EXPECT_NE(mix_seed(1, {2, 3}), mix_seed(1, {3, 2}));
  EXPECT_NE(mix_seed(0, {}), mix_seed(1, {}));
}

TEST(HashString, IsStableAndDistinguishes) {
  EXPECT_EQ(hash_string("lab_f_scan"), hash_string("lab_f_scan"));
  EXPECT_NE(hash_string("lab_f_scan"), hash_string("lab_b_scan"));
  EXPECT_EQ(hash_string(""), 0xcbf29ce484222325ull);  // the FNV-1a offset basis
}

}  // namespace
}  // namespace magex
