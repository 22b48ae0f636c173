#include "swarm/optimizer.h"

#include <cmath>
#include <string>

#include "swarm/base.h"
#include "swarm/evaluation.h"  // ga_seed()
#include "swarm/rng.h"

namespace swarm {

std::unique_ptr<Optimizer> make_pagmo_optimizer(const OptimizerParams& p, const GaParams& ga,
                                                uint64_t seed, int genome_length);

namespace {
constexpr EnumName<Algorithm> kAlgorithmNames[] = {{Algorithm::kGa, "ga"},
                                                   {Algorithm::kCmaes, "cmaes"},
                                                   {Algorithm::kXnes, "xnes"},
                                                   {Algorithm::kNsga2, "nsga2"},
                                                   {Algorithm::kMapElites, "map_elites"}};
}  // namespace

const char* algorithm_name(Algorithm a) {
  return name_of(kAlgorithmNames, a);
}

bool parse_algorithm(const std::string& name, Algorithm& a) {
  return value_of(kAlgorithmNames, name, a);
}

int objective_count(Algorithm a) {
  return a == Algorithm::kNsga2 ? 2 : 1;
}

Problems validate(const OptimizerParams& p, const GaParams& ga) {
  Problems out;
  if (p.algorithm == Algorithm::kNsga2) {
    // pagmo's NSGA-II breeds in fours (two tournaments, two children)
    if (ga.population < 8 || ga.population % 4 != 0)
      out.push_back({"population", "nsga2 needs a population that is a multiple of 4, at least 8"});
  } else if (p.algorithm == Algorithm::kMapElites) {
    if (ga.population < 2)
      out.push_back({"population", "map_elites needs a batch (population) of at least 2"});
  } else if (p.algorithm != Algorithm::kGa) {
    check_in(out, "sigma0", p.sigma0, OptimizerParams::kSigma0Range, "(genes span [0, 1])");
    if (ga.population < 5)
      out.push_back({"population", std::string(algorithm_name(p.algorithm)) +
                                       " needs a population of at least 5"});
  }
  return out;
}

namespace {

class GaOptimizer final : public Optimizer {
 public:
  GaOptimizer(const GaParams& ga, uint64_t seed) : ga_(ga), seed_(seed) {}
  std::vector<Genome> next(const std::vector<Genome>& evaluated,
                           const std::vector<Objectives>& objectives, int generation) override {
    std::vector<double> fitness;
    for (const Objectives& o : objectives) fitness.push_back(o.at(0));
    Rng rng(ga_seed(seed_, generation));
    return next_generation(evaluated, fitness, ga_, rng);
  }
  std::string state() const override { return {}; }
  void restore(const std::string&) override {}

 private:
  GaParams ga_;
  uint64_t seed_;
};

}  // namespace

std::unique_ptr<Optimizer> make_optimizer(const OptimizerParams& p, const GaParams& ga,
                                          uint64_t seed, int genome_length) {
  if (p.algorithm == Algorithm::kGa) return std::make_unique<GaOptimizer>(ga, seed);
  return make_pagmo_optimizer(p, ga, seed, genome_length);
}

}  // namespace swarm
