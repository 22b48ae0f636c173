// Tests for engine/evo/src/validation.cc: which generations are validated, the candidates, and
// a champion chosen on the validation suite rather than on training fitness.
#include "swarm/benchmark.h"

#include <gtest/gtest.h>

#include <memory>

#include "swarm/evolution.h"

namespace swarm {
namespace {

Experiment validated_job(int every, int top, Algorithm algorithm = Algorithm::kGa) {
  Experiment e;
  e.sim.robots = 4;
  e.sim.rab.enabled = true;
  e.sim.rab.range_m = 0.6;
  e.generations = 7;
  e.ga.population = 6;
  e.ga.elite = 2;
  e.trials = 1;
  e.steps = 100;
  e.optimizer.algorithm = algorithm;
  auto v = std::make_shared<ValidationSpec>();
  v->suites.resize(1);
  BenchmarkSuite& suite = v->suites[0];
  suite.name = "test_suite";
  RoomsParams rooms;
  rooms.seed = 515;
  rooms.count = 2;
  suite.arenas.generated = {rooms};
  suite.seeds = {1, 2, 3};
  suite.robots = 4;
  suite.steps = 300;
  suite.rab_range_m = 0.6;
  v->every = every;
  v->top = top;
  v->seeds = 2;
  e.validation = v;
  return e;
}

// Genes of the default 8-3-4 network that stand still (every weight 0: both wheels (0.5 - 0.5)),
// and that drive straight ahead at nearly full speed (the output biases at +-5).
Genome standing(const Experiment& e) {
  return Genome(weight_count(e.network), 0.5);
}
Genome driving(const Experiment& e) {
  Genome g = standing(e);
  const int outputs_at = (kNumIr + 1) * e.network.hidden;
  for (int k = 0; k < 4; ++k)
    g[outputs_at + k * (e.network.hidden + 1) + e.network.hidden] = k % 2 ? 0.0 : 1.0;
  return g;
}

TEST(ChampionValidation, EveryKthGenerationAndTheLastAreValidated) {
  const Experiment e = validated_job(3, 2);
  std::vector<int> at;
  for (int g = 0; g < e.generations; ++g)
    if (validates_at(e, g)) at.push_back(g);
  EXPECT_EQ(at, (std::vector<int>{2, 5, 6}));
  Experiment none = e;
  none.validation = nullptr;
  EXPECT_FALSE(validates_at(none, 2));
}

TEST(ChampionValidation, CandidatesAreTheTopByFitnessThenTheCentroidForSamplers) {
  const Experiment ga = validated_job(1, 2);
  const std::vector<Genome> pop = {{0.1, 0.2}, {0.3, 0.4}, {0.5, 0.6}, {0.7, 1.0}};
  const std::vector<double> fitness = {0.2, 0.9, 0.2, 0.5};
  auto c = validation_candidates(ga, pop, fitness);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].index, 1);
  EXPECT_EQ(c[1].index, 3);
  EXPECT_EQ(c[0].genes, pop[1]);
  const Experiment cmaes = validated_job(1, 3, Algorithm::kCmaes);
  c = validation_candidates(cmaes, pop, fitness);
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[2].index, 0);  // (a tie: the lower index first)
  EXPECT_EQ(c[3].index, kCentroidCandidate);
  EXPECT_DOUBLE_EQ(c[3].genes[0], 0.4);
  EXPECT_DOUBLE_EQ(c[3].genes[1], 0.55);
}

TEST(ChampionValidation, TheChampionIsTheValidationBestNotTheTrainingBest) {
  // the training best stands still; the second drives: on the validation suite the second
  // explores, so it is the generation's champion
  const Experiment e = validated_job(1, 2);
  const std::vector<Genome> pop = {standing(e), driving(e)};
  const ValidationResult v = run_validation(e, 4, validation_candidates(e, pop, {0.9, 0.1}));
  ASSERT_EQ(v.candidates.size(), 2u);
  EXPECT_EQ(v.candidates[0].index, 0);  // listed by training fitness
  EXPECT_GT(v.candidates[1].score, v.candidates[0].score + 0.01);
  EXPECT_EQ(v.best, 1);
  EXPECT_EQ(v.champion().index, 1);
  // a connected floor the driving genome cannot reach makes it ineligible: the other wins
  Experiment strict = e;
  auto spec = std::make_shared<ValidationSpec>(*e.validation);
  spec->min_connected = 0.999;
  strict.validation = spec;
  const ValidationResult s =
      run_validation(strict, 4, validation_candidates(strict, pop, {0.9, 0.1}));
  EXPECT_TRUE(s.candidates[0].eligible);  // standing still, they stay together
  EXPECT_FALSE(s.candidates[1].eligible) << s.candidates[1].connected;
  EXPECT_EQ(s.best, 0);
}

TEST(ChampionValidation, SeveralSuitesAverageTheScoresAndTakeTheLowestConnected) {
  // a 4-robot suite and an 8-robot one: each suite scored as alone, the score their mean, the
  // connected fraction the lower (a floor between the two holds on one suite, not on both)
  const Experiment four = validated_job(1, 2);
  Experiment eight = four;
  auto spec8 = std::make_shared<ValidationSpec>(*four.validation);
  spec8->suites[0].name = "test_suite8";
  spec8->suites[0].robots = 8;
  eight.validation = spec8;
  Experiment both = four;
  auto spec = std::make_shared<ValidationSpec>(*four.validation);
  spec->suites.push_back(spec8->suites[0]);
  both.validation = spec;
  EXPECT_EQ(spec->name(), "test_suite+test_suite8");
  const std::vector<Genome> pop = {standing(four), driving(four)};
  const std::vector<double> fitness = {0.9, 0.1};
  const ValidationResult a = run_validation(four, 0, validation_candidates(four, pop, fitness));
  const ValidationResult b = run_validation(eight, 0, validation_candidates(eight, pop, fitness));
  const ValidationResult ab = run_validation(both, 0, validation_candidates(both, pop, fitness));
  const ValidationCandidate &d4 = a.candidates[1], &d8 = b.candidates[1], &d = ab.candidates[1];
  ASSERT_EQ(d.per_suite.size(), 2u);
  EXPECT_EQ(d.per_suite[0].score, d4.score);
  EXPECT_EQ(d.per_suite[1].score, d8.score);
  EXPECT_EQ(d.per_suite[1].connected, d8.connected);
  EXPECT_DOUBLE_EQ(d.score, (d4.score + d8.score) / 2.0);
  EXPECT_EQ(d.connected, std::min(d4.connected, d8.connected));
  ASSERT_NE(d4.connected, d8.connected) << "the suites must tell the driving genome apart";
  auto floor = std::make_shared<ValidationSpec>(*spec);
  floor->min_connected = (d4.connected + d8.connected) / 2.0;
  Experiment floored = both;
  floored.validation = floor;
  const ValidationResult f =
      run_validation(floored, 0, validation_candidates(floored, pop, fitness));
  EXPECT_FALSE(f.candidates[1].eligible);
  // checks: no suite, too many, seeds beyond the fewest
  ValidationSpec bad = *spec;
  bad.suites.clear();
  EXPECT_FALSE(validate(bad).empty());
  bad = *spec;
  bad.suites.assign(kMaxValidationSuites + 1, spec->suites[0]);
  EXPECT_FALSE(validate(bad).empty());
  bad = *spec;
  bad.suites[1].seeds = {1};
  ASSERT_EQ(validate(bad).size(), 1u);
  EXPECT_EQ(validate(bad)[0].path, "seeds");
  EXPECT_TRUE(validate(*spec).empty());
}

TEST(ChampionValidation, BeatsOrdersEligibleThenScoreThenTheEarlierGeneration) {
  ValidationCandidate a, b;
  a.score = 0.3;
  b.score = 0.5;
  EXPECT_TRUE(beats(b, 9, a, 1));
  b.eligible = false;
  EXPECT_TRUE(beats(a, 9, b, 1));
  b.eligible = true;
  b.score = 0.3;
  EXPECT_TRUE(beats(a, 1, b, 2));
  EXPECT_FALSE(beats(a, 2, b, 1));
}

TEST(ChampionValidation, AGenerationsValidationDependsOnlyOnItsGenomesNotOnHowItRan) {
  // in the generation loop's record (serial against a runner that runs tasks in reverse)
  const Experiment e = validated_job(2, 2);
  Evolution evo(e);
  SerialEvaluator serial;
  GenerationStats s0 = evo.step(serial);
  EXPECT_TRUE(s0.validation_candidates.empty());  // generation 0 is not validated (every 2)
  GenerationStats s1 = evo.step(serial);
  ASSERT_EQ(s1.validation_candidates.size(), 2u);
  auto model = std::make_shared<ExperimentModel>(e);
  const GenerationResult a = record_generation(*model, s1);
  const GenerationResult b =
      record_generation(*model, s1, [](const std::vector<std::function<void()>>& tasks) {
        for (auto t = tasks.rbegin(); t != tasks.rend(); ++t) (*t)();
      });
  ASSERT_TRUE(a.validation && b.validation);
  EXPECT_EQ(a.validation->generation, 1);
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(a.validation->candidates[k].score, b.validation->candidates[k].score);
    EXPECT_EQ(a.validation->candidates[k].connected, b.validation->candidates[k].connected);
  }
  EXPECT_EQ(a.validation->best, b.validation->best);
}

}  // namespace
}  // namespace swarm
