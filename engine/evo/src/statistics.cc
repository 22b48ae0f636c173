#include "swarm/benchmark.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "swarm/base.h"

namespace swarm {

MeanStd mean_std(const std::vector<double>& v) {
  MeanStd m;
  m.n = static_cast<int>(v.size());
  if (v.empty()) return m;
  m.mean = std::accumulate(v.begin(), v.end(), 0.0) / m.n;
  if (m.n < 2) return m;
  double ss = 0.0;
  for (double x : v) ss += (x - m.mean) * (x - m.mean);
  m.std = std::sqrt(ss / (m.n - 1));
  return m;
}

SignedRankResult wilcoxon_signed_rank(const std::vector<double>& d) {
  constexpr double kZero = 1e-12;
  SignedRankResult r;
  std::vector<double> nz;
  for (double x : d)
    if (std::abs(x) > kZero) nz.push_back(x);
  r.n = static_cast<int>(nz.size());
  if (r.n == 0) return r;
  std::vector<int> order(r.n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return std::abs(nz[a]) < std::abs(nz[b]); });
  // doubled mean ranks: integers even with ties (a tie of ranks i..j has mean (i + j) / 2)
  std::vector<int> rank2(r.n);
  for (int i = 0; i < r.n;) {
    int j = i;
    while (j + 1 < r.n && std::abs(std::abs(nz[order[j + 1]]) - std::abs(nz[order[i]])) <= kZero)
      ++j;
    for (int k = i; k <= j; ++k) rank2[order[k]] = (i + 1) + (j + 1);
    i = j + 1;
  }
  int w2 = 0, total2 = 0;
  for (int k = 0; k < r.n; ++k) {
    total2 += rank2[k];
    if (nz[k] > 0) {
      w2 += rank2[k];
      ++r.positive;
    }
  }
  r.w_plus = 0.5 * w2;
  r.w_minus = 0.5 * (total2 - w2);
  // under H0 each rank is positive with probability 1/2: count the sign patterns per sum
  std::vector<double> ways(static_cast<size_t>(total2) + 1, 0.0);
  ways[0] = 1.0;
  int reach = 0;
  for (int k = 0; k < r.n; ++k) {
    for (int s = reach; s >= 0; --s)
      if (ways[s] != 0.0) ways[s + rank2[k]] += ways[s];
    reach += rank2[k];
  }
  const double all = std::ldexp(1.0, r.n);
  double lower = 0.0, upper = 0.0;  // P(W+ <= w), P(W+ >= w)
  for (int s = 0; s <= total2; ++s) {
    if (s <= w2) lower += ways[s];
    if (s >= w2) upper += ways[s];
  }
  r.p_two_sided = std::min(1.0, 2.0 * std::min(lower, upper) / all);
  return r;
}

double sign_test_p(int positive, int negative) {
  SWARM_ASSERT(positive >= 0 && negative >= 0, "sign test counts must be >= 0");
  const int n = positive + negative;
  if (n == 0) return 1.0;
  const int k = std::min(positive, negative);
  // P(X <= k) for X ~ Binomial(n, 1/2): terms C(n, i) / 2^n by their ratio (exact in binary for
  // small n); in logs beyond n = 1000, where 2^-n would underflow
  double tail = 0.0;
  if (n <= 1000) {
    double term = std::ldexp(1.0, -n);
    for (int i = 0; i <= k; ++i) {
      tail += term;
      term = term * (n - i) / (i + 1);
    }
  } else {
    for (int i = 0; i <= k; ++i)
      tail += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) -
                       n * std::log(2.0));
  }
  return std::min(1.0, 2.0 * tail);
}

}  // namespace swarm
