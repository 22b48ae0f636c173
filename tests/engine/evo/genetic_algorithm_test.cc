// Tests for engine/evo/src/genetic_algorithm.cc: the GA operators.
#include "swarm/optimizer.h"

#include <gtest/gtest.h>

#include <cmath>

namespace swarm {
namespace {

TEST(GeneticAlgorithm, ElitismKeepsTheBestUnchangedAndFirst) {
  Rng rng(1);
  auto pop = random_population(30, 43, rng);
  std::vector<double> f(30);
  for (int i = 0; i < 30; ++i) f[i] = (i * 7) % 30;  // a permutation of 0..29
  GaParams p;
  p.population = 30;
  p.elite = 5;
  p.mutation_rate = 1.0;  // every non-elite gene changes: elites must still be exact
  const auto ranked = rank_by_fitness(f);
  auto next = next_generation(pop, f, p, rng);
  ASSERT_EQ(next.size(), 30u);
  for (int e = 0; e < 5; ++e) EXPECT_EQ(next[e], pop[ranked[e]]) << e;
  EXPECT_EQ(f[ranked[0]], 29);
}

TEST(GeneticAlgorithm, RankBreaksTiesByIndex) {
  EXPECT_EQ(rank_by_fitness({1, 3, 3, 2}), (std::vector<int>{1, 2, 3, 0}));
}

TEST(GeneticAlgorithm, MutationRateIsStatisticallyRight) {
  Rng rng(2);
  int changed = 0;
  const int genes = 200000;
  Genome g(genes, 0.5);
  changed = mutate(g, 0.05, rng);
  // binomial(200000, 0.05): mean 10000, sd 97.5
  EXPECT_NEAR(changed, 10000, 5 * 97.5);
  int differ = 0;
  for (double x : g) {
    EXPECT_GE(x, 0.0);
    EXPECT_LT(x, 1.0);
    differ += x != 0.5;
  }
  EXPECT_EQ(differ, changed);
}

TEST(GeneticAlgorithm, RouletteIsProportionalToFitness) {
  Rng rng(3);
  const std::vector<double> f = {1.0, 2.0, 0.0, 5.0, 2.0};
  std::vector<int> counts(5, 0);
  const int n = 100000;
  for (int k = 0; k < n; ++k) ++counts[roulette_pick(f, 10.0, rng)];
  EXPECT_EQ(counts[2], 0);  // zero fitness is never picked
  for (int i : {0, 1, 3, 4}) {
    const double p = f[i] / 10.0;
    EXPECT_NEAR(counts[i] / double(n), p, 5 * std::sqrt(p * (1 - p) / n)) << i;
  }
}

TEST(GeneticAlgorithm, RouletteWithNoPositiveFitnessIsUniform) {
  Rng rng(4);
  std::vector<int> counts(4, 0);
  for (int k = 0; k < 40000; ++k) ++counts[roulette_pick({0, 0, -1, 0}, 0.0, rng)];
  for (int c : counts) EXPECT_NEAR(c, 10000, 500);
}

TEST(GeneticAlgorithm, CrossoverOfIdenticalParentsIsTheIdentity) {
  Rng rng(5);
  const Genome a = random_population(1, 43, rng)[0];
  for (int k = 0; k < 100; ++k) EXPECT_EQ(crossover(a, a, rng), a);
}

TEST(GeneticAlgorithm, CrossoverTakesAPrefixAndASuffix) {
  Rng rng(6);
  const Genome a(10, 0.0), b(10, 1.0);
  for (int k = 0; k < 100; ++k) {
    const Genome c = crossover(a, b, rng);
    ASSERT_EQ(c.size(), 10u);
    size_t cut = 0;
    while (cut < 10 && c[cut] == 0.0) ++cut;
    EXPECT_GE(cut, 1u);
    EXPECT_LE(cut, 9u);
    for (size_t i = cut; i < 10; ++i) EXPECT_EQ(c[i], 1.0);
  }
}

TEST(GeneticAlgorithm, NextGenerationIsDeterministicPerSeed) {
  Rng r0(7);
  const auto pop = random_population(20, 43, r0);
  std::vector<double> f(20);
  for (int i = 0; i < 20; ++i) f[i] = 0.05 * i;
  GaParams p;
  p.population = 20;
  p.elite = 4;
  Rng a(99), b(99);
  EXPECT_EQ(next_generation(pop, f, p, a), next_generation(pop, f, p, b));
}

TEST(GeneticAlgorithm, ValidationNamesEveryField) {
  GaParams p;
  p.population = 1;
  p.elite = 5;
  p.mutation_rate = 2;
  p.crossover_rate = -1;
  // the elite is checked against a valid population only: a bad one is one problem
  EXPECT_EQ(validate(p).size(), 3u);
  EXPECT_EQ(validate(p)[0].path, "population");
  p.population = 4;
  ASSERT_EQ(validate(p).size(), 3u);
  EXPECT_EQ(validate(p)[0].path, "elite");
  EXPECT_EQ(validate(p)[0].message, "must be in [0, population - 1] = [0, 3], got 5");
  p.elite = -1;
  p.population = -3;
  EXPECT_EQ(validate(p)[1].path, "elite");  // a negative elite is wrong for any population
}

}  // namespace
}  // namespace swarm
