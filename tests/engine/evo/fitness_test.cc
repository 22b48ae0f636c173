// Tests for engine/evo/src/fitness.cc on hand-made situations.
#include "swarm/fitness.h"

#include <gtest/gtest.h>

#include "swarm/evaluation.h"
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
        FitnessKind::kGradedComms, FitnessKind::kCoverage, FitnessKind::kExploration}) {
    FitnessKind back;
    ASSERT_TRUE(parse_fitness_name(fitness_name(k), back));
    EXPECT_EQ(back, k);
  }
  FitnessKind x;
  EXPECT_FALSE(parse_fitness_name("fastest", x));
}

// A trial of the exploration fitness in an open room with explicit start poses and one
// constant command per robot; returns its result (fitness and map scores).
TrialResult exploration_trial(std::vector<Pose2> poses, std::vector<WheelCommand> commands,
                              int steps, double range_m = 0.6, double connected_power = 0.0) {
  Experiment e;
  e.sim = testing::quiet_spec(testing::open_room(), std::move(poses));
  e.sim.rab.enabled = true;
  e.sim.rab.range_m = range_m;
  e.fitness.kind = FitnessKind::kExploration;
  e.fitness.connected_power = connected_power;
  e.steps = steps;
  auto factory = [commands](int robot, uint64_t) {
    return std::make_unique<ConstantController>(commands[robot]);
  };
  TrialOutputs out;
  out.map_metrics = true;
  return run_trial(e, factory, 1, out);
}

TEST(Fitness, ExplorationIsTheCoverageOfASwarmConnectedThroughout) {
  // two robots spinning in place 0.3 m apart (R&B range 0.6 m): always connected
  const WheelCommand spin{-3.0, 3.0};
  const TrialResult r = exploration_trial({{-0.15, 0, 0}, {0.15, 0, 0}}, {spin, spin}, 45);
  ASSERT_EQ(r.failure, TrialFailure::kNone);
  EXPECT_DOUBLE_EQ(r.connected_fraction, 1.0);
  EXPECT_GT(r.map.coverage, 0.01);
  EXPECT_NEAR(r.fitness, r.map.coverage, 1e-12);
  EXPECT_NEAR(r.coverage_while_connected, r.map.coverage, 1e-12);
}

TEST(Fitness, ExplorationCountsNothingExploredWhileDisconnected) {
  // the same 0.7 m apart: out of range, the map grows but the fitness stays 0
  const WheelCommand spin{-3.0, 3.0};
  const TrialResult r = exploration_trial({{-0.35, 0, 0}, {0.35, 0, 0}}, {spin, spin}, 45);
  EXPECT_EQ(r.connected_fraction, 0.0);
  EXPECT_GT(r.map.coverage, 0.01);
  EXPECT_EQ(r.fitness, 0.0);
}

TEST(Fitness, ExplorationStopsCountingWhenTheLinkBreaks) {
  // two robots drive apart from 0.2 m at 0.064 m/s each: beyond 0.6 m after about 3.1 s
  // (31 steps); what they map afterwards does not count
  const double v = 0.5 * EpuckParams{}.max_wheel_speed_rad_s;
  const std::vector<Pose2> poses{{-0.1, 0, kPi}, {0.1, 0, 0}};
  const std::vector<WheelCommand> drive{{v, v}, {v, v}};
  const TrialResult full = exploration_trial(poses, drive, 100);
  EXPECT_GT(full.connected_fraction, 0.2);
  EXPECT_LT(full.connected_fraction, 0.4);
  const int cut = static_cast<int>(std::lround(full.connected_fraction * 100));
  // the interval (10 steps) with the break counts in part: between the coverage 10 steps before
  // and 10 steps after it
  const double before = exploration_trial(poses, drive, cut - 10).map.coverage;
  const double after = exploration_trial(poses, drive, cut + 10).map.coverage;
  EXPECT_GT(full.fitness, before);
  EXPECT_LT(full.fitness, after);
  EXPECT_LT(after, full.map.coverage);  // and the rest of the run mapped more
  // connected_power: the same E, times the connected share to that power
  for (double p : {1.0, 2.0}) {
    const TrialResult powered = exploration_trial(poses, drive, 100, 0.6, p);
    EXPECT_EQ(powered.coverage_while_connected, full.coverage_while_connected);
    EXPECT_DOUBLE_EQ(powered.fitness, full.fitness * std::pow(full.connected_fraction, p));
  }
}

TEST(Fitness, ConnectedPowerIsOnlyForExplorationAndBounded) {
  SimulationSpec sim;
  sim.rab.enabled = true;
  FitnessSpec f;
  f.kind = FitnessKind::kExploration;
  f.connected_power = 2.0;
  EXPECT_TRUE(validate(f, sim).empty());
  f.connected_power = kMaxConnectedPower + 1;
  ASSERT_EQ(validate(f, sim).size(), 1u);
  EXPECT_EQ(validate(f, sim)[0].path, "connected_power");
  f.connected_power = -1;
  EXPECT_EQ(validate(f, sim).size(), 1u);
  f.connected_power = 1;
  f.kind = FitnessKind::kCoverage;
  ASSERT_EQ(validate(f, sim).size(), 1u);
  EXPECT_EQ(validate(f, sim)[0].path, "connected_power");
}

}  // namespace
}  // namespace swarm
