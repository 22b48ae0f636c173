// Tests for engine/src/optimizer.cc and pagmo_optimizer.cc: CMA-ES and xNES through our
// evaluation loop optimise, are deterministic, and resume bit for bit from their state.
#include "swarm/optimizer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "swarm/rng.h"

namespace swarm {
namespace {

double sphere(const Genome& g) {  // maximum 0 at genes 0.3
  double s = 0.0;
  for (double x : g) s += (x - 0.3) * (x - 0.3);
  return -s;
}

std::vector<double> scores(const std::vector<Genome>& pop) {
  std::vector<double> f;
  for (const Genome& g : pop) f.push_back(sphere(g));
  return f;
}

std::vector<Genome> start(int n, int len) {
  Rng rng(5);
  return random_population(n, len, rng);
}

class PagmoOptimizers : public ::testing::TestWithParam<Algorithm> {};

TEST_P(PagmoOptimizers, OptimiseThroughOurEvaluationLoop) {
  OptimizerParams p;
  p.algorithm = GetParam();
  GaParams ga;
  ga.population = 16;
  auto opt = make_optimizer(p, ga, 7, 10);
  std::vector<Genome> pop = start(16, 10);
  const std::vector<double> f0 = scores(pop);
  const double first = *std::max_element(f0.begin(), f0.end());
  double best = first;
  for (int g = 0; g < 150; ++g) {
    const std::vector<double> f = scores(pop);
    for (double v : f) best = std::max(best, v);
    pop = opt->next(pop, f, g);
    ASSERT_EQ(pop.size(), 16u);
    for (const Genome& x : pop)
      for (double v : x) ASSERT_TRUE(v >= 0.0 && v <= 1.0);  // bounds enforced
  }
  EXPECT_LT(first, -0.1);
  EXPECT_GT(best, -1e-3) << algorithm_name(GetParam());  // from below -0.1
}

TEST_P(PagmoOptimizers, SameSeedSameGenerationsAndResumeIsBitExact) {
  OptimizerParams p;
  p.algorithm = GetParam();
  GaParams ga;
  ga.population = 8;
  auto a = make_optimizer(p, ga, 3, 6);
  auto b = make_optimizer(p, ga, 3, 6);
  std::vector<Genome> pa = start(8, 6), pb = pa;
  for (int g = 0; g < 10; ++g) {
    pa = a->next(pa, scores(pa), g);
    pb = b->next(pb, scores(pb), g);
    ASSERT_EQ(pa, pb);
  }
  // a checkpoint: the state and the genomes still to evaluate; a fresh optimiser takes it on
  const std::string state = a->state();
  EXPECT_FALSE(state.empty());
  auto c = make_optimizer(p, ga, 3, 6);
  c->restore(state);
  std::vector<Genome> pc = pa;
  for (int g = 10; g < 20; ++g) {
    pa = a->next(pa, scores(pa), g);
    pc = c->next(pc, scores(pc), g);
    ASSERT_EQ(pa, pc) << "generation " << g;
  }
  // another seed, other genomes
  auto d = make_optimizer(p, ga, 4, 6);
  std::vector<Genome> pd = start(8, 6);
  pd = d->next(pd, scores(pd), 0);
  auto e = make_optimizer(p, ga, 3, 6);
  std::vector<Genome> pe = start(8, 6);
  pe = e->next(pe, scores(pe), 0);
  EXPECT_NE(pd, pe);
}

TEST_P(PagmoOptimizers, RefusesAGenerationItDidNotSample) {
  OptimizerParams p;
  p.algorithm = GetParam();
  GaParams ga;
  ga.population = 8;
  auto opt = make_optimizer(p, ga, 3, 6);
  std::vector<Genome> pop = start(8, 6);
  pop = opt->next(pop, scores(pop), 0);
  pop[3][2] = 0.5;  // not what the algorithm asked for
  EXPECT_THROW(opt->next(pop, scores(pop), 1), std::logic_error);
}

INSTANTIATE_TEST_SUITE_P(CmaesAndXnes, PagmoOptimizers,
                         ::testing::Values(Algorithm::kCmaes, Algorithm::kXnes),
                         [](const auto& info) { return std::string(algorithm_name(info.param)); });

TEST(Optimizer, GaIsTheReportsGaWithNoState) {
  GaParams ga;
  ga.population = 10;
  ga.elite = 2;
  auto opt = make_optimizer(OptimizerParams{}, ga, 9, 5);
  const std::vector<Genome> pop = start(10, 5);
  const std::vector<double> f = scores(pop);
  Rng rng(derive_seed(9, {stream_id(Stream::kGa), 4}));
  EXPECT_EQ(opt->next(pop, f, 4), next_generation(pop, f, ga, rng));
  EXPECT_TRUE(opt->state().empty());
}

TEST(Optimizer, ValidationNamesTheField) {
  OptimizerParams p;
  p.algorithm = Algorithm::kCmaes;
  p.sigma0 = 0.0;
  GaParams ga;
  ga.population = 4;
  const Problems pr = validate(p, ga);
  ASSERT_EQ(pr.size(), 2u);
  EXPECT_EQ(pr[0].path, "sigma0");
  EXPECT_EQ(pr[1].path, "population");
  Algorithm a;
  EXPECT_TRUE(parse_algorithm("xnes", a));
  EXPECT_EQ(a, Algorithm::kXnes);
  EXPECT_FALSE(parse_algorithm("nsga3", a));
}

}  // namespace
}  // namespace swarm
