#pragma once
// Where a swarm starts: random, non-overlapping poses in an arena's spawn region, and how many
// robots that region holds for certain.

#include <cstdint>
#include <vector>

#include "swarm/arena.h"
#include "swarm/geometry.h"
#include "swarm/problem.h"

namespace swarm {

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
