#include "enki/enki_trial.h"

#include <algorithm>
#include <memory>
#include <stdexcept>

#include "enki/enki_workload.h"
#include "enki/enki_world.h"
#include "swarm/base.h"
#include "swarm/epuck.h"

namespace swarm::cli {

bool parse_enki_ir(const std::string& name, EnkiIr& mode) {
  if (name == "distance") {
    mode = EnkiIr::kDistance;
  } else if (name == "value") {
    mode = EnkiIr::kValue;
  } else {
    return false;
  }
  return true;
}

namespace {
constexpr EnumName<EnkiIr> kEnkiIrNames[] = {{EnkiIr::kDistance, "distance"},
                                             {EnkiIr::kValue, "value"}};
}  // namespace

const char* enki_ir_name(EnkiIr mode) {
  return name_of(kEnkiIrNames, mode);
}

#ifndef SWARM_HAVE_ENKI

PhysicsFactory enki_physics(EnkiIr) {
  throw std::runtime_error("this swarmmap was built without Enki (libenki-dev)");
}

#else

PhysicsFactory enki_physics(EnkiIr mode) {
  return [mode](const Simulation& sim) -> std::function<void(Simulation&)> {
    const SimulationSpec& spec = sim.spec();
    auto world = std::make_shared<EnkiWorld>(spec.arena, sim.poses());
    const double wheel_radius_m = spec.epuck.wheel_radius_m;
    const double dt = spec.physics.control_period_s;
    world->step(dt);  // standing still: Enki's sensors read the start poses
    return [world, mode, wheel_radius_m, dt](Simulation& s) {
      s.step_with(
          [&](std::vector<SensorFrame>& frames) {
            for (int r = 0; r < world->robots(); ++r)
              for (int k = 0; k < kNumIr; ++k)
                frames[r].ir_raw[k] = mode == EnkiIr::kDistance
                                          ? ir_response(world->ir_distance_m(r, k)).value
                                          : std::clamp(world->ir_scaled(r, k), 0.0, kIrMaxValue);
          },
          [&](const std::vector<WheelCommand>& commands) {
            for (int i = 0; i < world->robots(); ++i)
              world->set_command(i, commands[i], wheel_radius_m);
            world->step(dt);
            std::vector<Pose2> poses;
            for (int i = 0; i < world->robots(); ++i) poses.push_back(world->pose(i));
            return poses;
          });
    };
  };
}

#endif

}  // namespace swarm::cli
