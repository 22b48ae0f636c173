// The comparison workload run in Enki (Debian's libenki-dev, found at build time): the same
// arena (cm), start poses and Braitenberg law as ours, Enki's IR-only e-puck, world.step(0.1, 1).
// Used by `swarmmap bench --compare enki`; absent Enki, enki_available() is false.
#pragma once

#include <cstdint>
#include <vector>

#include "swarm/arena.h"
#include "swarm/geometry.h"

namespace swarm::cli {

bool enki_available();

struct EnkiRun {
  double robot_steps_per_s = 0.0;
  int64_t steps = 0;
  double mean_speed_m_s = 0.0;  // path length per robot and second of simulated time
  int rays_per_robot_step = 0;  // IR rays cast per robot and step (8 sensors x 3 rays)
};

// Runs for at least `seconds` of wall time (or exactly `steps` steps when steps > 0), one thread.
EnkiRun run_enki(const ArenaSpec& arena, const std::vector<Pose2>& start, double seconds,
                 int64_t steps);

}  // namespace swarm::cli
