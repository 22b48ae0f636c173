// What a Simulation keeps out of its public header: the R&B neighbour grid and the physics'
// per-step scratch (Bullet's world and the ray caster it holds by pointer, declared only).
#pragma once

#include <memory>
#include <vector>

#include "bullet_world.h"
#include "differential_drive.h"
#include "ray_caster.h"
#include "swarm/simulation.h"
#include "uniform_grid.h"

namespace swarm {

struct Simulation::Internals {
  // the grid pays off only with many robots in an arena several ranges across
  static constexpr int kRabGridMinRobots = 24;
  static constexpr int kRabGridMinCells = 16;
  UniformGrid rab_grid;
  // scratch, reused every step
  std::vector<BodyVelocity> velocities;
  std::vector<Contact> first_contacts;
  std::vector<Contact> fallback_contacts;
};

}  // namespace swarm
