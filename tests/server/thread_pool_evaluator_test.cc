// Tests for server/jobs/thread_pool_evaluator.cc and the evolution it drives: determinism across
// thread counts and runs, failures, a golden value, and a quick evolution that improves.
#include "jobs/thread_pool_evaluator.h"
#include "jobs/generation_loop.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <set>

#include "config/job_json.h"
#include "swarm/base.h"
#include "swarm/evolution.h"
#include "swarm/optimizer.h"

namespace swarm {
namespace {

Experiment quick(int generations) {
  Experiment e = config::load_job("quick").value;
  e.generations = generations;
  return e;
}

// Every generation's statistics and best genome, folded into one hash.
uint64_t evolution_hash(const Experiment& e, int threads,
                        std::vector<GenerationStats>* out = nullptr) {
  jobs::ThreadPoolEvaluator ev(threads);
  Evolution evo(e);
  uint64_t h = kFnv1aBasis;
  auto mix = [&](const void* p, size_t n) { h = fnv1a(h, p, n); };
  while (!evo.done()) {
    // the generation as the job loop makes it: the best genome's trials recorded with maps
    const GenerationStats s = jobs::run_generation(evo, ev)->stats;
    const MapMetrics& m = s.best_result.trials.front().map;
    const double v[7] = {s.best,           s.mean, s.worst, s.std, m.coverage, m.occupied_precision,
                         m.occupied_recall};
    mix(v, sizeof v);
    mix(s.best_genome.data(), s.best_genome.size() * sizeof(double));
    for (const FrontPoint& p : s.front) {
      const double f[4] = {static_cast<double>(p.index), p.coverage, p.connected_fraction,
                           p.fitness};
      mix(f, sizeof f);
    }
    if (out) out->push_back(s);
  }
  for (const Genome& g : evo.population()) mix(g.data(), g.size() * sizeof(double));
  return h;
}

// A generation's recording (GenerationResult::recording, an MCAP file): made for generations 0,
// k, 2k, ... and the last, the same bytes whatever the threads, and recording changes nothing.
TEST(GenerationLoop, RecordingsAreKeptEveryKthAndLastAndAreTheSameWhateverTheThreads) {
  const Experiment e = quick(4);
  jobs::RecordingSettings rec;
  rec.enabled = true;
  rec.every_generations = 2;
  rec.identity = {{"job", "job-000001"}};
  auto run = [&](int threads, const jobs::RecordingSettings& r) {
    jobs::ThreadPoolEvaluator ev(threads);
    Evolution evo(e);
    std::vector<std::shared_ptr<const GenerationResult>> out;
    while (!evo.done()) out.push_back(jobs::run_generation(evo, ev, r));
    return out;
  };
  const auto one = run(1, rec), two = run(2, rec), plain = run(2, {});
  ASSERT_EQ(one.size(), 4u);
  for (size_t g = 0; g < 4; ++g) {
    SCOPED_TRACE(g);
    const bool kept = g == 0 || g == 2 || g == 3;
    ASSERT_EQ(static_cast<bool>(one[g]->recording), kept);
    EXPECT_FALSE(plain[g]->recording);
    EXPECT_EQ(one[g]->stats.best, plain[g]->stats.best);
    EXPECT_EQ(one[g]->best_trial.final_poses.size(), plain[g]->best_trial.final_poses.size());
    if (!kept) continue;
    EXPECT_EQ(one[g]->recording->substr(0, 8), std::string("\x89MCAP0\r\n", 8));
    EXPECT_GT(one[g]->recording->size(), 10'000u);
    EXPECT_EQ(*one[g]->recording, *two[g]->recording) << "a recording depends on the threads";
    // the metadata carries the identity given and the generation's own
    EXPECT_NE(one[g]->recording->find("job-000001"), std::string::npos);
    EXPECT_NE(one[g]->recording->find("genome_index"), std::string::npos);
  }
}

TEST(ThreadPoolEvaluator, SameResultsWithOneOrTwoThreadsAndAcrossRuns) {
  const Experiment e = quick(3);
  const uint64_t one = evolution_hash(e, 1);
  EXPECT_EQ(evolution_hash(e, 2), one);
  EXPECT_EQ(evolution_hash(e, 2), one);
  EXPECT_EQ(evolution_hash(e, 3), one);
  Experiment other = e;
  other.seed = 2;
  EXPECT_NE(evolution_hash(other, 2), one);
}

// The explore preset cut down: Elman network with R&B inputs, exploration fitness, trials in
// arenas drawn from environment_1 and generated rooms.
Experiment mini_explore() {
  Experiment e = config::load_job("explore").value;
  e.ga.population = 6;
  e.ga.elite = 2;
  e.trials = 3;
  e.steps = 60;
  e.generations = 3;
  return e;
}

TEST(ThreadPoolEvaluator, ExploreIsTheSameWhateverTheThreads) {
  const Experiment e = mini_explore();
  std::vector<GenerationStats> stats;
  const uint64_t one = evolution_hash(e, 1, &stats);
  EXPECT_EQ(evolution_hash(e, 2), one);
  EXPECT_EQ(evolution_hash(e, 3), one);
  // the trials really ran in several arenas, the same for every genome of a generation
  std::set<int> arenas;
  for (const GenerationStats& g : stats)
    for (size_t t = 0; t < g.best_result.trials.size(); ++t) {
      EXPECT_EQ(g.best_result.trials[t].arena, trial_arena(e, g.generation, static_cast<int>(t)));
      arenas.insert(g.best_result.trials[t].arena);
    }
  EXPECT_GT(arenas.size(), 3u);
  EXPECT_GT(stats.back().best, 0.0);
}

TEST(ThreadPoolEvaluator, EveryOptimiserIsTheSameWhateverTheThreads) {
  for (Algorithm a : {Algorithm::kCmaes, Algorithm::kXnes, Algorithm::kNsga2}) {
    SCOPED_TRACE(algorithm_name(a));
    Experiment e = mini_explore();
    e.optimizer.algorithm = a;
    e.ga.population = 8;
    std::vector<GenerationStats> stats;
    const uint64_t one = evolution_hash(e, 1, &stats);
    EXPECT_EQ(evolution_hash(e, 2), one);
    EXPECT_EQ(evolution_hash(e, 3), one);
    Experiment ga = e;
    ga.optimizer.algorithm = Algorithm::kGa;
    EXPECT_NE(evolution_hash(ga, 2), one);  // the algorithm is really another
    for (const GenerationStats& g : stats) {
      if (a != Algorithm::kNsga2) {
        EXPECT_TRUE(g.front.empty());
        continue;
      }
      // the front: non-dominated among itself, and the best genome's objectives not above it
      ASSERT_FALSE(g.front.empty());
      for (const FrontPoint& p : g.front) {
        EXPECT_GT(p.coverage, 0.0);  // the trials were mapped
        for (const FrontPoint& q : g.front)
          EXPECT_FALSE(
              dominates({q.coverage, q.connected_fraction}, {p.coverage, p.connected_fraction}));
      }
      const Objectives best = objectives(a, g.best_result);
      bool covered = false;
      for (const FrontPoint& p : g.front)
        covered = covered || !dominates(best, {p.coverage, p.connected_fraction});
      EXPECT_TRUE(covered);
    }
  }
}

TEST(Evaluation, TrialArenasComeFromIdentities) {
  const Experiment e = config::load_job("explore").value;
  ASSERT_EQ(e.training.size(), 41);
  std::set<int> seen;
  for (int g = 0; g < 20; ++g)
    for (int t = 0; t < 6; ++t) {
      const int a = trial_arena(e, g, t);
      ASSERT_GE(a, 0);
      ASSERT_LT(a, 41);
      EXPECT_EQ(trial_arena(e, g, t), a);
      seen.insert(a);
    }
  EXPECT_GT(seen.size(), 30u);  // 120 draws reach most of the 41
  Experiment other = e;
  other.seed = 2;
  int same = 0;
  for (int t = 0; t < 40; ++t) same += trial_arena(other, 0, t) == trial_arena(e, 0, t);
  EXPECT_LT(same, 10);
  // one arena: always 0
  EXPECT_EQ(trial_arena(config::load_job("quick").value, 5, 3), 0);
  // the model holds every arena with its own ground truth
  const ExperimentModel m(e);
  ASSERT_EQ(m.num_arenas(), 41);
  EXPECT_EQ(m.arena(0).name, "environment_1");
  EXPECT_EQ(m.arena(1).name, "rooms-1000-0");
  EXPECT_NE(m.truth(1).size(), 0u);
  EXPECT_EQ(trial_arena_spec(e, 0, 0).name, m.arena(trial_arena(e, 0, 0)).name);
}

TEST(ThreadPoolEvaluator, GoldenEvolutionHash) {
  // Covers fitness statistics, genomes and the best map's metrics. Update deliberately when the
  // physics, the sensors, the mapping or the GA change on purpose.
  const uint64_t h = evolution_hash(quick(2), 2);
  std::printf("golden evolution hash: 0x%016llx\n", static_cast<unsigned long long>(h));
  EXPECT_EQ(h, 0xaeaf06bc751f5c1fULL);
}

TEST(ThreadPoolEvaluator, ResultsComeBackInGenomeOrder) {
  const Experiment e = quick(1);
  Rng rng(1);
  const auto pop = random_population(7, 43, rng);
  jobs::ThreadPoolEvaluator ev(2);
  const ExperimentModel model(e);
  const auto results = ev.evaluate(model, 0, pop);
  ASSERT_EQ(results.size(), 7u);
  for (int i = 0; i < 7; ++i)
    EXPECT_EQ(results[i].fitness, evaluate_genome(model, pop[i], 0, i).fitness) << i;
}

TEST(Evaluation, ANumericalFailureGivesTheWorstFitnessAndAReason) {
  const Experiment e = quick(1);
  const TrialResult r =
      run_trial(e, constant_controllers({std::nan(""), 1.0}), trial_seed(e.seed, 0, 0, 0));
  EXPECT_EQ(r.failure, TrialFailure::kInvalidCommand);
  EXPECT_EQ(r.fitness, 0.0);
  EXPECT_STREQ(failure_name(r.failure), "invalid_command");
}

TEST(Evaluation, CoverageFitnessIsCoverageTimesConnectivity) {
  Experiment e = config::load_job("coverage").value;
  e.steps = 200;
  // a random walk spreads the swarm: some steps connected, some not
  const TrialResult r =
      run_trial(e, random_walk_controllers(e.sim.epuck, 0.1), trial_seed(e.seed, 0, 0, 0));
  ASSERT_EQ(r.failure, TrialFailure::kNone);
  EXPECT_GT(r.map.coverage, 0.0);
  EXPECT_GT(r.connected_fraction, 0.0);
  EXPECT_DOUBLE_EQ(r.fitness, r.map.coverage * r.connected_fraction);
  // a still swarm explores only its footprints and sensor fans
  const TrialResult still = run_trial(e, constant_controllers({0, 0}), trial_seed(e.seed, 0, 0, 0));
  EXPECT_LT(still.map.coverage, r.map.coverage);
}

TEST(Evaluation, TrialSeedsComeFromIdentities) {
  EXPECT_EQ(trial_seed(1, 2, 3, 4), trial_seed(1, 2, 3, 4));
  EXPECT_NE(trial_seed(1, 2, 3, 4), trial_seed(1, 2, 4, 3));
  EXPECT_NE(trial_seed(1, 2, 3, 4), trial_seed(1, 3, 3, 4));
  EXPECT_NE(trial_seed(1, 2, 3, 4), ga_seed(1, 2));
}

TEST(Evolution, QuickEvolutionImproves) {
  std::vector<GenerationStats> stats;
  evolution_hash(quick(8), 2, &stats);
  ASSERT_EQ(stats.size(), 8u);
  double later_best = 0, later_mean = 0;
  for (int g = 5; g < 8; ++g) {
    later_best = std::max(later_best, stats[g].best);
    later_mean += stats[g].mean / 3;
  }
  EXPECT_GT(later_best, stats[0].best);
  EXPECT_GT(later_mean, 1.5 * stats[0].mean);
}

TEST(Evolution, ResumingFromAStateGivesTheSameHistory) {
  const Experiment e = quick(4);
  jobs::ThreadPoolEvaluator ev(2);
  Evolution whole(e);
  std::vector<double> a;
  while (!whole.done()) a.push_back(whole.step(ev).best);
  Evolution first(e);
  std::vector<double> b;
  b.push_back(first.step(ev).best);
  b.push_back(first.step(ev).best);
  Evolution resumed(e, first.generation(), first.population());  // a checkpoint
  while (!resumed.done()) b.push_back(resumed.step(ev).best);
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace swarm
