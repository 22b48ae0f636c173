// Paired statistics for benchmarks: mean and standard deviation, the Wilcoxon signed-rank test
// and the sign test, both exact and two-sided.
#pragma once

#include <vector>

namespace swarm {

struct MeanStd {
  double mean = 0.0;
  double std = 0.0;  // sample standard deviation (n - 1); 0 for n < 2
  int n = 0;
};

MeanStd mean_std(const std::vector<double>& values);

struct SignedRankResult {
  int n = 0;             // non-zero differences (zeros are dropped, Wilcoxon's convention)
  int positive = 0;      // of them, > 0
  double w_plus = 0.0;   // sum of the ranks of the positive differences (ties: mean ranks)
  double w_minus = 0.0;  // the same for the negative ones
  double p_two_sided = 1.0;
};

// The Wilcoxon signed-rank test of differences d (H0: symmetric about 0). The p-value is exact,
// from the permutation distribution of W+ given the ranks (ties and all, by dynamic programming
// over doubled ranks), for any n: 2 x the smaller tail, at most 1. Differences within 1e-12 of
// 0 count as zero.
SignedRankResult wilcoxon_signed_rank(const std::vector<double>& d);

// The exact two-sided sign test: p of at most min(positive, negative) successes of
// positive + negative fair coin flips, doubled, at most 1.
double sign_test_p(int positive, int negative);

}  // namespace swarm
