// Arenas as values: outer walls, box obstacles and a spawn region.
#pragma once

#include <string>
#include <vector>

#include "swarm/geometry.h"
#include "swarm/problem.h"

namespace swarm {

struct ObstacleSpec {
  std::string name;           // optional, for humans
  Vec2 center_m;              // world frame
  Vec2 size_m;                // full width (local x) and depth (local y), each > 0
  double rotation_rad = 0.0;  // counter-clockwise
};

// Where robots are placed at the start of a trial: an axis-aligned rectangle and a yaw range.
struct SpawnRegion {
  double x_min_m = 0.0;
  double x_max_m = 0.0;
  double y_min_m = 0.0;
  double y_max_m = 0.0;
  double yaw_min_rad = -kPi;
  double yaw_max_rad = kPi;
};

struct ArenaSpec {
  std::string name;
  std::string description;
  // interior of the outer walls (the free floor), world frame
  double x_min_m = 0.0;
  double x_max_m = 1.0;
  double y_min_m = 0.0;
  double y_max_m = 1.0;
  double wall_thickness_m = 0.02;  // walls lie outside the interior
  std::vector<ObstacleSpec> obstacles;
  SpawnRegion spawn;
};

// Hard limits on arena descriptions (a bounded input is a safe input).
constexpr double kMaxArenaSide_m = 50.0;
constexpr int kMaxObstacles = 1000;
constexpr double kMinObstacleSide_m = 0.005;

// Every problem in the description, with paths relative to the arena.
Problems validate(const ArenaSpec& arena);

// The solid geometry: the four walls (left, right, bottom, top) then the obstacles in spec order.
// The IR caster, the R&B line of sight and the Bullet world all use exactly these boxes.
std::vector<Box2> static_boxes(const ArenaSpec& arena);

constexpr int kNumWalls = 4;

}  // namespace swarm
