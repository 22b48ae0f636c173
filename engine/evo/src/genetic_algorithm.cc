#include "swarm/optimizer.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "swarm/base.h"

namespace swarm {

Problems validate(const GaParams& p) {
  Problems out;
  const bool population_ok = kPopulationRange.contains(p.population);
  if (!population_ok)
    out.push_back(
        {"population", range_problem(kPopulationRange) + ", got " + std::to_string(p.population)});
  // (checked against a valid population only: a bad one is one problem, not two)
  if (p.elite < 0 || (population_ok && p.elite >= p.population))
    out.push_back({"elite", "must be in [0, population - 1] = [0, " +
                                std::to_string(std::max(0, p.population - 1)) + "], got " +
                                std::to_string(p.elite)});
  check_in(out, "mutation_rate", p.mutation_rate, GaParams::kMutationRateRange);
  check_in(out, "crossover_rate", p.crossover_rate, GaParams::kCrossoverRateRange);
  return out;
}

std::vector<Genome> random_population(int size, int genome_length, Rng& rng) {
  SWARM_ASSERT(size >= 0 && genome_length >= 0, "a population needs sizes >= 0");
  std::vector<Genome> pop(size, Genome(genome_length));
  for (Genome& g : pop)
    for (double& x : g) x = rng.uniform01();
  return pop;
}

std::vector<int> rank_by_fitness(const std::vector<double>& fitness) {
  std::vector<int> idx(fitness.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return fitness[a] > fitness[b]; });
  return idx;
}

int roulette_pick(const std::vector<double>& fitness, double total, Rng& rng) {
  SWARM_ASSERT(!fitness.empty(), "roulette_pick of no genome");
  const int n = static_cast<int>(fitness.size());
  if (!(total > 0.0)) return static_cast<int>(rng.below(n));
  const double target = rng.uniform01() * total;
  double acc = 0.0;
  int last_positive = 0;
  for (int i = 0; i < n; ++i) {
    const double w = fitness[i] > 0.0 ? fitness[i] : 0.0;
    if (w <= 0.0) continue;
    acc += w;
    last_positive = i;
    if (target < acc) return i;
  }
  return last_positive;  // rounding at the top end
}

Genome crossover(const Genome& a, const Genome& b, Rng& rng) {
  SWARM_ASSERT(a.size() == b.size(), "crossover of genomes of different lengths");
  const size_t n = a.size();
  if (n < 2) return a;
  const size_t cut = 1 + static_cast<size_t>(rng.below(n - 1));
  Genome c(a.begin(), a.begin() + cut);
  c.insert(c.end(), b.begin() + cut, b.end());
  return c;
}

int mutate(Genome& g, double rate, Rng& rng) {
  int changed = 0;
  for (double& x : g)
    if (rng.bernoulli(rate)) {
      x = rng.uniform01();
      ++changed;
    }
  return changed;
}

std::vector<Genome> next_generation(const std::vector<Genome>& pop,
                                    const std::vector<double>& fitness, const GaParams& p,
                                    Rng& rng) {
  SWARM_ASSERT(pop.size() == fitness.size(), "one fitness per genome");
  std::vector<Genome> next;
  next.reserve(pop.size());
  const std::vector<int> ranked = rank_by_fitness(fitness);
  for (int e = 0; e < p.elite && e < static_cast<int>(pop.size()); ++e)
    next.push_back(pop[ranked[e]]);
  double total = 0.0;
  for (double f : fitness) total += f > 0.0 ? f : 0.0;
  while (next.size() < pop.size()) {
    const Genome& a = pop[roulette_pick(fitness, total, rng)];
    Genome child;
    if (rng.bernoulli(p.crossover_rate)) {
      const Genome& b = pop[roulette_pick(fitness, total, rng)];
      child = crossover(a, b, rng);
    } else {
      child = a;
    }
    mutate(child, p.mutation_rate, rng);
    next.push_back(std::move(child));
  }
  return next;
}

}  // namespace swarm
