// Tests for engine/evo/src/generation_result.cc and the mapping choice in evaluation.cc: a fitness
// that does not read the map is evaluated without one, and the generation's record fills the
// map metrics in with the very trials the evaluation scored.
#include "swarm/evolution.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace swarm {
namespace {

Experiment small(FitnessKind kind) {
  Experiment e;
  e.sim.arena = testing::open_room(0.5);
  e.sim.robots = 3;
  e.sim.rab.enabled = true;
  e.ga.population = 6;
  e.ga.elite = 2;
  e.trials = 2;
  e.steps = 200;
  e.fitness.kind = kind;
  e.seed = 11;
  return e;
}

TEST(Evaluation, OnlyAFitnessThatReadsTheMapBuildsIt) {
  EXPECT_TRUE(fitness_reads_map(FitnessKind::kCoverage));
  for (FitnessKind k : {FitnessKind::kFloreano, FitnessKind::kFloreanoProgress,
                        FitnessKind::kReportFinal, FitnessKind::kGradedComms})
    EXPECT_FALSE(fitness_reads_map(k));
  Rng rng(1);
  const Genome g = random_population(1, weight_count(NetworkShape{}), rng)[0];
  const ExperimentModel report(small(FitnessKind::kReportFinal));
  const GenomeResult r = evaluate_genome(report, g, 0, 0);
  for (const TrialResult& t : r.trials) {
    EXPECT_FALSE(t.mapped);
    EXPECT_EQ(t.map.coverage, 0.0);
  }
  // mapping on request changes nothing but the metrics: the map never steers the robots
  TrialOutputs scored;
  scored.map_metrics = true;
  const GenomeResult m = evaluate_genome(report, g, 0, 0, scored);
  EXPECT_EQ(m.fitness, r.fitness);
  EXPECT_TRUE(m.trials[0].mapped);
  EXPECT_GT(m.trials[0].map.coverage, 0.0);
  const ExperimentModel coverage(small(FitnessKind::kCoverage));
  EXPECT_TRUE(evaluate_genome(coverage, g, 0, 0).trials[0].mapped);
}

TEST(GenerationResult, TheRecordReproducesTheEvaluationAndScoresEveryTrial) {
  for (FitnessKind kind : {FitnessKind::kReportFinal, FitnessKind::kCoverage}) {
    auto model = std::make_shared<const ExperimentModel>(small(kind));
    Evolution evo(model);
    SerialEvaluator serial;
    GenerationStats s = evo.step(serial);
    const double best = s.best;
    const int index = s.best_index;
    const GenerationResult r = record_generation(*model, std::move(s));
    EXPECT_TRUE(r.reproduced) << fitness_name(kind);
    EXPECT_EQ(r.stats.best, best);
    EXPECT_EQ(r.best_trial.genome_index, index);
    EXPECT_EQ(r.best_trial.seed, trial_seed(11, 0, index, 0));
    EXPECT_EQ(r.best_trial.result.fitness, r.stats.best_result.trials[0].fitness);
    for (const TrialResult& t : r.stats.best_result.trials) EXPECT_TRUE(t.mapped);
    // the recorded map is the trial's own: its coverage is the metric's
    EXPECT_EQ(score_map(r.best_trial.grid, model->truth()).coverage,
              r.best_trial.result.map.coverage);
    ASSERT_EQ(r.best_trial.paths.size(), 3u);
    EXPECT_EQ(r.best_trial.paths[0].size(), 201u);  // start + every step
    EXPECT_EQ(r.best_trial.final_poses.size(), 3u);
  }
}

}  // namespace
}  // namespace swarm
