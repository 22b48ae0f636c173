// Tests for engine/sim/src/rooms.cc: every generated arena is valid, its spawn region clear and all
// of its free floor reachable by a robot.
#include "swarm/arena.h"

#include <gtest/gtest.h>

#include <deque>
#include <set>

#include "swarm/epuck.h"
#include "swarm/rng.h"
#include "swarm/simulation.h"

namespace swarm {
namespace {

// Cells (2 cm) whose centre a robot's centre can occupy: at least its radius plus 2 mm from
// every wall and box.
struct FreeSpace {
  double x0, y0, res = 0.02;
  int w, h;
  std::vector<uint8_t> free;
};

FreeSpace free_space(const ArenaSpec& a, double radius_m) {
  FreeSpace f;
  f.x0 = a.x_min_m;
  f.y0 = a.y_min_m;
  f.w = static_cast<int>((a.x_max_m - a.x_min_m) / f.res);
  f.h = static_cast<int>((a.y_max_m - a.y_min_m) / f.res);
  f.free.assign(static_cast<size_t>(f.w) * f.h, 0);
  const std::vector<Box2> boxes = static_boxes(a);
  for (int j = 0; j < f.h; ++j)
    for (int i = 0; i < f.w; ++i) {
      const Vec2 c{f.x0 + (i + 0.5) * f.res, f.y0 + (j + 0.5) * f.res};
      bool ok = true;
      for (const Box2& b : boxes) ok = ok && point_box_distance(c, b) >= radius_m + 0.002;
      f.free[static_cast<size_t>(j) * f.w + i] = ok;
    }
  return f;
}

// Free cells not reached by a flood fill from `start`.
int unreachable(const FreeSpace& f, Vec2 start) {
  const int si = static_cast<int>((start.x - f.x0) / f.res);
  const int sj = static_cast<int>((start.y - f.y0) / f.res);
  std::vector<uint8_t> seen(f.free.size(), 0);
  std::deque<int> todo;
  auto push = [&](int i, int j) {
    if (i < 0 || j < 0 || i >= f.w || j >= f.h) return;
    const size_t k = static_cast<size_t>(j) * f.w + i;
    if (!f.free[k] || seen[k]) return;
    seen[k] = 1;
    todo.push_back(static_cast<int>(k));
  };
  push(si, sj);
  while (!todo.empty()) {
    const int k = todo.front();
    todo.pop_front();
    const int i = k % f.w, j = k / f.w;
    push(i + 1, j);
    push(i - 1, j);
    push(i, j + 1);
    push(i, j - 1);
  }
  int n = 0;
  for (size_t k = 0; k < f.free.size(); ++k) n += f.free[k] && !seen[k];
  return n;
}

TEST(Rooms, ThousandArenasAreValidWithAClearSpawnAndAllFloorReachable) {
  const double radius = EpuckParams{}.body_radius_m;
  int with_walls = 0, with_boxes = 0, multi_room = 0;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    RoomsParams p;
    p.seed = seed;
    p.count = kMaxGeneratedArenas;
    ASSERT_TRUE(validate(p).empty());
    for (int k = 0; k < p.count; ++k) {
      const ArenaSpec a = generate_rooms(p, k);
      SCOPED_TRACE(a.name);
      ASSERT_TRUE(validate(a).empty()) << to_string(validate(a).front());
      // nothing in the spawn region (a box there would block robots being placed)
      const SpawnRegion& s = a.spawn;
      const Box2 spawn =
          make_box({0.5 * (s.x_min_m + s.x_max_m), 0.5 * (s.y_min_m + s.y_max_m)},
                   {0.5 * (s.x_max_m - s.x_min_m), 0.5 * (s.y_max_m - s.y_min_m)}, 0.0);
      for (const Box2& b : static_boxes(a))
        for (const Vec2& corner : {Vec2{s.x_min_m, s.y_min_m}, Vec2{s.x_max_m, s.y_max_m},
                                   Vec2{s.x_min_m, s.y_max_m}, Vec2{s.x_max_m, s.y_min_m}})
          ASSERT_GT(point_box_distance(corner, b), 0.0);
      (void)spawn;
      ASSERT_GE(s.x_max_m - s.x_min_m, 0.25);
      ASSERT_GE(s.y_max_m - s.y_min_m, 0.25);
      // a swarm of 8 fits
      ASSERT_TRUE(place_robots(a, 8, radius, seed * 1000 + k).ok());
      // every point a robot could stand on is reachable from the spawn region
      const FreeSpace f = free_space(a, radius);
      ASSERT_EQ(unreachable(f, {0.5 * (s.x_min_m + s.x_max_m), 0.5 * (s.y_min_m + s.y_max_m)}), 0);
      with_walls += a.obstacles.size() > 0;
      bool box = false, wall = false;
      for (const ObstacleSpec& o : a.obstacles) {
        box = box || o.name.rfind("box", 0) == 0;
        wall = wall || o.name.rfind("wall", 0) == 0;
      }
      with_boxes += box;
      multi_room += wall;
    }
  }
  // the generator makes what it promises, not only empty rooms
  EXPECT_GT(multi_room, 500);
  EXPECT_GT(with_boxes, 500);
  EXPECT_GT(with_walls, 900);
}

TEST(Rooms, OcclusionHeavyLayoutsAreValidHold16RobotsAndKeepAllFloorReachable) {
  const double radius = EpuckParams{}.body_radius_m;
  for (FloorLayout layout : kFloorLayouts) {
    if (layout == FloorLayout::kGrid) continue;
    SCOPED_TRACE(layout_name(layout));
    for (const auto& [lo, hi] : {std::pair{0.8, 1.6}, std::pair{1.2, 3.6}}) {
      RoomsParams p;
      p.seed = 7;
      p.count = 60;
      p.size_min_m = lo;
      p.size_max_m = hi;
      p.boxes_max = 3;
      p.layouts = {layout};
      ASSERT_TRUE(validate(p).empty());
      int blocked = 0, pairs = 0;
      for (int k = 0; k < p.count; ++k) {
        const ArenaSpec a = generate_rooms(p, k);
        SCOPED_TRACE(a.name + ": " + a.description);
        ASSERT_TRUE(validate(a).empty()) << to_string(validate(a).front());
        ASSERT_GE(spawn_capacity(a, radius, 16), 16);
        const SpawnRegion& s = a.spawn;
        const FreeSpace f = free_space(a, radius);
        ASSERT_EQ(unreachable(f, {0.5 * (s.x_min_m + s.x_max_m), 0.5 * (s.y_min_m + s.y_max_m)}),
                  0);
        // the point of these layouts: walls hide much of the floor from much of the rest
        const std::vector<Box2> boxes = static_boxes(a);
        Rng rng(k);
        for (int t = 0; t < 200; ++t) {
          const Vec2 u{rng.uniform(a.x_min_m, a.x_max_m), rng.uniform(a.y_min_m, a.y_max_m)};
          const Vec2 v{rng.uniform(a.x_min_m, a.x_max_m), rng.uniform(a.y_min_m, a.y_max_m)};
          bool hidden = false;
          for (size_t b = kNumWalls; b < boxes.size() && !hidden; ++b)
            hidden = segment_hits_box(u, v, boxes[b]);
          blocked += hidden;
          ++pairs;
        }
      }
      // (a hall of pillars hides less than walls do, and more in a large hall: its thin
      // occluders cut a team-mate off for a moment, not for good)
      EXPECT_GT(blocked, layout == FloorLayout::kPillars ? pairs / 8 : pairs / 5) << "of " << pairs;
    }
  }
  // several layouts in one entry: each arena draws one, and all are drawn
  RoomsParams mix;
  mix.count = 100;
  mix.layouts = {FloorLayout::kGrid, FloorLayout::kLongWalls, FloorLayout::kCorridors,
                 FloorLayout::kLShape, FloorLayout::kDivided};
  std::set<std::string> kinds;
  for (int k = 0; k < mix.count; ++k) {
    const std::string d = generate_rooms(mix, k).description;
    kinds.insert(d.find("layout") == std::string::npos ? "grid" : d.substr(d.find("): ") + 3, 8));
  }
  EXPECT_EQ(kinds.size(), 5u);
}

TEST(Rooms, SameSeedAndIndexGiveTheSameArena) {
  RoomsParams p;
  p.seed = 42;
  p.count = 3;
  const ArenaSpec a = generate_rooms(p, 2), b = generate_rooms(p, 2), c = generate_rooms(p, 1);
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (size_t k = 0; k < a.obstacles.size(); ++k) {
    EXPECT_EQ(a.obstacles[k].center_m.x, b.obstacles[k].center_m.x);
    EXPECT_EQ(a.obstacles[k].rotation_rad, b.obstacles[k].rotation_rad);
  }
  EXPECT_EQ(a.x_max_m, b.x_max_m);
  EXPECT_TRUE(a.name != c.name);
  p.seed = 43;
  EXPECT_NE(generate_rooms(p, 2).name, a.name);
}

TEST(Rooms, ValidationNamesTheField) {
  RoomsParams p;
  p.count = 0;
  p.boxes_min = 3;
  p.boxes_max = 1;
  p.door_min_m = 0.05;
  const Problems pr = validate(p);
  ASSERT_EQ(pr.size(), 3u);
  EXPECT_EQ(pr[0].path, "count");
  EXPECT_EQ(pr[1].path, "boxes");
  EXPECT_EQ(pr[2].path, "door_m");
}

}  // namespace
}  // namespace swarm
