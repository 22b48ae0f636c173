// Differential-drive kinematics of the e-puck (exact arc integration).
#pragma once

#include "swarm/controller.h"
#include "swarm/epuck.h"
#include "swarm/geometry.h"

namespace swarm {

struct BodyVelocity {
  double forward_m_s = 0.0;
  double yaw_rate_rad_s = 0.0;  // counter-clockwise positive
};

// Wheel angular speeds -> body velocity: v = r (wl + wr) / 2, w = r (wr - wl) / axle.
inline BodyVelocity body_velocity(const WheelCommand& wheels, const EpuckParams& e) {
  return {0.5 * e.wheel_radius_m * (wheels.left_rad_s + wheels.right_rad_s),
          e.wheel_radius_m * (wheels.right_rad_s - wheels.left_rad_s) / e.axle_length_m};
}

// The pose after driving with constant body velocity for dt_s, along the exact arc.
Pose2 integrate_pose(const Pose2& pose, const BodyVelocity& v, double dt_s);

// Same, with the heading (cos yaw, sin yaw) carried along so that straight motion needs no
// trigonometry and turning needs one sincos. `heading` is read and updated.
Pose2 integrate_pose(const Pose2& pose, Vec2& heading, const BodyVelocity& v, double dt_s);

}  // namespace swarm
