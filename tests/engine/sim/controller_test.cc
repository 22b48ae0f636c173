// Tests for engine/sim/src/controller.cc: the built-in controllers.
#include "swarm/controller.h"

#include <gtest/gtest.h>

#include "swarm/simulation.h"
#include "test_util.h"

namespace swarm {
namespace {

SensorFrame clear_frame() {
  SensorFrame f;
  f.ir_raw.fill(67.19);
  return f;
}

TEST(Braitenberg, DrivesAtEightyPercentWhenClear) {
  BraitenbergController c{EpuckParams{}};
  const WheelCommand w = c.act(clear_frame());
  EXPECT_NEAR(w.left_rad_s, 0.8 * 6.28, 1e-12);
  EXPECT_NEAR(w.right_rad_s, 0.8 * 6.28, 1e-12);
}

TEST(Braitenberg, TurnsInPlaceAwayFromAFrontObstacle) {
  BraitenbergController c{EpuckParams{}};
  SensorFrame f = clear_frame();
  f.ir_raw[7] = 1500;  // front-left
  f.ir_raw[6] = 800;
  WheelCommand w = c.act(f);
  EXPECT_NEAR(w.left_rad_s, -w.right_rad_s, 1e-12);  // in place
  EXPECT_GT(w.left_rad_s, 0.0);                      // clockwise: away from the left
  // keeps turning the same way while the front is blocked, even if the side readings swap
  f.ir_raw[0] = 2000;
  f.ir_raw[1] = 1000;
  w = c.act(f);
  EXPECT_GT(w.left_rad_s, 0.0);
  // front clear again: straight on
  w = c.act(clear_frame());
  EXPECT_NEAR(w.left_rad_s, w.right_rad_s, 1e-12);
}

TEST(Braitenberg, SteersAwayFromSideReadings) {
  BraitenbergController c{EpuckParams{}};
  SensorFrame f = clear_frame();
  f.ir_raw[2] = 250;  // right side, below the turn threshold
  const WheelCommand w = c.act(f);
  EXPECT_LT(w.left_rad_s, w.right_rad_s);  // bends left
}

TEST(Braitenberg, ExploresAnArenaWithoutGettingStuck) {
  SimulationSpec spec;
  spec.arena = testing::open_room(0.6);
  spec.arena.obstacles = {{"b", {0.0, 0.0}, {0.2, 0.2}, 0.0}};
  spec.robots = 4;
  spec.seed = 3;
  auto sim = Simulation::create(spec, braitenberg_controllers(spec.epuck));
  ASSERT_TRUE(sim.ok());
  sim.value->run(600);
  for (const RobotStats& s : sim.value->robot_stats()) {
    // 60 s at up to 0.1 m/s: most of the time spent driving, little in contact
    EXPECT_GT(s.distance_m, 2.5);
    EXPECT_LT(s.contact_steps, 120);
  }
}

TEST(RandomWalk, SameSeedSameCommandsDifferentSeedDifferent) {
  const EpuckParams e;
  RandomWalkController a(e, 42, 0.1), b(e, 42, 0.1), c(e, 43, 0.1);
  int differ_c = 0;
  for (int k = 0; k < 500; ++k) {
    const SensorFrame f = clear_frame();
    const WheelCommand wa = a.act(f), wb = b.act(f), wc = c.act(f);
    ASSERT_TRUE(wa == wb) << k;
    differ_c += !(wa == wc);
  }
  EXPECT_GT(differ_c, 0);
}

TEST(RandomWalk, AlternatesStraightRunsAndTurns) {
  RandomWalkController c(EpuckParams{}, 7, 0.1);
  int straight = 0, turning = 0;
  for (int k = 0; k < 5000; ++k) {
    const WheelCommand w = c.act(clear_frame());
    if (w.left_rad_s == w.right_rad_s)
      ++straight;
    else if (w.left_rad_s == -w.right_rad_s)
      ++turning;
    else
      FAIL() << "neither straight nor in place";
  }
  // mean straight run 3 s, mean turn 0.55 s
  EXPECT_NEAR(straight / 5000.0, 3.0 / 3.55, 0.08);
  EXPECT_GT(turning, 300);
}

TEST(RandomWalk, TurnsWhenSomethingIsAhead) {
  RandomWalkController c(EpuckParams{}, 7, 0.1);
  SensorFrame f = clear_frame();
  f.ir_raw[0] = 1000;  // obstacle front-right
  const WheelCommand w = c.act(f);
  EXPECT_LT(w.left_rad_s, 0.0);  // turns left, counter-clockwise
  EXPECT_GT(w.right_rad_s, 0.0);
}

// Robot 0 runs `lead` (a factory's robot 0), robot 1 stands still at the origin; returns the
// largest distance between them over `steps` and robot 0's path length.
std::pair<double, double> away_from_a_still_mate(const ControllerFactory& lead, int steps) {
  SimulationSpec spec = testing::quiet_spec(testing::open_room(1.5), {{0.45, 0, 0}, {0, 0, 0}});
  spec.rab.enabled = true;
  spec.rab.range_m = 0.6;
  auto factory = [lead](int robot, uint64_t seed) -> std::unique_ptr<Controller> {
    if (robot == 0) return lead(robot, seed);
    return std::make_unique<ConstantController>(WheelCommand{});
  };
  auto sim = Simulation::create(spec, factory);
  EXPECT_TRUE(sim.ok());
  double worst = 0.0;
  for (int k = 0; k < steps; ++k) {
    sim.value->step();
    worst = std::max(worst, length(sim.value->poses()[0].position()));
  }
  return {worst, sim.value->robot_stats()[0].distance_m};
}

TEST(Cohesive, StaysInRangeOfATeamMateWhereBraitenbergLeaves) {
  const EpuckParams ep;
  // 0.45 m away, facing away, R&B range 0.6 m (the link weakens beyond 0.42 m)
  const auto [braitenberg_far, braitenberg_path] =
      away_from_a_still_mate(braitenberg_controllers(ep), 600);
  EXPECT_GT(braitenberg_far, 0.9);  // it drives off to the walls
  const auto [cohesive_far, cohesive_path] =
      away_from_a_still_mate(cohesive_controllers(ep, 0.6, 2, 0.1), 600);
  EXPECT_LT(cohesive_far, 0.6);   // never out of range
  EXPECT_GT(cohesive_path, 1.0);  // and it keeps moving (60 s at up to 0.1 m/s)
}

TEST(Cohesive, TurnsTowardWhereItLastHeardItsTeam) {
  const EpuckParams ep;
  CohesiveController c(ep, 0.6, 2, 0.1);
  SensorFrame f = clear_frame();
  f.rab = {{1, 0.5, kPi / 2}};  // weak link, team-mate to the left
  WheelCommand w = c.act(f);
  EXPECT_GT(w.right_rad_s, w.left_rad_s);  // turns left
  f.rab.clear();                           // lost: still turns toward it
  w = c.act(f);
  EXPECT_GT(w.right_rad_s, w.left_rad_s);
  // a strong link: explores straight ahead as Braitenberg does
  CohesiveController d(ep, 0.6, 2, 0.1);
  f.rab = {{1, 0.2, kPi / 2}};
  w = d.act(f);
  EXPECT_EQ(w, BraitenbergController(ep).act(f));
  // an obstacle ahead comes first, whatever the link
  f.rab = {{1, 0.5, -kPi / 2}};
  f.ir_raw[0] = f.ir_raw[7] = 2000;
  EXPECT_EQ(d.act(f), BraitenbergController(ep).act(f));
}

}  // namespace
}  // namespace swarm
