// Tests for engine/src/controller.cc: the built-in controllers.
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

}  // namespace
}  // namespace swarm
