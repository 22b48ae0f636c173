// Tests for engine/sim/src/placement.cc: random start poses, the lattice they fall back on, the
// capacity of a spawn region and the up-front check of a swarm's size.
#include "swarm/arena.h"

#include <gtest/gtest.h>

#include "swarm/simulation.h"
#include "test_util.h"

namespace swarm {
namespace {

using testing::open_room;

constexpr double kRadius = 0.037;

// Every pose inside the spawn region, clear of every box and of every other robot.
void expect_valid(const ArenaSpec& a, const std::vector<Pose2>& poses) {
  const auto boxes = static_boxes(a);
  for (size_t i = 0; i < poses.size(); ++i) {
    const Pose2& p = poses[i];
    EXPECT_GE(p.x_m, a.spawn.x_min_m);
    EXPECT_LE(p.x_m, a.spawn.x_max_m);
    EXPECT_GE(p.y_m, a.spawn.y_min_m);
    EXPECT_LE(p.y_m, a.spawn.y_max_m);
    for (const Box2& b : boxes) EXPECT_GE(point_box_distance(p.position(), b), kRadius);
    for (size_t j = 0; j < i; ++j)
      EXPECT_GE(length(p.position() - poses[j].position()), 2 * kRadius) << i << " " << j;
  }
}

TEST(Placement, PlacesWithoutOverlapInsideTheSpawnRegion) {
  ArenaSpec a = open_room(0.6);
  a.obstacles = {{"b", {0.0, 0.0}, {0.3, 0.3}, 0.5}};
  a.spawn = {-0.6, 0.6, -0.6, 0.6, 0.0, 0.5};
  auto placed = place_robots(a, 60, kRadius, 123);
  ASSERT_TRUE(placed.ok());
  ASSERT_EQ(placed.value.size(), 60u);
  expect_valid(a, placed.value);
  for (const Pose2& p : placed.value) {
    EXPECT_GE(p.yaw_rad, 0.0);
    EXPECT_LT(p.yaw_rad, 0.5);
  }
}

TEST(Placement, IsDeterministicInTheSeed) {
  ArenaSpec a = open_room(0.5);
  auto one = place_robots(a, 20, kRadius, 7);
  auto two = place_robots(a, 20, kRadius, 7);
  auto other = place_robots(a, 20, kRadius, 8);
  ASSERT_TRUE(one.ok() && two.ok() && other.ok());
  for (size_t i = 0; i < one.value.size(); ++i) {
    EXPECT_EQ(one.value[i].x_m, two.value[i].x_m);
    EXPECT_EQ(one.value[i].yaw_rad, two.value[i].yaw_rad);
  }
  EXPECT_NE(one.value[0].x_m, other.value[0].x_m);
}

TEST(Placement, CapacityOfALineIsItsLengthOverADiameter) {
  ArenaSpec a = open_room(1.0);
  // centres on y = 0 from x = 0 to 0.3: 0, 7.5, 15 and 22.5 cm (a diameter plus 1 mm apart)
  a.spawn = {0.0, 0.3, 0.0, 0.0, 0.0, 0.0};
  EXPECT_EQ(spawn_capacity(a, kRadius), 4);
  EXPECT_EQ(spawn_capacity(a, kRadius, 2), 2);  // counting stops at the limit
  EXPECT_TRUE(place_robots(a, 4, kRadius, 1).ok());
  EXPECT_FALSE(place_robots(a, 5, kRadius, 1).ok());
}

TEST(Placement, CapacityLeavesOutSitesOnObstacles) {
  ArenaSpec a = open_room(1.0);
  a.spawn = {-0.3, 0.3, -0.3, 0.3, 0.0, 0.0};
  const int open = spawn_capacity(a, kRadius);
  a.obstacles = {{"b", {0.0, 0.0}, {0.4, 0.4}, 0.0}};
  const int blocked = spawn_capacity(a, kRadius);
  EXPECT_GT(open, 50);
  EXPECT_LT(blocked, open / 2);
  EXPECT_GT(blocked, 0);
}

// Random sequential placement jams near half the hexagonal packing density; a swarm the
// lattice holds is still placed, on lattice sites chosen by the seed.
TEST(Placement, AJammedSwarmUpToTheCapacityIsPlacedOnTheLattice) {
  ArenaSpec a = open_room(1.0);
  a.spawn = {-0.25, 0.25, -0.25, 0.25, -kPi, kPi};
  const int capacity = spawn_capacity(a, kRadius);
  ASSERT_GT(capacity, 30);
  for (uint64_t seed : {1u, 2u, 3u}) {
    auto placed = place_robots(a, capacity, kRadius, seed);
    ASSERT_TRUE(placed.ok()) << to_string(placed.problems.front());
    ASSERT_EQ(static_cast<int>(placed.value.size()), capacity);
    expect_valid(a, placed.value);
  }
  auto again = place_robots(a, capacity, kRadius, 1);
  auto first = place_robots(a, capacity, kRadius, 1);
  EXPECT_EQ(again.value[5].x_m, first.value[5].x_m);
}

TEST(Placement, ReportsARegionTooSmallWithTheMostThatFit) {
  ArenaSpec a = open_room(0.2);
  const int capacity = spawn_capacity(a, kRadius);
  auto placed = place_robots(a, 200, kRadius, 1);
  ASSERT_FALSE(placed.ok());
  EXPECT_EQ(placed.problems[0].path, "robots");
  EXPECT_NE(placed.problems[0].message.find("at most " + std::to_string(capacity) + " fit"),
            std::string::npos)
      << placed.problems[0].message;
  Problems p = validate_placement(a, 200, kRadius);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].message, placed.problems[0].message);
  EXPECT_TRUE(validate_placement(a, capacity, kRadius).empty());
}

TEST(Placement, ASimulationSpecWithTooManyRobotsIsInvalid) {
  SimulationSpec s;
  s.arena = open_room(0.2);
  s.robots = 200;
  Problems p = validate(s);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].path, "robots");
  EXPECT_NE(p[0].message.find("do not fit the spawn region of arena 'test_room'"),
            std::string::npos);
  // explicit start poses are checked one by one instead
  s.robots = 1;
  s.start_poses = {{0.0, 0.0, 0.0}};
  EXPECT_TRUE(validate(s).empty());
}

}  // namespace
}  // namespace swarm
