// The genetic algorithm of the report's table 2.1: elitism, roulette-wheel selection, one-point
// crossover, per-gene mutation to a fresh random value. Genes live in [0, 1].
#pragma once

#include <cstdint>
#include <vector>

#include "swarm/problem.h"
#include "swarm/rng.h"

namespace swarm {

using Genome = std::vector<double>;

struct GaParams {
  int population = 100;
  int elite = 20;               // copied unchanged into the next generation
  double mutation_rate = 0.05;  // per gene: replaced by a new uniform value
  double crossover_rate = 0.3;  // per child: one-point crossover of two roulette parents
};

constexpr int kMaxPopulation = 10000;

Problems validate(const GaParams& params);

// Uniform random genes.
std::vector<Genome> random_population(int size, int genome_length, Rng& rng);

// Indices sorted by fitness, best first; ties keep the lower index first (deterministic).
std::vector<int> rank_by_fitness(const std::vector<double>& fitness);

// Roulette-wheel (fitness-proportionate) choice of an index. Negative fitness counts as 0; when
// every weight is 0 the choice is uniform.
int roulette_pick(const std::vector<double>& fitness, double total, Rng& rng);

// One-point crossover: a[0, cut) + b[cut, n) with cut uniform in [1, n-1].
Genome crossover(const Genome& a, const Genome& b, Rng& rng);

// Replaces each gene with probability `rate` by a new uniform value; returns how many changed.
int mutate(Genome& g, double rate, Rng& rng);

// The next generation: the elite (best first), then children of roulette parents, each crossed
// over with probability crossover_rate and then mutated. `rng` is the generation's own stream.
std::vector<Genome> next_generation(const std::vector<Genome>& population,
                                    const std::vector<double>& fitness, const GaParams& params,
                                    Rng& rng);

}  // namespace swarm
