// Tests for engine/src/fitness.cc on hand-made situations.
#include "swarm/fitness.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace swarm {
namespace {

using namespace fitness_terms;

TEST(FitnessTerms, Floreano) {
  EXPECT_DOUBLE_EQ(floreano(1, 1, 0), 1.0);    // straight at full speed, nothing near
  EXPECT_DOUBLE_EQ(floreano(-1, -1, 0), 1.0);  // direction is not encoded
  EXPECT_DOUBLE_EQ(floreano(1, -1, 0), 0.0);   // spinning
  EXPECT_DOUBLE_EQ(floreano(0, 0, 0), 0.0);    // standing
  EXPECT_DOUBLE_EQ(floreano(1, 1, 1), 0.0);    // touching an obstacle
  EXPECT_NEAR(floreano(1, 0.5, 0.2), 0.75 * (1 - std::sqrt(0.25)) * 0.8, 1e-15);
}

TEST(FitnessTerms, ReportMotionMapsSpeedsToZeroOne) {
  EXPECT_DOUBLE_EQ(report_motion(1, 1, 0), 1.0);
  EXPECT_DOUBLE_EQ(report_motion(-1, -1, 0), 0.0);  // full reverse scores 0
  EXPECT_DOUBLE_EQ(report_motion(0, 0, 0), 0.5);    // stopped is 0.5
  EXPECT_NEAR(report_motion(1, 0, 0.5), 0.75 * (1 - std::sqrt(0.5)) * 0.5, 1e-15);
}

TEST(FitnessTerms, ProgressAndGradedComms) {
  ArenaSpec a = testing::open_room();
  a.y_min_m = 0;
  a.y_max_m = 2;
  EXPECT_DOUBLE_EQ(progress(0.5, a), 0.25);
  EXPECT_DOUBLE_EQ(progress(-1, a), 0.0);
  EXPECT_DOUBLE_EQ(graded(0.15, 0.3, 0.6), 0.5);
  EXPECT_DOUBLE_EQ(graded(0.3, 0.3, 0.6), 1.0);
  EXPECT_NEAR(graded(0.45, 0.3, 0.6), 0.5, 1e-15);  // half-way down the cosine
  EXPECT_DOUBLE_EQ(graded(0.6, 0.3, 0.6), 0.0);
  EXPECT_DOUBLE_EQ(graded(0.9, 0.3, 0.6), 0.0);
  // smooth at the soft range: no jump
  EXPECT_NEAR(graded(0.3001, 0.3, 0.6), 1.0, 1e-6);
}

// Runs `steps` of two robots standing still at (0, y) and (d, y) and returns the fitness.
double two_still_robots(FitnessKind kind, double d, double y = 0.5) {
  SimulationSpec spec = testing::quiet_spec(testing::open_room(), {{0, y, 0}, {d, y, kPi}});
  spec.rab.enabled = true;
  spec.rab.range_m = 0.6;
  auto sim = Simulation::create(spec, constant_controllers({0.0, 0.0}));
  EXPECT_TRUE(sim.ok());
  FitnessSpec f;
  f.kind = kind;
  auto fit = make_fitness(f, spec, {});
  sim.value->add_observer(fit.get());
  sim.value->run(10);
  return fit->result();
}

TEST(Fitness, ReportFinalCountsTheCommTermOverAllTeamMates) {
  // still robots: motion term 0.5 x (1 - IR max); comm d / range = 0.5; pos_y (0.5+1)/2 = 0.75
  const double ir = ir_response(0.07).value / kIrMaxValue;
  EXPECT_NEAR(two_still_robots(FitnessKind::kReportFinal, 0.3), 0.5 * (1 - ir) * 0.5 * 0.75, 1e-12);
  // out of range: the comm term is 0
  EXPECT_EQ(two_still_robots(FitnessKind::kReportFinal, 0.7), 0.0);
}

TEST(Fitness, FloreanoIsZeroForStillRobots) {
  EXPECT_EQ(two_still_robots(FitnessKind::kFloreano, 0.3), 0.0);
}

TEST(Fitness, GradedCommsPeaksAtTheSoftRange) {
  const double at_soft = two_still_robots(FitnessKind::kGradedComms, 0.3);
  EXPECT_GT(at_soft, two_still_robots(FitnessKind::kGradedComms, 0.15));
  EXPECT_GT(at_soft, two_still_robots(FitnessKind::kGradedComms, 0.5));
  EXPECT_EQ(two_still_robots(FitnessKind::kGradedComms, 0.65), 0.0);
}

TEST(Fitness, FloreanoRewardsDrivingStraightInTheOpen) {
  SimulationSpec spec = testing::quiet_spec(testing::open_room(), {{-0.8, 0, 0}});
  auto sim = Simulation::create(spec, constant_controllers({6.28, 6.28}));
  ASSERT_TRUE(sim.ok());
  FitnessSpec f;
  f.kind = FitnessKind::kFloreano;
  auto fit = make_fitness(f, spec, {});
  sim.value->add_observer(fit.get());
  sim.value->run(50);  // 0.64 m, stays clear of the far wall
  const double ir = ir_response(0.07).value / kIrMaxValue;
  EXPECT_NEAR(fit->result(), 1.0 - ir, 1e-12);
}

TEST(Fitness, NamesRoundTrip) {
  for (FitnessKind k :
       {FitnessKind::kFloreano, FitnessKind::kFloreanoProgress, FitnessKind::kReportFinal,
        FitnessKind::kGradedComms, FitnessKind::kCoverage}) {
    FitnessKind back;
    ASSERT_TRUE(parse_fitness_name(fitness_name(k), back));
    EXPECT_EQ(back, k);
  }
  FitnessKind x;
  EXPECT_FALSE(parse_fitness_name("fastest", x));
}

}  // namespace
}  // namespace swarm
