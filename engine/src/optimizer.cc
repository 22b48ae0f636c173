#include "swarm/optimizer.h"

#include <cmath>
#include <string>

#include "swarm/evaluation.h"  // ga_seed()
#include "swarm/rng.h"

namespace swarm {

std::unique_ptr<Optimizer> make_pagmo_optimizer(const OptimizerParams& p, const GaParams& ga,
                                                uint64_t seed, int genome_length);

const char* algorithm_name(Algorithm a) {
  switch (a) {
    case Algorithm::kGa:
      return "ga";
    case Algorithm::kCmaes:
      return "cmaes";
    case Algorithm::kXnes:
      return "xnes";
  }
  return "?";
}

bool parse_algorithm(const std::string& name, Algorithm& a) {
  for (Algorithm k : {Algorithm::kGa, Algorithm::kCmaes, Algorithm::kXnes})
    if (name == algorithm_name(k)) {
      a = k;
      return true;
    }
  return false;
}

Problems validate(const OptimizerParams& p, const GaParams& ga) {
  Problems out;
  if (p.algorithm != Algorithm::kGa) {
    if (!std::isfinite(p.sigma0) || !(p.sigma0 > 0.0) || p.sigma0 > 1.0)
      out.push_back({"sigma0", "must be in (0, 1] (genes span [0, 1])"});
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
  std::vector<Genome> next(const std::vector<Genome>& evaluated, const std::vector<double>& fitness,
                           int generation) override {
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
