// Tests for engine/sim/src/bullet_world.cc: contacts detected by Bullet, resolved by projection.
#include "bullet_world.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "swarm/rng.h"
#include "swarm/simulation.h"
#include "test_util.h"

namespace swarm {
namespace {

using testing::max_exact_overlap;
using testing::open_room;
using testing::quiet_spec;

constexpr double kR = 0.037;

TEST(BulletWorld, ContactDepthsMatchExactGeometry) {
  // random robot positions around boxes: every overlap that exact geometry sees, Bullet reports
  // with the same depth and normal
  Rng rng(5);
  std::vector<Box2> boxes = {make_box({0, 0}, {0.1, 0.05}, 0.4),
                             make_box({0.3, 0}, {0.02, 0.2}, 0)};
  BulletWorld world(boxes, 2, kR, {{-1, -1}, {1, 1}});
  std::vector<Contact> contacts;
  int checked = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<Vec2> p = {{rng.uniform(-0.25, 0.45), rng.uniform(-0.3, 0.3)},
                           {rng.uniform(-0.25, 0.45), rng.uniform(-0.3, 0.3)}};
    // keep centres outside boxes: the dynamics never let them in
    bool inside = false;
    for (auto& q : p)
      for (auto& b : boxes) inside = inside || point_box_distance(q, b) <= 0.002;
    if (inside) continue;
    world.detect(p, contacts);
    for (int i = 0; i < 2; ++i)
      for (size_t k = 0; k < boxes.size(); ++k) {
        const double depth = kR - point_box_distance(p[i], boxes[k]);
        const Contact* found = nullptr;
        for (const auto& c : contacts)
          if (c.a == i && c.b == 2 + static_cast<int>(k)) found = &c;
        if (depth > 1e-9) {
          ASSERT_NE(found, nullptr) << "missed contact, depth " << depth;
          EXPECT_NEAR(found->depth_m, depth, 1e-9);
          ++checked;
        } else if (depth < -1e-9) {
          EXPECT_EQ(found, nullptr);
        }
      }
    const double rr = 2 * kR - length(p[0] - p[1]);
    bool pair = false;
    for (const auto& c : contacts) pair = pair || (c.a == 0 && c.b == 1);
    if (rr > 1e-9) {
      EXPECT_TRUE(pair);
    } else if (rr < -1e-9) {
      EXPECT_FALSE(pair);
    }
  }
  EXPECT_GT(checked, 300);
}

TEST(BulletWorld, MovingSwarmsOfEverySizeHaveEveryContactFound) {
  // Our broadphase gives Bullet's algorithms only the pairs within a hair of touching (from
  // the box index, every robot pair tested or pairs from a grid): over random walks, small
  // swarms and big ones, among rotated boxes, every overlap exact geometry sees is found and no
  // other, as robots come out of free space and go back
  for (int n : {6, 40}) {
    SCOPED_TRACE(n);
    Rng rng(11 + n);
    std::vector<Box2> boxes = {make_box({0, 0}, {0.1, 0.05}, 0.4),
                               make_box({0.3, 0.1}, {0.02, 0.2}, 0),
                               make_box({-0.3, -0.2}, {0.06, 0.06}, 1.1)};
    BulletWorld world(boxes, n, kR, {{-0.6, -0.6}, {0.6, 0.6}});
    std::vector<Vec2> p(n);
    for (Vec2& q : p) q = {rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)};
    std::vector<Contact> contacts;
    int robot_pairs = 0, with_boxes = 0, asleep_then_touching = 0;
    std::vector<int> near_before(n, 1);
    for (int step = 0; step < 400; ++step) {
      for (Vec2& q : p) {
        q.x = std::clamp(q.x + rng.uniform(-0.015, 0.015), -0.5, 0.5);
        q.y = std::clamp(q.y + rng.uniform(-0.015, 0.015), -0.5, 0.5);
      }
      world.detect(p, contacts);
      std::vector<int> near(n, 0);
      for (int i = 0; i < n; ++i) {
        for (size_t k = 0; k < boxes.size(); ++k) {
          const double depth = kR - point_box_distance(p[i], boxes[k]);
          bool found = false;
          for (const auto& c : contacts)
            found = found || (c.a == i && c.b == n + static_cast<int>(k));
          if (depth > 1e-9) {
            ASSERT_TRUE(found) << "missed robot-box contact, depth " << depth;
            ++with_boxes;
            near[i] = 1;
          } else if (depth < -1e-9) {
            ASSERT_FALSE(found);
          }
        }
        for (int j = i + 1; j < n; ++j) {
          const double depth = 2 * kR - length(p[i] - p[j]);
          bool found = false;
          for (const auto& c : contacts) found = found || (c.a == i && c.b == j);
          if (depth > 1e-9) {
            ASSERT_TRUE(found) << "missed robot pair " << i << "," << j << ", depth " << depth;
            ++robot_pairs;
            near[i] = near[j] = 1;
          } else if (depth < -1e-9) {
            ASSERT_FALSE(found);
          }
        }
      }
      for (int i = 0; i < n; ++i) asleep_then_touching += near[i] && !near_before[i];
      near_before = near;
    }
    EXPECT_GT(robot_pairs, 20);
    EXPECT_GT(with_boxes, 20);
    EXPECT_GT(asleep_then_touching, 10);  // robots came out of free space into contacts
  }
}

TEST(BulletWorld, LeavingOutTheConfirmingPassMovesEveryRobotAsBulletDoes) {
  // Robots pushed into walls, rotated boxes and each other, resolved twice: once with every
  // detection pass in Bullet and once with the passes that could only confirm the last moves
  // left out. The positions must be the same bit for bit at every step (a wrong "nothing left"
  // would leave an overlap the other run resolves), and passes must have been left out.
  for (int n : {6, 40}) {
    SCOPED_TRACE(n);
    Rng rng(21 + n);
    const std::vector<Box2> boxes = {
        make_box({0, 0}, {0.1, 0.05}, 0.4), make_box({0.3, 0.1}, {0.02, 0.2}, 0),
        make_box({-0.3, -0.2}, {0.06, 0.06}, 1.1), make_box({0, -0.55}, {0.6, 0.05}, 0),
        make_box({-0.55, 0}, {0.05, 0.6}, 0)};
    BulletWorld every(boxes, n, kR, {{-0.6, -0.6}, {0.6, 0.6}});
    BulletWorld fewer(boxes, n, kR, {{-0.6, -0.6}, {0.6, 0.6}});
    every.set_confirm_by_geometry(false);
    std::vector<Vec2> p(n);
    for (Vec2& q : p) q = {rng.uniform(-0.45, 0.45), rng.uniform(-0.45, 0.45)};
    int passes_every = 0, passes_fewer = 0, contact_steps = 0;
    for (int step = 0; step < 600; ++step) {
      // a drift towards the lower left corner keeps robots pressed on the walls and each other
      for (Vec2& q : p) {
        q.x = std::clamp(q.x + rng.uniform(-0.012, 0.008), -0.5, 0.5);
        q.y = std::clamp(q.y + rng.uniform(-0.012, 0.008), -0.5, 0.5);
      }
      std::vector<Vec2> a = p, b = p;
      std::vector<Contact> first;
      const ProjectionResult ra = every.resolve(a, 2e-4, 256, &first);
      const ProjectionResult rb = fewer.resolve(b, 2e-4, 256, nullptr);
      for (int i = 0; i < n; ++i) {
        ASSERT_EQ(a[i].x, b[i].x) << "step " << step << " robot " << i;
        ASSERT_EQ(a[i].y, b[i].y) << "step " << step << " robot " << i;
      }
      ASSERT_EQ(ra.converged, rb.converged);
      EXPECT_NEAR(ra.max_depth_m, rb.max_depth_m, 1e-12);
      passes_every += ra.iterations;
      passes_fewer += rb.iterations;
      contact_steps += !first.empty();
      p = a;
    }
    EXPECT_GT(contact_steps, 400);
    EXPECT_LT(passes_fewer, passes_every - contact_steps / 2);
  }
}

TEST(BulletWorld, WallStopsARobot) {
  // drive straight at the right wall of a 2 x 2 m room for 30 s
  auto spec = quiet_spec(open_room(), {{0.5, 0.0, 0.0}});
  auto sim = Simulation::create(spec, constant_controllers({6.28, 6.28}));
  ASSERT_TRUE(sim.ok());
  sim.value->run(300);
  const Pose2& p = sim.value->poses()[0];
  EXPECT_NEAR(p.x_m, 1.0 - kR, 2e-4);  // resting against the wall, within the tolerance
  EXPECT_LE(p.x_m, 1.0 - kR + 2e-4);
  EXPECT_NEAR(p.y_m, 0.0, 1e-9);
  EXPECT_EQ(sim.value->robot_stats()[0].collisions, 1);  // one contact begun and held
  EXPECT_GT(sim.value->robot_stats()[0].contact_steps, 200);
  EXPECT_LE(sim.value->health().max_penetration_m, 2e-4);
}

TEST(BulletWorld, RobotSlidesAlongAWall) {
  // heading 30 degrees into the right wall: the wall removes the normal part of the motion only
  const double heading = 30.0 * kPi / 180.0;
  auto spec = quiet_spec(open_room(), {{1.0 - kR - 0.001, -0.5, heading}});
  auto sim = Simulation::create(spec, constant_controllers({6.28, 6.28}));
  ASSERT_TRUE(sim.ok());
  sim.value->run(20);  // 2 s
  const Pose2& p = sim.value->poses()[0];
  const double v = 6.28 * 0.0205;
  EXPECT_NEAR(p.x_m, 1.0 - kR, 2e-4);
  // the tangential part of the velocity survives unchanged
  EXPECT_NEAR(p.y_m, -0.5 + v * std::sin(heading) * 2.0, 1e-3);
  EXPECT_LE(max_exact_overlap(*sim.value), 2e-4 + 1e-9);
}

TEST(BulletWorld, HeadOnRobotsDoNotInterpenetrate) {
  auto spec = quiet_spec(open_room(), {{-0.3, 0.0, 0.0}, {0.3, 0.0, kPi}});
  auto sim = Simulation::create(spec, constant_controllers({6.28, 6.28}));
  ASSERT_TRUE(sim.ok());
  double worst = 0.0;
  for (int k = 0; k < 100; ++k) {
    sim.value->step();
    worst = std::max(worst, max_exact_overlap(*sim.value));
  }
  EXPECT_LE(worst, 2e-4 + 1e-9);
  const auto& p = sim.value->poses();
  EXPECT_NEAR(length(p[0].position() - p[1].position()), 2 * kR, 2e-4);
  // symmetric push: they meet in the middle
  EXPECT_NEAR(p[0].x_m + p[1].x_m, 0.0, 1e-9);
  EXPECT_EQ(sim.value->robot_stats()[0].collisions, 1);
  EXPECT_EQ(sim.value->robot_stats()[1].collisions, 1);
}

TEST(BulletWorld, FullSpeedPileAgainstAWallStaysWithinTolerance) {
  // 30 robots in a column all driving at full speed into the left wall, plus a second column
  // pushing diagonally into the first: chains of contacts that a single pass cannot resolve
  std::vector<Pose2> poses;
  for (int i = 0; i < 15; ++i) poses.push_back({-0.8 + i * 0.08, 0.0, kPi});
  for (int i = 0; i < 15; ++i) poses.push_back({-0.8 + i * 0.08, 0.2, kPi - 0.5});
  auto spec = quiet_spec(open_room(), poses);
  auto sim = Simulation::create(spec, constant_controllers({6.28, 6.28}));
  ASSERT_TRUE(sim.ok());
  double worst = 0.0;
  for (int k = 0; k < 300; ++k) {
    sim.value->step();
    worst = std::max(worst, max_exact_overlap(*sim.value));
    for (const Pose2& p : sim.value->poses()) {
      ASSERT_GT(p.x_m, -1.0) << "tunnelled through the wall at step " << k;
      ASSERT_LT(std::abs(p.y_m), 1.0);
    }
  }
  EXPECT_LE(worst, 2e-4 + 1e-9) << "exact-geometry overlap after a step";
  EXPECT_LE(sim.value->health().max_penetration_m, 2e-4);
  EXPECT_EQ(sim.value->health().unresolved_contacts, 0);
  EXPECT_FALSE(sim.value->health().failed());
}

TEST(BulletWorld, RandomSwarmsNeverOverlapOrEscape) {
  // dense random walks in the bench-like box field
  ArenaSpec a = open_room(0.5);
  // includes a 5 mm thin plate, the thinnest an arena may hold: nothing may cross it
  a.obstacles = {{"b1", {0.0, 0.0}, {0.15, 0.15}, 0.3},
                 {"b2", {0.3, 0.3}, {0.1, 0.2}, -0.7},
                 {"plate", {-0.25, 0.2}, {0.4, 0.005}, 0.2}};
  SimulationSpec spec;
  spec.arena = a;
  spec.robots = 40;
  spec.motors.wheel_noise_fraction = 0.05;
  spec.seed = 9;
  auto sim = Simulation::create(spec, random_walk_controllers(spec.epuck, 0.1));
  ASSERT_TRUE(sim.ok());
  double worst = 0.0;
  // which side of the plate each robot is on, to catch tunnelling
  const Box2 plate = make_box({-0.25, 0.2}, {0.2, 0.0025}, 0.2);
  auto sides = [&] {
    std::vector<int> side;
    for (const Pose2& p : sim.value->poses()) side.push_back(plate.to_local(p.position()).y > 0);
    return side;
  };
  std::vector<int> last = sides();
  for (int k = 0; k < 1500; ++k) {
    sim.value->step();
    worst = std::max(worst, max_exact_overlap(*sim.value));
    const std::vector<int> now = sides();
    for (size_t i = 0; i < now.size(); ++i) {
      // a side change is legal only around the plate's ends
      const Vec2 l = plate.to_local(sim.value->poses()[i].position());
      if (now[i] != last[i]) {
        EXPECT_GT(std::abs(l.x), 0.2) << "robot " << i << " crossed the plate";
      }
    }
    last = now;
  }
  EXPECT_LE(worst, 2e-4 + 1e-9);
  EXPECT_EQ(sim.value->health().escaped_robots, 0);
  EXPECT_EQ(sim.value->health().unresolved_contacts, 0);
}

}  // namespace
}  // namespace swarm

namespace swarm {
namespace {

TEST(BulletWorld, DenseJamStaysWithinToleranceByStallingTheJam) {
  // 130 robots circling at full speed in a 1.2 m box (about 39% of the floor covered): clusters
  // jam against the walls and each other. Where the projection cannot converge within its pass
  // cap, the robots of the jam stay where they were for that substep (counted), so the contact
  // tolerance holds at every step all the same. (90 robots, 27%, now settle without it.)
  SimulationSpec spec;
  spec.arena = testing::open_room(0.6);
  spec.robots = 130;
  spec.seed = 5;
  auto sim = Simulation::create(spec, constant_controllers({6.28, 6.0}));
  ASSERT_TRUE(sim.ok());
  double worst = 0.0;
  for (int k = 0; k < 400; ++k) {
    sim.value->step();
    worst = std::max(worst, testing::max_exact_overlap(*sim.value));
  }
  const StepHealth& h = sim.value->health();
  EXPECT_LE(worst, 2e-4 + 1e-9);
  EXPECT_LE(h.max_penetration_m, 2e-4);
  EXPECT_EQ(h.escaped_robots, 0);
  EXPECT_FALSE(h.failed());
  // the fallback really ran here, and stalled only a minority of the robot-substeps
  EXPECT_GT(h.unresolved_contacts, 0);
  EXPECT_GT(h.stalled_robots, 0);
  EXPECT_LT(h.stalled_robots, 130 * 400 / 5);
}

}  // namespace
}  // namespace swarm
