// Tests for engine/sim/src/odometry.cc: step counts against the wheels' turn, the pose against the
// differential-drive kinematics, and the error model (per-robot geometry, slip).
#include "swarm/localisation.h"

#include <gtest/gtest.h>

#include <cmath>

namespace swarm {
namespace {

Odometry exact(const Pose2& start = {}) {
  Rng errors(1);
  return Odometry(start, EpuckParams{}, OdometryParams{}, errors);
}

TEST(Odometry, CountsWholeStepsAndCarriesTheFraction) {
  Odometry o = exact();
  Rng slip(2);
  const double step_rad = 2.0 * kPi / 1000;  // one step of the e-puck's stepper
  o.step(0.4 * step_rad, -0.4 * step_rad, slip);
  EXPECT_EQ(o.left_steps(), 0);
  EXPECT_EQ(o.right_steps(), 0);
  EXPECT_EQ(o.pose().x_m, 0.0);  // nothing counted, nothing moved
  o.step(0.4 * step_rad, -0.4 * step_rad, slip);
  o.step(0.4 * step_rad, -0.4 * step_rad, slip);  // 1.2 steps in all
  EXPECT_EQ(o.left_steps(), 1);
  EXPECT_EQ(o.right_steps(), -1);  // (backwards counts down)
  // a whole wheel turn is 1000 steps
  Odometry turn = exact();
  for (int k = 0; k < 10; ++k) turn.step(0.2 * kPi, 0.2 * kPi, slip);
  EXPECT_EQ(turn.left_steps(), 1000);
  EXPECT_EQ(turn.right_steps(), 1000);
}

TEST(Odometry, ExactCountsFollowTheDifferentialDriveArc) {
  // wheel speeds whose travel per control step is a whole number of steps, so that counting
  // loses nothing: the estimate is then the exact arc of the kinematics
  const EpuckParams e;
  const double step_rad = 2.0 * kPi / 1000;
  const int nl = 30, nr = 50, steps = 40;
  Odometry o = exact({0.1, -0.2, 0.3});
  Rng slip(3);
  for (int k = 0; k < steps; ++k) o.step(nl * step_rad, nr * step_rad, slip);
  EXPECT_EQ(o.left_steps(), nl * steps);
  EXPECT_EQ(o.right_steps(), nr * steps);
  const double dl = nl * steps * step_rad * e.wheel_radius_m;
  const double dr = nr * steps * step_rad * e.wheel_radius_m;
  const double dth = (dr - dl) / e.axle_length_m;
  const double radius = 0.5 * (dl + dr) / dth;  // of the arc the centre runs along
  const double yaw = 0.3 + dth;
  EXPECT_NEAR(o.pose().x_m, 0.1 + radius * (std::sin(yaw) - std::sin(0.3)), 1e-12);
  EXPECT_NEAR(o.pose().y_m, -0.2 - radius * (std::cos(yaw) - std::cos(0.3)), 1e-12);
  EXPECT_NEAR(o.pose().yaw_rad, wrap_angle(yaw), 1e-12);
}

TEST(Odometry, CalibrationErrorsBendTheEstimateOfAStraightRun) {
  OdometryParams p;
  p.wheel_radius_error_sd = 0.01;
  Rng errors(11);
  Odometry o({}, EpuckParams{}, p, errors);
  // the wheels it believes in differ from the nominal ones and from each other, by about 1%
  const double r = EpuckParams{}.wheel_radius_m;
  EXPECT_NE(o.believed_left_radius_m(), o.believed_right_radius_m());
  EXPECT_LT(std::abs(o.believed_left_radius_m() / r - 1.0), 0.05);
  EXPECT_EQ(o.believed_axle_m(), EpuckParams{}.axle_length_m);  // (no axle error asked for)
  // both wheels turn alike and the true robot drives straight: the counts are equal, and the
  // estimate bends towards the wheel believed smaller (UMBmark's type-A error)
  Rng slip(12);
  for (int k = 0; k < 100; ++k) o.step(0.5, 0.5, slip);
  EXPECT_EQ(o.left_steps(), o.right_steps());
  EXPECT_EQ(o.pose().yaw_rad > 0, o.believed_right_radius_m() > o.believed_left_radius_m());
  const double travelled = 100 * 0.5 * r;
  EXPECT_GT(std::abs(o.pose().y_m), 1e-4 * travelled);
  // the same identities give the same robot
  Rng again(11);
  Odometry same({}, EpuckParams{}, p, again);
  EXPECT_EQ(same.believed_left_radius_m(), o.believed_left_radius_m());
  EXPECT_EQ(same.believed_right_radius_m(), o.believed_right_radius_m());
}

TEST(Odometry, SlipIsDrawnPerStepAndReproducible) {
  OdometryParams p;
  p.slip_sd = 0.05;
  auto run = [&](uint64_t seed) {
    Rng errors(1), slip(seed);
    Odometry o({}, EpuckParams{}, p, errors);
    for (int k = 0; k < 200; ++k) o.step(0.6, 0.6, slip);
    return o;
  };
  const Odometry a = run(5), b = run(5), c = run(6);
  EXPECT_EQ(a.left_steps(), b.left_steps());
  EXPECT_EQ(a.pose().x_m, b.pose().x_m);
  EXPECT_NE(a.left_steps(), c.left_steps());
  // 200 steps of 0.6 rad: 19,099 steps without slip; a 5% slip per step averages out to well
  // under 1% over 200 of them
  const double expected = 200 * 0.6 * 1000 / (2.0 * kPi);
  EXPECT_NEAR(static_cast<double>(a.left_steps()), expected, 0.01 * expected);
  EXPECT_NE(static_cast<double>(a.left_steps()), std::trunc(expected));
}

TEST(Odometry, ParametersOutsideTheirRangesAreNamed) {
  OdometryParams p;
  EXPECT_TRUE(validate(p).empty());
  p.steps_per_turn = 0;
  p.slip_sd = -0.1;
  p.axle_error_sd = std::nan("");
  const Problems pr = validate(p);
  ASSERT_EQ(pr.size(), 3u);
  EXPECT_EQ(pr[0].path, "steps_per_turn");
  EXPECT_EQ(pr[1].path, "axle_error_sd");
  EXPECT_EQ(pr[2].path, "slip_sd");
}

}  // namespace
}  // namespace swarm
