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
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "swarm/genetic_algorithm.h"
#include "swarm/problem.h"

namespace swarm {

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

}  // namespace swarm
