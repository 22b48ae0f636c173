// Tests for engine/evo/src/statistics.cc against textbook examples.
#include "swarm/benchmark.h"

#include <gtest/gtest.h>

#include <cmath>

namespace swarm {
namespace {

TEST(Statistics, MeanAndSampleStd) {
  const MeanStd m = mean_std({2, 4, 4, 4, 5, 5, 7, 9});
  EXPECT_DOUBLE_EQ(m.mean, 5.0);
  EXPECT_NEAR(m.std, std::sqrt(32.0 / 7.0), 1e-15);
  EXPECT_EQ(m.n, 8);
  EXPECT_EQ(mean_std({3}).std, 0.0);
}

TEST(Wilcoxon, DarwinsZeaMays) {
  // Darwin's cross- vs self-fertilised plants (Fisher, The Design of Experiments, 1935): the
  // 15 height differences in eighths of an inch. Exact two-sided p = 1352 / 32768 (W- = 24),
  // as R's wilcox.test(d, exact = TRUE) and SciPy's wilcoxon(d) give: 0.041259765625.
  const std::vector<double> d{6, 8, 14, 16, 23, 24, 28, 29, 41, -48, 49, 56, 60, -67, 75};
  const SignedRankResult r = wilcoxon_signed_rank(d);
  EXPECT_EQ(r.n, 15);
  EXPECT_EQ(r.positive, 13);
  EXPECT_DOUBLE_EQ(r.w_minus, 24.0);
  EXPECT_DOUBLE_EQ(r.w_plus, 96.0);
  EXPECT_DOUBLE_EQ(r.p_two_sided, 0.041259765625);
  // the sign of every difference flipped: the same p
  std::vector<double> neg;
  for (double x : d) neg.push_back(-x);
  EXPECT_DOUBLE_EQ(wilcoxon_signed_rank(neg).p_two_sided, r.p_two_sided);
}

TEST(Wilcoxon, SmallExactCasesAndTies) {
  // all 5 positive: p = 2 / 32
  EXPECT_DOUBLE_EQ(wilcoxon_signed_rank({1, 2, 3, 4, 5}).p_two_sided, 2.0 / 32.0);
  // zeros are dropped: the same test
  EXPECT_DOUBLE_EQ(wilcoxon_signed_rank({0, 1, 2, 0, 3, 4, 5}).p_two_sided, 2.0 / 32.0);
  // ties get mean ranks: |d| = 1, 1, 2 -> ranks 1.5, 1.5, 3; W+ = 4.5 with d = (1, -1, 2)
  const SignedRankResult t = wilcoxon_signed_rank({1, -1, 2});
  EXPECT_DOUBLE_EQ(t.w_plus, 4.5);
  EXPECT_DOUBLE_EQ(t.w_minus, 1.5);
  // sign patterns of (1.5, 1.5, 3): W+ in {0, 1.5, 1.5, 3, 3, 4.5, 4.5, 6}: P(W+ >= 4.5) = 3/8
  EXPECT_DOUBLE_EQ(t.p_two_sided, 0.75);
  // nothing to test
  EXPECT_EQ(wilcoxon_signed_rank({0, 0}).n, 0);
  EXPECT_EQ(wilcoxon_signed_rank({0, 0}).p_two_sided, 1.0);
  // symmetric differences: p = 1
  EXPECT_DOUBLE_EQ(wilcoxon_signed_rank({-1, 1}).p_two_sided, 1.0);
}

TEST(Wilcoxon, LargeSampleAgreesWithTheNormalApproximation) {
  // n = 70 (7 arenas x 10 seeds), differences +-i with every third negative: W- = 828
  std::vector<double> d;
  for (int i = 1; i <= 70; ++i) d.push_back(i % 3 == 0 ? -i : i);
  const SignedRankResult r = wilcoxon_signed_rank(d);
  const double n = 70, mean = n * (n + 1) / 4, sd = std::sqrt(n * (n + 1) * (2 * n + 1) / 24);
  const double z = (std::min(r.w_plus, r.w_minus) + 0.5 - mean) / sd;
  const double p_normal = std::erfc(-z / std::sqrt(2.0));  // 2 x Phi(z), z < 0
  EXPECT_NEAR(r.p_two_sided, p_normal, 0.002);
  EXPECT_LT(r.p_two_sided, 0.05);
}

TEST(SignTest, BinomialTails) {
  // 9 of 10 positive: 2 x (1 + 10) / 1024
  EXPECT_DOUBLE_EQ(sign_test_p(9, 1), 22.0 / 1024.0);
  EXPECT_NEAR(sign_test_p(1, 9), 22.0 / 1024.0, 1e-15);
  EXPECT_DOUBLE_EQ(sign_test_p(5, 5), 1.0);
  EXPECT_DOUBLE_EQ(sign_test_p(0, 0), 1.0);
  // 60 of 70: p about 2.2e-10
  EXPECT_LT(sign_test_p(60, 10), 1e-9);
}

}  // namespace
}  // namespace swarm
