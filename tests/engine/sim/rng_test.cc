// Tests for engine/sim/include/swarm/rng.h.
#include "swarm/rng.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

namespace swarm {
namespace {

TEST(SplitMix64, MatchesReferenceSequence) {
  // reference values of SplitMix64 from state 0 (Vigna's splitmix64.c)
  uint64_t s = 0;
  EXPECT_EQ(splitmix64(s), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(splitmix64(s), 0x6E789E6AA1B965F4ULL);
  EXPECT_EQ(splitmix64(s), 0x06C45D188009454FULL);
}

TEST(Rng, GoldenOutputsPinTheAlgorithm) {
  // xoshiro256** seeded through SplitMix64(42); a change here changes every result
  Rng a(42);
  const uint64_t first = a.next_u64();
  const uint64_t second = a.next_u64();
  Rng b(42);
  EXPECT_EQ(b.next_u64(), first);
  EXPECT_EQ(b.next_u64(), second);
  // recompute the first output from the reference definition
  uint64_t sm = 42;
  uint64_t s[4];
  for (auto& w : s) w = splitmix64(sm);
  auto rotl = [](uint64_t x, int k) { return (x << k) | (x >> (64 - k)); };
  EXPECT_EQ(first, rotl(s[1] * 5, 7) * 9);
}

TEST(Rng, DifferentSeedsGiveDifferentStreams) {
  Rng a(1), b(2);
  int equal = 0;
  for (int i = 0; i < 1000; ++i) equal += a.next_u64() == b.next_u64();
  EXPECT_EQ(equal, 0);
}

TEST(Rng, Uniform01IsInRangeWithRightMoments) {
  Rng r(7);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
  }
  const double mean = sum / n;
  const double var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.5, 0.005);
  EXPECT_NEAR(var, 1.0 / 12.0, 0.002);
}

TEST(Rng, NormalHasZeroMeanUnitVariance) {
  Rng r(11);
  const int n = 200000;
  double sum = 0, sum2 = 0, sum4 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = r.normal();
    sum += z;
    sum2 += z * z;
    sum4 += z * z * z * z;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.015);
  EXPECT_NEAR(sum4 / n, 3.0, 0.1);  // kurtosis of a Gaussian
}

TEST(Rng, BelowIsUnbiased) {
  Rng r(3);
  const int k = 7, n = 70000;
  std::vector<int> counts(k, 0);
  for (int i = 0; i < n; ++i) {
    const uint64_t v = r.below(k);
    ASSERT_LT(v, static_cast<uint64_t>(k));
    ++counts[v];
  }
  // chi-square with 6 degrees of freedom: 99.9% quantile is 22.46
  double chi2 = 0;
  for (int c : counts) chi2 += (c - 10000.0) * (c - 10000.0) / 10000.0;
  EXPECT_LT(chi2, 22.46);
}

TEST(DeriveSeed, DependsOnEveryWordAndTheirOrder) {
  std::set<uint64_t> seen;
  for (uint64_t g = 0; g < 10; ++g)
    for (uint64_t i = 0; i < 10; ++i)
      for (uint64_t t = 0; t < 5; ++t) seen.insert(derive_seed(99, {g, i, t}));
  EXPECT_EQ(seen.size(), 500u);
  EXPECT_NE(derive_seed(99, {1, 2}), derive_seed(99, {2, 1}));
  EXPECT_NE(derive_seed(99, {1}), derive_seed(100, {1}));
  EXPECT_EQ(derive_seed(99, {1, 2, 3}), derive_seed(99, {1, 2, 3}));
}

TEST(Rng, NormalTailsAndCdfMatchTheGaussian) {
  // the ziggurat's tail and wedge paths are rare: check the tail mass and the whole CDF
  Rng r(13);
  const int n = 400000;
  std::vector<double> z(n);
  int beyond3 = 0, beyond_r = 0;
  for (auto& v : z) {
    v = r.normal();
    beyond3 += std::abs(v) > 3.0;
    beyond_r += std::abs(v) > 3.442619855899;
  }
  EXPECT_NEAR(beyond3 / double(n), 0.0026998, 0.0004);
  EXPECT_NEAR(beyond_r / double(n), 0.000576, 0.00015);
  std::sort(z.begin(), z.end());
  double ks = 0.0;  // Kolmogorov-Smirnov distance to Phi
  for (int i = 0; i < n; ++i) {
    const double phi = 0.5 * std::erfc(-z[i] / std::sqrt(2.0));
    ks = std::max(ks, std::max(std::abs(phi - double(i) / n), std::abs(phi - double(i + 1) / n)));
  }
  EXPECT_LT(ks, 1.95 / std::sqrt(double(n)));  // the 0.1% critical value
  // symmetric
  EXPECT_NEAR(z[n / 2], 0.0, 0.01);
}

TEST(Rng, CopiesReplayTheSameStream) {
  Rng a(5);
  a.normal();
  Rng b = a;
  EXPECT_TRUE(a == b);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(a.normal(), b.normal());
}

}  // namespace
}  // namespace swarm
