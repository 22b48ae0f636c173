// Helpers shared by the engine tests: small arenas and specs built in code.
#pragma once

#include <cmath>
#include <vector>

#include "swarm/arena.h"
#include "swarm/simulation.h"

namespace swarm::testing {

// An empty square room [-half, half]^2 with the spawn region covering it.
inline ArenaSpec open_room(double half_m = 1.0) {
  ArenaSpec a;
  a.name = "test_room";
  a.x_min_m = -half_m;
  a.x_max_m = half_m;
  a.y_min_m = -half_m;
  a.y_max_m = half_m;
  a.spawn = {-half_m, half_m, -half_m, half_m, -kPi, kPi};
  return a;
}

// A spec with explicit start poses and no noise anywhere.
inline SimulationSpec quiet_spec(const ArenaSpec& arena, std::vector<Pose2> poses) {
  SimulationSpec s;
  s.arena = arena;
  s.robots = static_cast<int>(poses.size());
  s.start_poses = std::move(poses);
  s.ir.noise_scale = 0.0;
  s.rab.range_noise_sd_m = 0.0;
  s.rab.bearing_noise_rad = 0.0;
  return s;
}

// Deepest overlap between robots and between robots and boxes, computed from exact geometry
// (independent of Bullet).
inline double max_exact_overlap(const Simulation& sim) {
  const double r = sim.spec().epuck.body_radius_m;
  const auto& p = sim.poses();
  double worst = 0.0;
  for (size_t i = 0; i < p.size(); ++i) {
    for (size_t j = i + 1; j < p.size(); ++j)
      worst = std::max(worst, 2.0 * r - length(p[i].position() - p[j].position()));
    for (const Box2& b : sim.static_geometry())
      worst = std::max(worst, r - point_box_distance(p[i].position(), b));
  }
  return worst;
}

}  // namespace swarm::testing
