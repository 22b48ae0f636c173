// Tests for engine/sim/src/field_metrics.cc: LCN against geometry, T50/T90 against the coverage,
// the overlap against robots that drive over each other's tracks.
#include "swarm/mapping.h"

#include <gtest/gtest.h>

#include <cmath>

#include "swarm/controller.h"
#include "swarm/evaluation.h"
#include "test_util.h"

namespace swarm {
namespace {

using testing::open_room;
using testing::quiet_spec;

// The area of two discs of radius r whose centres are d apart.
double two_discs(double r, double d) {
  if (d >= 2 * r) return 2 * kPi * r * r;
  const double lens = 2 * r * r * std::acos(d / (2 * r)) - 0.5 * d * std::sqrt(4 * r * r - d * d);
  return 2 * kPi * r * r - lens;
}

TEST(Lcn, IsTheAreaOfTheLargestLinkedGroup) {
  const double r = kLcnDiscRadius_m, disc = kPi * r * r;
  EXPECT_EQ(largest_covering_network_m2({}, 0.6), 0.0);
  EXPECT_NEAR(largest_covering_network_m2({{0, 0, 0}}, 0.6), disc, 0.005 * disc);
  // linked: the union of the two discs, not their sum
  EXPECT_NEAR(largest_covering_network_m2({{0, 0, 0}, {0.3, 0.1, 0}}, 0.6),
              two_discs(r, std::hypot(0.3, 0.1)), 0.005 * disc);
  // the same pair with a link shorter than their distance: two groups of one disc
  EXPECT_NEAR(largest_covering_network_m2({{0, 0, 0}, {0.3, 0.1, 0}}, 0.2), disc, 0.005 * disc);
  // a chain links through its middle robot (discs 0.55 m apart do not overlap); a far robot is
  // its own group
  EXPECT_NEAR(largest_covering_network_m2({{0, 0, 0}, {0.55, 0, 0}, {1.1, 0, 0}, {5, 5, 0}}, 0.6),
              3 * disc, 0.005 * disc);
}

TEST(FieldMetrics, OverlapCountsFloorCoveredTwice) {
  // two robots on one line, driving the same way: the one behind drives over the track of the
  // one ahead (overlap near 1); side by side, apart, they share no cell (overlap 0)
  auto overlap = [](std::vector<Pose2> start) {
    SimulationSpec spec = quiet_spec(open_room(1.0), start);
    auto sim = Simulation::create(spec, constant_controllers({3.0, 3.0}));
    EXPECT_TRUE(sim.ok());
    FieldMetricsTracker t(spec.arena, 0.01, spec.epuck.body_radius_m, 0.6, nullptr, true, 10);
    sim.value->add_observer(&t);
    sim.value->run(80);
    return t.result();
  };
  const FieldMetrics behind = overlap({{-0.8, 0.0, 0.0}, {-0.6, 0.0, 0.0}});
  // each track is a stadium 2r wide; they are offset by 0.2 m along x: both tracks' area over
  // their union, minus 1
  const EpuckParams ep;
  const double r = ep.body_radius_m, travel = 80 * 0.1 * 3.0 * ep.wheel_radius_m;
  const double track = 2 * r * travel + kPi * r * r, offset = 2 * r * 0.2;
  EXPECT_NEAR(behind.overlap_rate, 2 * track / (track + offset) - 1.0, 0.03);
  const FieldMetrics apart = overlap({{-0.8, -0.3, 0.0}, {-0.8, 0.3, 0.0}});
  EXPECT_EQ(apart.overlap_rate, 0.0);
  // 0.6 m apart: each its own group at a link of 0.6 m (closer than, not equal)
  EXPECT_NEAR(apart.lcn_final_m2, kPi * kLcnDiscRadius_m * kLcnDiscRadius_m, 0.002);
  EXPECT_EQ(apart.t50_s, -1.0);  // no coverage given
}

TEST(FieldMetrics, T50AndT90FollowTheCoverage) {
  Experiment e;
  e.sim.arena = open_room(0.3);
  e.sim.robots = 4;
  e.sim.rab.enabled = true;
  e.steps = 3000;
  e.fitness.kind = FitnessKind::kExploration;
  int reached = 0;
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    const TrialResult r = run_trial(e, braitenberg_controllers(e.sim.epuck), seed);
    ASSERT_TRUE(r.mapped);
    // reached exactly when the final coverage (at the last whole second) is past the mark
    EXPECT_EQ(r.field.t50_s >= 0.0, r.map.coverage >= 0.5) << r.map.coverage;
    if (r.field.t90_s >= 0.0) {
      EXPECT_GE(r.field.t90_s, r.field.t50_s);
    }
    if (r.field.t50_s >= 0.0) {
      EXPECT_GT(r.field.t50_s, 0.0);
      EXPECT_EQ(std::fmod(r.field.t50_s + 1e-9, 1.0) < 1e-6, true) << r.field.t50_s;  // whole s
      ++reached;
    }
    EXPECT_GT(r.field.lcn_mean_m2, 0.0);
  }
  EXPECT_GT(reached, 0);  // a small room is half explored within 300 s
}

}  // namespace
}  // namespace swarm
