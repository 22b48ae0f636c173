// Tests for engine/sim/src/ray_caster.cc and the IR model in the simulation's sense stage.
#include "ray_caster.h"

#include <gtest/gtest.h>

#include <cmath>

#include "swarm/simulation.h"
#include "test_util.h"

namespace swarm {
namespace {

using testing::open_room;
using testing::quiet_spec;

// IR readings of a single robot standing still at `pose` (noise off unless noise_scale > 0).
std::unique_ptr<Simulation> standing(const ArenaSpec& a, std::vector<Pose2> poses,
                                     double noise_scale = 0.0) {
  auto spec = quiet_spec(a, std::move(poses));
  spec.ir.noise_scale = noise_scale;
  auto sim = Simulation::create(spec, constant_controllers({0.0, 0.0}));
  EXPECT_TRUE(sim.ok());
  return std::move(sim.value);
}

TEST(IrSensors, FrontSensorsReadTheLookupTableAtKnownWallDistances) {
  const auto& m = epuck_ir_mounts();
  for (double d : {0.008, 0.0125, 0.02, 0.035, 0.05, 0.065}) {
    // (closer than ~7 mm is inside the body: the sensors sit 3.3 cm from the centre, r = 3.7 cm)
    // place the robot so that ps7's ray meets the wall x = 1 after exactly d metres
    const double along_x = d * m[7].direction.x;
    const double x = 1.0 - along_x - m[7].position_m.x;
    auto sim = standing(open_room(), {{x, 0.0, 0.0}});
    ASSERT_NE(sim, nullptr);
    sim->sense();
    const auto& f = sim->frames()[0];
    const auto& hits = sim->ir_hits()[0];
    EXPECT_NEAR(hits[7].distance_m, d, 1e-12);
    EXPECT_EQ(hits[7].kind, IrHit::kStatic);
    EXPECT_EQ(hits[7].id, 1);  // the right wall
    EXPECT_NEAR(f.ir_raw[7], ir_response(d).value, 1e-9) << "d = " << d;
    // ps0 mirrors ps7 (its angle differs by 0.1 degree)
    const double d0 = (1.0 - x - m[0].position_m.x) / m[0].direction.x;
    EXPECT_NEAR(f.ir_raw[0], ir_response(d0).value, 1e-9);
    // side and rear sensors see nothing and read the table's far end
    for (int s : {2, 3, 4, 5}) {
      EXPECT_EQ(hits[s].kind, IrHit::kNone);
      EXPECT_NEAR(f.ir_raw[s], 67.19, 1e-12);
    }
  }
}

TEST(IrSensors, NumberingIsClockwiseFromFrontRight) {
  // an obstacle on the robot's right (negative local y) lights ps2, not ps5
  // heading +x with the bottom wall (y = -1) 4 mm from the body on the right-hand side
  auto sim = standing(open_room(), {{0.0, -1.0 + 0.037 + 0.004, 0.0}});
  sim->sense();
  const auto& ir = sim->frames()[0].ir_raw;
  EXPECT_GT(ir[2], 1000.0);
  EXPECT_NEAR(ir[5], 67.19, 1e-9);
  EXPECT_GT(ir[2], ir[1]);
}

TEST(IrSensors, SeeOtherRobotsAtTheirExactDistance) {
  // a team-mate 0.1 m ahead (centre to centre)
  auto sim = standing(open_room(), {{0.0, 0.0, 0.0}, {0.1, 0.0, kPi / 3}});
  sim->sense();
  const auto& hits = sim->ir_hits()[0];
  const auto& m = epuck_ir_mounts();
  for (int s : {0, 7}) {
    const double want = ray_circle(m[s].position_m, m[s].direction, 0.07, {0.1, 0.0}, 0.037);
    ASSERT_GE(want, 0.0);
    EXPECT_EQ(hits[s].kind, IrHit::kRobot);
    EXPECT_EQ(hits[s].id, 1);
    EXPECT_NEAR(hits[s].distance_m, want, 1e-12);
    EXPECT_NEAR(sim->frames()[0].ir_raw[s], ir_response(want).value, 1e-9);
  }
  // the robot does not see itself: its rear sensors start inside its own body
  EXPECT_EQ(hits[3].kind, IrHit::kNone);
}

TEST(IrSensors, ObstaclesAreSeenThroughRotation) {
  ArenaSpec a = open_room();
  a.obstacles = {{"diamond", {0.13, 0.0}, {0.1, 0.1}, kPi / 4}};
  auto sim = standing(a, {{0.0, 0.0, 0.0}});
  sim->sense();
  const auto& hits = sim->ir_hits()[0];
  const Box2 b = sim->static_geometry()[kNumWalls];
  const auto& m = epuck_ir_mounts();
  int seen = 0;
  for (int s = 0; s < kNumIr; ++s) {
    const double want = ray_box(m[s].position_m, m[s].direction, 0.07, b);
    if (want >= 0.0) {
      ++seen;
      EXPECT_EQ(hits[s].kind, IrHit::kStatic);
      EXPECT_NEAR(hits[s].distance_m, want, 1e-12);
    } else {
      EXPECT_EQ(hits[s].kind, IrHit::kNone);
    }
  }
  EXPECT_GE(seen, 2);  // the corner points at the robot: both front sensors see a face
}

TEST(IrSensors, NoiseMatchesTheTablesRelativeSd) {
  const auto& m = epuck_ir_mounts();
  for (double d : {0.01, 0.03, 0.06}) {
    const double x = 1.0 - d * m[7].direction.x - m[7].position_m.x;
    auto sim = standing(open_room(), {{x, 0.0, 0.0}}, 1.0);
    const int n = 20000;
    double sum = 0, sum2 = 0;
    for (int k = 0; k < n; ++k) {
      sim->sense();
      const double v = sim->frames()[0].ir_raw[7];
      sum += v;
      sum2 += v * v;
    }
    const IrResponse r = ir_response(d);
    const double mean = sum / n;
    const double sd = std::sqrt(sum2 / n - mean * mean);
    EXPECT_NEAR(mean, r.value, 4.0 * r.value * r.relative_noise_sd / std::sqrt(n) + 1e-9);
    EXPECT_NEAR(sd / r.value, r.relative_noise_sd, 0.05 * r.relative_noise_sd) << "d = " << d;
  }
}

TEST(IrSensors, ReadingsStayWithinTheAdcRange) {
  auto sim = standing(open_room(), {{1.0 - 0.037, 0.0, 0.0}}, 10.0);
  for (int k = 0; k < 2000; ++k) {
    sim->sense();
    for (double v : sim->frames()[0].ir_raw) {
      ASSERT_GE(v, 0.0);
      ASSERT_LE(v, 4095.0);
    }
  }
}

}  // namespace
}  // namespace swarm
