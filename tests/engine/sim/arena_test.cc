// Tests for engine/sim/src/arena.cc: validation and the solid geometry.
#include "swarm/arena.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace swarm {
namespace {

TEST(Arena, WallsEncloseTheInteriorExactly) {
  ArenaSpec a = testing::open_room(0.5);
  a.x_min_m = -0.6;
  a.wall_thickness_m = 0.03;
  const auto boxes = static_boxes(a);
  ASSERT_EQ(boxes.size(), 4u);
  // every interior point is outside every wall; points just beyond the bounds are inside one
  EXPECT_NEAR(point_box_distance({-0.6, 0.0}, boxes[0]), 0.0, 1e-15);
  EXPECT_NEAR(point_box_distance({0.5, 0.0}, boxes[1]), 0.0, 1e-15);
  EXPECT_NEAR(point_box_distance({0.0, -0.5}, boxes[2]), 0.0, 1e-15);
  EXPECT_NEAR(point_box_distance({0.0, 0.5}, boxes[3]), 0.0, 1e-15);
  for (Vec2 out : {Vec2{-0.61, 0.5}, Vec2{0.51, -0.51}, Vec2{-0.62, -0.52}}) {
    bool inside = false;
    for (const auto& b : boxes) inside = inside || point_box_distance(out, b) < 0.0;
    EXPECT_TRUE(inside) << out.x << "," << out.y;
  }
}

TEST(Arena, ObstaclesFollowTheWalls) {
  ArenaSpec a = testing::open_room();
  a.obstacles = {{"x", {0.1, 0.2}, {0.3, 0.1}, 0.5}};
  const auto boxes = static_boxes(a);
  ASSERT_EQ(boxes.size(), 5u);
  EXPECT_DOUBLE_EQ(boxes[4].half_extents.x, 0.15);
  EXPECT_DOUBLE_EQ(boxes[4].yaw_rad, 0.5);
}

TEST(Arena, ValidationNamesEachBadField) {
  ArenaSpec a = testing::open_room();
  a.x_max_m = -2.0;
  a.wall_thickness_m = 0.0;
  a.spawn.yaw_min_rad = 1.0;
  a.spawn.yaw_max_rad = 0.0;
  const Problems p = validate(a);
  std::vector<std::string> paths;
  for (const auto& q : p) paths.push_back(q.path);
  EXPECT_NE(std::find(paths.begin(), paths.end(), "x_min_m"), paths.end());
  EXPECT_NE(std::find(paths.begin(), paths.end(), "wall_thickness_m"), paths.end());
  EXPECT_NE(std::find(paths.begin(), paths.end(), "spawn.yaw_min_rad"), paths.end());
}

TEST(Arena, RejectsObstaclesOutsideAndSpawnOutside) {
  ArenaSpec a = testing::open_room();
  a.obstacles = {{"far", {5.0, 5.0}, {0.1, 0.1}, 0.0}};
  a.spawn.x_max_m = 1.5;
  const Problems p = validate(a);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].path, "obstacles[0]");
  EXPECT_EQ(p[1].path, "spawn");
}

}  // namespace
}  // namespace swarm
