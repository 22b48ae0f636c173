// What a controller sees each control step, and what it returns.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "swarm/epuck.h"
#include "swarm/geometry.h"

namespace swarm {

class SharedMapper;

// What the swarm shares beyond one robot's sensors, as the mapper knows it: every robot's pose
// (the poses the frames are sensed at, which the mapper uses) and the shared map as it stood at
// the start of the control step (the mapper writes after the step). Read-only for controllers.
struct SwarmView {
  const std::vector<Pose2>* poses = nullptr;    // one per robot
  const std::vector<Vec2>* headings = nullptr;  // (cos yaw, sin yaw) of those poses
  const SharedMapper* map = nullptr;            // null when the trial builds no map
  // each robot's announced goal (NaN when it has none): what multi-robot planners share over
  // the network so that two robots do not take the same frontier. Robot i's controller writes
  // slot i only; controllers act in robot order, so robot i sees this step's goals of robots
  // before it and last step's of those after it.
  std::vector<Vec2>* goals = nullptr;
  int robots() const { return poses ? static_cast<int>(poses->size()) : 0; }
};

// One message received over Range & Bearing from a team-mate in range and in line of sight.
struct RabMessage {
  int sender = 0;            // robot index of the emitter
  double range_m = 0.0;      // noisy centre-to-centre distance
  double bearing_rad = 0.0;  // noisy direction of the sender in the receiver's frame, [-pi, pi)
  // what the sender's controller broadcast after its last control step (Controller::broadcast;
  // 0 before its first): 32 bits of data, as a real board's message carries a few bytes
  uint32_t payload = 0;
};

struct SensorFrame {
  int robot = 0;
  int64_t step = 0;                     // the control step this frame is sensed at
  std::array<double, kNumIr> ir_raw{};  // ps0..ps7, raw 0..4095 (controller input = raw / 4095)
  std::vector<RabMessage> rab;          // sorted by sender; empty when R&B is off
  const SwarmView* swarm = nullptr;     // set by the simulation
};

struct WheelCommand {
  double left_rad_s = 0.0;
  double right_rad_s = 0.0;
  bool operator==(const WheelCommand& o) const {
    return left_rad_s == o.left_rad_s && right_rad_s == o.right_rad_s;
  }
};

// Ground truth behind one IR reading (for mapping and tests; controllers never see it).
struct IrHit {
  enum Kind : uint8_t { kNone = 0, kStatic = 1, kRobot = 2 };
  double distance_m = 0.0;  // from the sensor; the ray length when nothing is hit
  Kind kind = kNone;
  int id = -1;  // static box index (walls first) or robot index
};

}  // namespace swarm
