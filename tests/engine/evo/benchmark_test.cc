// Tests for engine/evo/src/benchmark.cc: runs paired by (arena, seed), statistics and paired tests.
#include "swarm/benchmark.h"

#include <gtest/gtest.h>

#include <limits>

#include "test_util.h"

namespace swarm {
namespace {

BenchmarkSuite small_suite() {
  BenchmarkSuite s;
  s.name = "small";
  ArenaSpec a = testing::open_room(0.6);
  a.name = "room_a";
  a.spawn = {-0.3, 0.3, -0.3, 0.3, -kPi, kPi};
  ArenaSpec b = a;
  b.name = "room_b";
  b.obstacles.push_back({"box", {0.4, 0.4}, {0.1, 0.1}, 0.3});
  s.arenas.fixed = {a, b};
  s.seeds = {1, 2, 3, 4, 5};
  s.robots = 3;
  s.steps = 120;
  s.rab_range_m = 0.5;
  return s;
}

Contender named(const std::string& name) {
  if (name != "still") return baseline_contender(name);
  Contender c;
  c.name = name;
  c.controllers = [](const Experiment&) { return constant_controllers({0.0, 0.0}); };
  return c;
}

TEST(Benchmark, EveryContenderRunsEveryArenaAndSeed) {
  const BenchmarkSuite suite = small_suite();
  ASSERT_TRUE(validate(suite).empty());
  const BenchmarkResults r =
      run_benchmark(Experiment{}, suite, {named("braitenberg"), named("still")});
  ASSERT_EQ(r.runs.size(), 2u);
  EXPECT_EQ(r.arenas, (std::vector<std::string>{"room_a", "room_b"}));
  for (const auto& runs : r.runs) {
    ASSERT_EQ(runs.size(), 10u);
    for (const TrialResult& t : runs) {
      EXPECT_TRUE(t.mapped);
      EXPECT_EQ(t.failure, TrialFailure::kNone);
    }
  }
  // the suite's task replaces the job's: 3 robots, 120 steps, range 0.5 m
  const Experiment e = suite_experiment(Experiment{}, suite, suite.arenas.at(0));
  EXPECT_EQ(e.sim.robots, 3);
  EXPECT_EQ(e.steps, 120);
  EXPECT_DOUBLE_EQ(e.sim.rab.range_m, 0.5);
  EXPECT_TRUE(e.training.empty());
  // a swarm that drives maps more than one that stands, in every pair: the paired tests say so
  const BenchmarkSummary s = summarize(r);
  ASSERT_EQ(s.comparisons.size(), std::size(kBenchMetrics));
  const PairedComparison& cov = s.comparisons[0];
  EXPECT_EQ(cov.metric, BenchMetric::kCoverage);
  EXPECT_EQ(cov.against, "still");
  EXPECT_EQ(cov.wins, 10);
  EXPECT_DOUBLE_EQ(cov.wilcoxon.p_two_sided, 2.0 / 1024.0);
  EXPECT_DOUBLE_EQ(cov.sign_p, 2.0 / 1024.0);
  EXPECT_GT(s.overall[0][0].mean, s.overall[1][0].mean);
  EXPECT_EQ(s.overall[0][0].n, 10);
  EXPECT_EQ(s.per_arena[0][1][0].n, 5);
  // per-arena means average to the overall one (equal seeds per arena)
  EXPECT_NEAR(0.5 * (s.per_arena[0][0][0].mean + s.per_arena[0][1][0].mean), s.overall[0][0].mean,
              1e-12);
}

TEST(Benchmark, RunsArePairedBySeed) {
  // the same controller twice: identical runs, every pair a tie, p = 1
  const BenchmarkResults r =
      run_benchmark(Experiment{}, small_suite(), {named("random"), named("random")});
  for (size_t k = 0; k < r.runs[0].size(); ++k) {
    EXPECT_EQ(r.runs[0][k].map.coverage, r.runs[1][k].map.coverage);
    EXPECT_EQ(r.runs[0][k].path_length_m, r.runs[1][k].path_length_m);
  }
  const BenchmarkSummary s = summarize(r);
  EXPECT_EQ(s.comparisons[0].ties, 10);
  EXPECT_EQ(s.comparisons[0].wilcoxon.p_two_sided, 1.0);
  // and different seeds give different runs
  EXPECT_NE(r.runs[0][0].path_length_m, r.runs[0][1].path_length_m);
}

TEST(Benchmark, StopsWhenAsked) {
  int asked = 0;
  const BenchmarkResults r =
      run_benchmark(Experiment{}, small_suite(), {named("still")}, [&] { return ++asked <= 3; });
  EXPECT_EQ(r.runs[0].size(), 3u);
}

TEST(Benchmark, SuiteValidationNamesTheField) {
  BenchmarkSuite s = small_suite();
  s.seeds.clear();
  s.robots = 0;
  s.steps = -1;
  const Problems p = validate(s);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0].path, "seeds");
  EXPECT_EQ(p[1].path, "robots");
  EXPECT_EQ(p[2].path, "steps");
}

TEST(Benchmark, SuiteValidationRefusesASwarmAnArenaCannotHold) {
  BenchmarkSuite s = small_suite();
  s.robots = 1000;
  const Problems p = validate(s);
  ASSERT_EQ(p.size(), 2u);  // one for each arena
  EXPECT_EQ(p[0].path, "robots");
  EXPECT_NE(p[0].message.find("arena 'room_a': at most"), std::string::npos) << p[0].message;
  EXPECT_NE(p[1].message.find("arena 'room_b': at most"), std::string::npos) << p[1].message;
}

TEST(Benchmark, CountsTheFailedRunsOfEachContender) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Contender broken;
  broken.name = "broken";
  broken.controllers = [nan](const Experiment&) { return constant_controllers({nan, nan}); };
  const BenchmarkResults r = run_benchmark(Experiment{}, small_suite(), {named("still"), broken});
  const BenchmarkSummary s = summarize(r);
  ASSERT_EQ(s.failed_runs.size(), 2u);
  EXPECT_EQ(s.failed_runs[0], 0);
  EXPECT_EQ(s.failed_runs[1], 10);
  EXPECT_EQ(s.total_failed_runs(), 10);
  EXPECT_EQ(r.runs[1][0].failure, TrialFailure::kInvalidCommand);
}

}  // namespace
}  // namespace swarm
