#include "enki/enki_workload.h"

#include <stdexcept>

#ifdef SWARM_HAVE_ENKI
#include <cmath>
#include <memory>

#include "enki/enki_world.h"
#include "enki/timed_steps.h"
#include "swarm/controller.h"
#include "swarm/epuck.h"
#endif

namespace swarm::cli {

#ifndef SWARM_HAVE_ENKI

bool enki_available() {
  return false;
}

EnkiRun run_enki(const ArenaSpec&, const std::vector<Pose2>&, double, int64_t) {
  throw std::runtime_error("this swarmmap was built without Enki (libenki-dev)");
}

#else

bool enki_available() {
  return true;
}

EnkiRun run_enki(const ArenaSpec& arena, const std::vector<Pose2>& start, double seconds,
                 int64_t steps) {
  EnkiWorld world(arena, start);
  std::vector<BraitenbergController> brains(start.size(), BraitenbergController(EpuckParams{}));
  std::vector<Pose2> last(start);
  const double wheel_radius_m = EpuckParams{}.wheel_radius_m;
  SensorFrame frame;
  double path_m = 0.0;
  auto step = [&] {
    for (int i = 0; i < world.robots(); ++i) {
      for (int k = 0; k < kNumIr; ++k) frame.ir_raw[k] = world.ir_scaled(i, k);
      world.set_command(i, brains[i].act(frame), wheel_radius_m);
    }
    world.step(0.1);
    for (int i = 0; i < world.robots(); ++i) {
      const Pose2 p = world.pose(i);
      path_m += length(p.position() - last[i].position());
      last[i] = p;
    }
  };
  for (int k = 0; k < 20; ++k) step();  // warm-up, as for ours
  path_m = 0.0;
  const TimedSteps timed = run_timed(seconds, steps, [&](int64_t n) {
    for (int64_t k = 0; k < n; ++k) step();
  });
  const int64_t done = timed.steps;
  const double elapsed = timed.seconds;
  EnkiRun out;
  out.steps = done;
  out.robot_steps_per_s = static_cast<double>(start.size()) * done / elapsed;
  out.mean_speed_m_s = path_m / (static_cast<double>(start.size()) * done * 0.1);
  out.rays_per_robot_step = 8 * 3;
  return out;
}

#endif

}  // namespace swarm::cli
