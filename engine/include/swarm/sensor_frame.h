// What a controller sees each control step, and what it returns.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "swarm/epuck.h"

namespace swarm {

// One message received over Range & Bearing from a team-mate in range and in line of sight.
struct RabMessage {
  int sender = 0;            // robot index of the emitter
  double range_m = 0.0;      // noisy centre-to-centre distance
  double bearing_rad = 0.0;  // noisy direction of the sender in the receiver's frame, [-pi, pi)
};

struct SensorFrame {
  int robot = 0;
  int64_t step = 0;                     // the control step this frame is sensed at
  std::array<double, kNumIr> ir_raw{};  // ps0..ps7, raw 0..4095 (controller input = raw / 4095)
  std::vector<RabMessage> rab;          // sorted by sender; empty when R&B is off
};

struct WheelCommand {
  double left_rad_s = 0.0;
  double right_rad_s = 0.0;
  bool operator==(const WheelCommand& o) const {
    return left_rad_s == o.left_rad_s && right_rad_s == o.right_rad_s;
  }
};

}  // namespace swarm
