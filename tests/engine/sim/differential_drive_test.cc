// Tests for engine/sim/src/differential_drive.cc, alone and inside a Simulation.
#include "differential_drive.h"

#include <gtest/gtest.h>

#include "swarm/rng.h"
#include "swarm/simulation.h"
#include "test_util.h"

namespace swarm {
namespace {

using testing::open_room;
using testing::quiet_spec;

TEST(DifferentialDrive, FullSpeedForFiveSecondsCovers064m) {
  // the acceptance figure: 6.28 rad/s on both wheels for 5 s covers 0.64 m (within 2%)
  auto spec = quiet_spec(open_room(2.0), {{-1.0, 0.0, 0.0}});
  const double w = spec.epuck.max_wheel_speed_rad_s;
  auto sim = Simulation::create(spec, constant_controllers({w, w}));
  ASSERT_TRUE(sim.ok());
  sim.value->run(50);  // 50 x 0.1 s
  const Pose2& p = sim.value->poses()[0];
  const double travelled = p.x_m - (-1.0);
  EXPECT_NEAR(travelled, 0.64, 0.02 * 0.64);
  EXPECT_NEAR(travelled, 5.0 * 6.28 * 0.0205, 1e-12);  // exactly v t
  EXPECT_NEAR(p.y_m, 0.0, 1e-15);
  EXPECT_NEAR(p.yaw_rad, 0.0, 1e-15);
  EXPECT_NEAR(sim.value->robot_stats()[0].distance_m, travelled, 1e-12);
}

TEST(DifferentialDrive, OppositeWheelsTurnInPlaceAtTheAxleRate) {
  auto spec = quiet_spec(open_room(), {{0.0, 0.0, 0.0}});
  const double w = 3.0;
  auto sim = Simulation::create(spec, constant_controllers({-w, w}));
  ASSERT_TRUE(sim.ok());
  sim.value->run(3);
  const Pose2& p = sim.value->poses()[0];
  const double rate = 2.0 * w * spec.epuck.wheel_radius_m / spec.epuck.axle_length_m;
  EXPECT_NEAR(p.yaw_rad, wrap_angle(rate * 0.3), 1e-12);  // counter-clockwise
  EXPECT_NEAR(p.x_m, 0.0, 1e-15);
  EXPECT_NEAR(p.y_m, 0.0, 1e-15);
}

TEST(DifferentialDrive, ArcIsExactWhateverTheStepSize) {
  const EpuckParams e;
  const BodyVelocity v = body_velocity({2.0, 5.0}, e);
  Pose2 one = integrate_pose({0.1, 0.2, 0.3}, v, 1.0);
  Pose2 many{0.1, 0.2, 0.3};
  for (int i = 0; i < 1000; ++i) many = integrate_pose(many, v, 0.001);
  EXPECT_NEAR(one.x_m, many.x_m, 1e-12);
  EXPECT_NEAR(one.y_m, many.y_m, 1e-12);
  EXPECT_NEAR(one.yaw_rad, many.yaw_rad, 1e-12);
  // the centre stays on a circle of radius v / w around the turning centre
  const double radius = v.forward_m_s / v.yaw_rate_rad_s;
  const Vec2 centre{0.1 - radius * std::sin(0.3), 0.2 + radius * std::cos(0.3)};
  EXPECT_NEAR(length(one.position() - centre), std::abs(radius), 1e-12);
}

TEST(DifferentialDrive, CarriedHeadingStaysTheCosineAndSineOfYaw) {
  // the integrator carries (cos yaw, sin yaw) instead of recomputing it; it must not drift
  const EpuckParams e;
  Rng rng(8);
  Pose2 p{0, 0, 1.0};
  Vec2 heading{std::cos(1.0), std::sin(1.0)};
  for (int i = 0; i < 100000; ++i) {
    const double l = rng.uniform(-6.28, 6.28);
    // a third of the steps nearly straight: the small-angle branch
    const double r = i % 3 == 0 ? l + rng.uniform(-1e-8, 1e-8) : rng.uniform(-6.28, 6.28);
    p = integrate_pose(p, heading, body_velocity({l, r}, e), 0.1);
  }
  EXPECT_NEAR(heading.x, std::cos(p.yaw_rad), 1e-11);
  EXPECT_NEAR(heading.y, std::sin(p.yaw_rad), 1e-11);
}

TEST(DifferentialDrive, BodyVelocityFollowsTheWheelFormula) {
  const EpuckParams e;
  const BodyVelocity v = body_velocity({1.0, 3.0}, e);
  EXPECT_DOUBLE_EQ(v.forward_m_s, 0.0205 * 2.0);
  EXPECT_DOUBLE_EQ(v.yaw_rate_rad_s, 0.0205 * 2.0 / 0.053);
}

TEST(DifferentialDrive, CommandsAreClippedToTheMotorLimit) {
  auto spec = quiet_spec(open_room(2.0), {{-1.0, 0.0, 0.0}});
  auto sim = Simulation::create(spec, constant_controllers({100.0, 100.0}));
  ASSERT_TRUE(sim.ok());
  sim.value->run(10);
  EXPECT_DOUBLE_EQ(sim.value->commands()[0].left_rad_s, 6.28);
  EXPECT_NEAR(sim.value->poses()[0].x_m, -1.0 + 6.28 * 0.0205, 1e-12);
}

TEST(DifferentialDrive, WheelNoiseIsMultiplicativeAndBounded) {
  auto spec = quiet_spec(open_room(2.0), {{0.0, 0.0, 0.0}});
  spec.motors.wheel_noise_fraction = 0.05;
  auto sim = Simulation::create(spec, constant_controllers({2.0, 2.0}));
  ASSERT_TRUE(sim.ok());
  double sum = 0;
  bool varied = false;
  for (int k = 0; k < 400; ++k) {
    sim.value->step();
    const double l = sim.value->commands()[0].left_rad_s;
    ASSERT_GE(l, 2.0 * 0.95);
    ASSERT_LT(l, 2.0 * 1.05);
    varied = varied || l != 2.0;
    sum += l;
    if (std::abs(sim.value->poses()[0].x_m) > 1.5) break;
  }
  EXPECT_TRUE(varied);
}

TEST(DifferentialDrive, NonFiniteCommandsStopTheRobotAndAreCounted) {
  auto spec = quiet_spec(open_room(), {{0.0, 0.0, 0.0}});
  auto sim = Simulation::create(spec, constant_controllers({std::nan(""), 1.0}));
  ASSERT_TRUE(sim.ok());
  sim.value->run(5);
  EXPECT_EQ(sim.value->health().invalid_commands, 5);
  EXPECT_TRUE(sim.value->health().failed());
  EXPECT_EQ(sim.value->poses()[0].x_m, 0.0);
}

}  // namespace
}  // namespace swarm
