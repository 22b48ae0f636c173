// Tests for engine/evo/src/optimizer.cc, pagmo_optimizer.cc and pareto.cc: CMA-ES, xNES and NSGA-II
// through our evaluation loop optimise, are deterministic, and resume bit for bit from their
// state; NSGA-II's fronts are non-dominated and approach the true one.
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

// Two objectives at odds: gene 0 itself, and 1 - gene0^2 less the others' distance to 0.3. The
// true front: the other genes at 0.3, points (a, 1 - a^2) for a in [0, 1].
Objectives two_objectives(const Genome& g) {
  return {g[0], 1.0 - g[0] * g[0] + sphere(Genome(g.begin() + 1, g.end()))};
}

std::vector<Objectives> scores(const std::vector<Genome>& pop, Algorithm a = Algorithm::kCmaes) {
  std::vector<Objectives> f;
  for (const Genome& g : pop)
    f.push_back(objective_count(a) == 2 ? two_objectives(g) : Objectives{sphere(g)});
  return f;
}

std::vector<Genome> start(int n, int len) {
  Rng rng(5);
  return random_population(n, len, rng);
}

class PagmoOptimizers : public ::testing::TestWithParam<Algorithm> {};
// (NSGA-II has its own optimisation test below)
class SingleObjective : public ::testing::TestWithParam<Algorithm> {};

TEST_P(SingleObjective, OptimiseThroughOurEvaluationLoop) {
  OptimizerParams p;
  p.algorithm = GetParam();
  GaParams ga;
  ga.population = 16;
  auto opt = make_optimizer(p, ga, 7, 10);
  std::vector<Genome> pop = start(16, 10);
  double first = -1e9;
  for (const Objectives& o : scores(pop)) first = std::max(first, o[0]);
  double best = first;
  for (int g = 0; g < 150; ++g) {
    const std::vector<Objectives> f = scores(pop);
    for (const Objectives& o : f) best = std::max(best, o[0]);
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
    pa = a->next(pa, scores(pa, p.algorithm), g);
    pb = b->next(pb, scores(pb, p.algorithm), g);
    ASSERT_EQ(pa, pb);
  }
  // a checkpoint: the state and the genomes still to evaluate; a fresh optimiser takes it on
  const std::string state = a->state();
  EXPECT_FALSE(state.empty());
  auto c = make_optimizer(p, ga, 3, 6);
  c->restore(state);
  std::vector<Genome> pc = pa;
  for (int g = 10; g < 20; ++g) {
    pa = a->next(pa, scores(pa, p.algorithm), g);
    pc = c->next(pc, scores(pc, p.algorithm), g);
    ASSERT_EQ(pa, pc) << "generation " << g;
  }
  // another seed, other genomes
  auto d = make_optimizer(p, ga, 4, 6);
  std::vector<Genome> pd = start(8, 6);
  pd = d->next(pd, scores(pd, p.algorithm), 0);
  auto e = make_optimizer(p, ga, 3, 6);
  std::vector<Genome> pe = start(8, 6);
  pe = e->next(pe, scores(pe, p.algorithm), 0);
  EXPECT_NE(pd, pe);
}

TEST_P(PagmoOptimizers, RefusesAGenerationItDidNotSample) {
  OptimizerParams p;
  p.algorithm = GetParam();
  GaParams ga;
  ga.population = 8;
  auto opt = make_optimizer(p, ga, 3, 6);
  std::vector<Genome> pop = start(8, 6);
  pop = opt->next(pop, scores(pop, p.algorithm), 0);
  pop[3][2] = 0.5;  // not what the algorithm asked for
  EXPECT_THROW(opt->next(pop, scores(pop, p.algorithm), 1), std::logic_error);
}

INSTANTIATE_TEST_SUITE_P(Pagmo, PagmoOptimizers,
                         ::testing::Values(Algorithm::kCmaes, Algorithm::kXnes, Algorithm::kNsga2),
                         [](const auto& info) { return std::string(algorithm_name(info.param)); });
INSTANTIATE_TEST_SUITE_P(Pagmo, SingleObjective,
                         ::testing::Values(Algorithm::kCmaes, Algorithm::kXnes),
                         [](const auto& info) { return std::string(algorithm_name(info.param)); });

TEST(Pareto, DominanceAndTheNonDominatedSet) {
  EXPECT_TRUE(dominates({1, 2}, {1, 1}));
  EXPECT_TRUE(dominates({2, 2}, {1, 1}));
  EXPECT_FALSE(dominates({1, 1}, {1, 1}));  // equal: neither
  EXPECT_FALSE(dominates({2, 0}, {1, 1}));  // a trade-off: neither
  EXPECT_FALSE(dominates({1, 1}, {2, 0}));
  // (0.5, 0.5) and the duplicate (0.9, 0.1)s are on the front; (0.4, 0.4) and (0.1, 0.1) not
  const std::vector<Objectives> pts = {{0.4, 0.4}, {0.5, 0.5}, {0.9, 0.1},
                                       {0.1, 0.1}, {0.9, 0.1}, {0.2, 0.95}};
  EXPECT_EQ(non_dominated(pts), (std::vector<int>{1, 2, 4, 5}));
  EXPECT_TRUE(non_dominated({}).empty());
}

TEST(Nsga2, ApproachesTheTrueFrontWithNonDominatedFronts) {
  OptimizerParams p;
  p.algorithm = Algorithm::kNsga2;
  GaParams ga;
  ga.population = 40;
  auto opt = make_optimizer(p, ga, 11, 6);
  std::vector<Genome> pop = start(40, 6);
  auto gap = [](const Objectives& o) { return 1.0 - o[0] * o[0] - o[1]; };  // >= 0, 0 on it
  double first_gap = 0.0;
  std::vector<Objectives> f;
  for (int g = 0; g < 200; ++g) {
    f = scores(pop, p.algorithm);
    const std::vector<int> front = non_dominated(f);
    ASSERT_FALSE(front.empty());
    for (int i : front)
      for (const Objectives& o : f) ASSERT_FALSE(dominates(o, f[i]));
    if (g == 0)
      for (int i : front) first_gap = std::max(first_gap, gap(f[i]));
    pop = opt->next(pop, f, g);
    ASSERT_EQ(pop.size(), 40u);
  }
  double worst_gap = 0.0, lo = 1.0, hi = 0.0;
  for (int i : non_dominated(f)) {
    worst_gap = std::max(worst_gap, gap(f[i]));
    lo = std::min(lo, f[i][0]);
    hi = std::max(hi, f[i][0]);
  }
  EXPECT_GT(first_gap, 0.1);
  EXPECT_LT(worst_gap, 0.02);  // on the true front...
  EXPECT_GT(hi - lo, 0.6);     // ...and spread along it, not one point
}

TEST(Optimizer, GaIsTheReportsGaWithNoState) {
  GaParams ga;
  ga.population = 10;
  ga.elite = 2;
  auto opt = make_optimizer(OptimizerParams{}, ga, 9, 5);
  const std::vector<Genome> pop = start(10, 5);
  std::vector<double> f;
  for (const Genome& g : pop) f.push_back(sphere(g));
  Rng rng(derive_seed(9, {stream_id(Stream::kGa), 4}));
  EXPECT_EQ(opt->next(pop, scores(pop), 4), next_generation(pop, f, ga, rng));
  EXPECT_TRUE(opt->state().empty());
}

// An evolution that goes on from a genome (evolution.initial_genome puts it at index 0 of
// generation 0): CMA-ES and xNES centre their first distribution on generation 0's best.
TEST_P(SingleObjective, SamplerStartsAtGenerationZerosBest) {
  OptimizerParams p;
  p.algorithm = GetParam();
  p.sigma0 = 0.02;
  GaParams ga;
  ga.population = 16;
  auto opt = make_optimizer(p, ga, 7, 10);
  std::vector<Genome> pop = start(16, 10);
  pop[0] = Genome(10, 0.31);  // the best by far (sphere's optimum is at 0.3)
  const std::vector<Genome> next = opt->next(pop, scores(pop), 0);
  for (const Genome& x : next)
    for (double v : x) EXPECT_NEAR(v, 0.31, 0.15);  // 7 sigma: sampled around it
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
  EXPECT_TRUE(parse_algorithm("nsga2", a));
  EXPECT_EQ(a, Algorithm::kNsga2);
  EXPECT_FALSE(parse_algorithm("nsga3", a));
  // NSGA-II breeds in fours
  p.algorithm = Algorithm::kNsga2;
  for (int n : {4, 10, 30}) {
    ga.population = n;
    const Problems q = validate(p, ga);
    ASSERT_EQ(q.size(), 1u) << n;  // (sigma0 is not NSGA-II's)
    EXPECT_EQ(q[0].path, "population");
  }
  ga.population = 8;
  EXPECT_TRUE(validate(p, ga).empty());
}

}  // namespace
}  // namespace swarm
