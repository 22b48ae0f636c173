// The optimisers: the genetic algorithm's operators, the optimizer interface and Pareto
// dominance.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "swarm/base.h"
#include "swarm/rng.h"

namespace swarm {

// ---------------------------------------------------------------------------------------------
// The genetic algorithm of the report's table 2.1: elitism, roulette-wheel selection, one-point
// crossover, per-gene mutation to a fresh random value. Genes live in [0, 1].

using Genome = std::vector<double>;

struct GaParams {
  int population = 100;
  int elite = 20;               // copied unchanged into the next generation
  double mutation_rate = 0.05;  // per gene: replaced by a new uniform value
  double crossover_rate = 0.3;  // per child: one-point crossover of two roulette parents

  // what validate() accepts (the job file's schema and docs state the same ranges; elite's
  // upper end is the population's, a rule between fields)
  static constexpr Range kMutationRateRange = closed(0, 1);
  static constexpr Range kCrossoverRateRange = closed(0, 1);
};

constexpr int kMaxPopulation = 10000;
constexpr Range kPopulationRange = closed(2, kMaxPopulation);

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

// ---------------------------------------------------------------------------------------------
// The optimisers that breed genomes from evaluated ones: the report's GA (table 2.1), and CMA-ES,
// xNES and NSGA-II from pagmo 2. Evaluation stays ours: an optimiser proposes a generation's
// genomes, the Evaluator scores them (threads, identities, seeds as ever), and the optimiser is
// told their objectives: the job's fitness, or for NSGA-II (coverage, connected fraction).
//
// pagmo's algorithms (2.18) evaluate inside evolve(), one individual after another. To keep
// our evaluator, each generation is sampled twice from the same state: a copy of the algorithm
// evolves once against a problem that only records the candidates it is asked about (they are
// the generation's genomes); after our evaluation, the algorithm itself evolves against a
// problem that answers with the fitness we computed, candidate by candidate (each checked to be
// the one recorded). Sampling costs microseconds; a generation's simulations, seconds.

class Archive;

enum class Algorithm { kGa, kCmaes, kXnes, kNsga2, kMapElites };
const char* algorithm_name(Algorithm a);
bool parse_algorithm(const std::string& name, Algorithm& a);
// 2 for NSGA-II, which optimises (coverage, connected fraction); 1 for the others (the fitness)
int objective_count(Algorithm a);

// A genome's objectives, all to maximise.
using Objectives = std::vector<double>;

struct OptimizerParams {
  Algorithm algorithm = Algorithm::kGa;
  double sigma0 = 0.15;  // CMA-ES / xNES: initial step size, in gene units (genes span [0, 1])
  static constexpr Range kSigma0Range = left_open(0, 1);
  // NSGA-II uses pagmo's defaults (crossover 0.95, eta_c 10, eta_m 50) with a mutation
  // probability of 1 / genome length per gene
};

Problems validate(const OptimizerParams& p, const GaParams& ga);

class Optimizer {
 public:
  virtual ~Optimizer() = default;
  // The genomes of generation `generation` + 1, from generation `generation` evaluated
  // (`objectives[i]` of genome i, objective_count() of them: higher is better).
  virtual std::vector<Genome> next(const std::vector<Genome>& evaluated,
                                   const std::vector<Objectives>& objectives, int generation) = 0;
  // Everything it remembers besides the genomes, as bytes (empty for the GA, whose next
  // generation depends only on the evaluated one and identities); restore() takes it back.
  virtual std::string state() const = 0;
  virtual void restore(const std::string& state) = 0;
  // MAP-Elites: its archive after the last next(), and the cells next() changed (filled, took,
  // emptied), in order; null and empty for the others
  virtual const Archive* archive() const { return nullptr; }
  virtual std::vector<int> changed_cells() const { return {}; }
};

// `seed` is the job seed (the GA derives each generation's stream from it; the pagmo
// algorithms seed their own generator from it once). `genome_length` genes in [0, 1].
std::unique_ptr<Optimizer> make_optimizer(const OptimizerParams& p, const GaParams& ga,
                                          uint64_t seed, int genome_length);

// ---------------------------------------------------------------------------------------------
// Pareto dominance among objective vectors, all maximised (NSGA-II's fronts).

// a is at least as good as b in every objective and better in one.
bool dominates(const Objectives& a, const Objectives& b);

// The points no other point dominates (equal points are all kept), as ascending indices.
std::vector<int> non_dominated(const std::vector<Objectives>& points);

}  // namespace swarm
