// The arena: its description, the rooms generator and robot placement.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "swarm/base.h"
#include "swarm/geometry.h"

namespace swarm {

// ---------------------------------------------------------------------------------------------
// Arenas as values: outer walls, box obstacles and a spawn region.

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
// what validate() accepts (the arena file's schema and docs state the same ranges)
constexpr Range kArenaCoordinateRange = closed(-1000, 1000);  // bounds and spawn, each end
constexpr Range kWallThicknessRange = closed(kMinObstacleSide_m, 1);
constexpr Range kObstacleSideRange = closed(kMinObstacleSide_m, kMaxArenaSide_m);

// Every problem in the description, with paths relative to the arena.
Problems validate(const ArenaSpec& arena);

// The solid geometry: the four walls (left, right, bottom, top) then the obstacles in spec order.
// The IR caster, the R&B line of sight and the Bullet world all use exactly these boxes.
std::vector<Box2> static_boxes(const ArenaSpec& arena);

constexpr int kNumWalls = 4;

// ---------------------------------------------------------------------------------------------
// The `rooms` arena generator: random rectangular rooms with doors, and rotated boxes inside,
// valid by construction and reproducible from (seed, index).
//
// An arena W x D is cut into a grid of up to 3 x 3 rooms (0.6 m or more before a jitter of up to
// 15%: each side at least 0.42 m). Every
// wall between two neighbouring rooms either is left out (the rooms merge) or has one door at
// least door_m[0] wide, away from the wall's ends. Boxes keep kBoxClearance_m from every wall
// line, from each other and from the spawn region: more than a robot's diameter, so a box never
// closes a passage and all free floor stays reachable (rectangles less disjoint inner discs are
// connected, and the doors join the rooms). The spawn region is a patch of one room.
//
// Besides that grid of rooms, an entry may draw each arena's layout from a list of
// occlusion-heavy ones (floor_layouts.cc), so that a swarm learns to regroup after a wall splits
// it: long walls (a serpentine of parallel walls, each open at alternate ends), corridors (a
// corridor with rooms on both sides, a door each), an L-shaped floor (a solid block fills one
// corner; a wall with a door may cut a leg) and a divided floor (one wall across the whole
// floor with one door). Every gap is at least door_m[0], so all free floor stays reachable.
// Two more come from real indoor plans whose occlusion is by many small things, not walls: a
// cluttered floor (a lab or a store room: one box per 0.15 m2 or so, as furniture stands) and a
// hall of pillars (a warehouse, a car park or an atrium: square pillars 10-14 cm on a grid 40-50 cm
// apart). Their clearances are the boxes' own, so all free floor stays reachable there too.

enum class FloorLayout { kGrid, kLongWalls, kCorridors, kLShape, kDivided, kCluttered, kPillars };
constexpr FloorLayout kFloorLayouts[] = {
    FloorLayout::kGrid,    FloorLayout::kLongWalls, FloorLayout::kCorridors, FloorLayout::kLShape,
    FloorLayout::kDivided, FloorLayout::kCluttered, FloorLayout::kPillars};
const char* layout_name(FloorLayout l);
bool parse_layout(const std::string& name, FloorLayout& out);

struct RoomsParams {
  uint64_t seed = 1;
  int count = 1;            // arenas this entry makes: index 0..count-1
  double size_min_m = 1.2;  // width and depth each uniform in [min, max]
  double size_max_m = 2.4;  //   (rounded to 5 cm)
  int boxes_min = 0;        // boxes per room, uniform in [min, max]
  int boxes_max = 2;
  double door_min_m = 0.18;  // door width, uniform in [min, max]
  double door_max_m = 0.30;
  double open_wall_probability = 0.2;  // a wall between two rooms left out
  // each arena's layout, drawn from these (the grid alone draws nothing: older entries keep
  // their arenas)
  std::vector<FloorLayout> layouts{FloorLayout::kGrid};

  // where each [min, max] must lie (what validate() accepts; min <= max is a rule between the two)
  static constexpr Range kSizeRange = closed(0.8, 10);
  static constexpr Range kBoxesRange = closed(0, 6);
  static constexpr Range kDoorRange = closed(0.15, 0.35);
  static constexpr int kMaxLayouts = 16;
};

constexpr double kMinRoomSide_m = 0.5;
constexpr double kBoxClearance_m = 0.16;
constexpr double kInnerWallThickness_m = 0.02;
constexpr int kMaxGeneratedArenas = 200;
constexpr Range kGeneratedCountRange = closed(1, kMaxGeneratedArenas);
constexpr Range kOpenWallProbabilityRange = closed(0, 1);

Problems validate(const RoomsParams& p);

// The index-th arena of the entry (p must be valid, 0 <= index < p.count).
ArenaSpec generate_rooms(const RoomsParams& p, int index);

// ---------------------------------------------------------------------------------------------

// Start poses 1 mm clear of each other and of every wall and obstacle. Each robot is first drawn
// at random (rejection sampling, as before); if the draws jam, the whole swarm is instead drawn
// from the free sites of a hexagonal lattice, so that any swarm of at most
// spawn_capacity(arena, radius_m) robots is placed. Deterministic in (arena, robots, seed).
Result<std::vector<Pose2>> place_robots(const ArenaSpec& arena, int robots, double radius_m,
                                        uint64_t seed);

// The number of robots of radius radius_m the spawn region is guaranteed to hold (the free sites
// of the lattice place_robots falls back on), counted up to at most `limit`. The true packing
// limit may be a little higher; random placement alone may fail below it.
int spawn_capacity(const ArenaSpec& arena, double radius_m, int limit = 1 << 30);

// "robots" problem when `robots` exceed spawn_capacity, naming the arena and the most that fit.
Problems validate_placement(const ArenaSpec& arena, int robots, double radius_m);

}  // namespace swarm
