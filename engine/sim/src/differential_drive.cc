#include "differential_drive.h"

#include <cmath>

namespace swarm {

Pose2 integrate_pose(const Pose2& p, const BodyVelocity& v, double dt_s) {
  Vec2 heading{std::cos(p.yaw_rad), std::sin(p.yaw_rad)};
  return integrate_pose(p, heading, v, dt_s);
}

Pose2 integrate_pose(const Pose2& p, Vec2& heading, const BodyVelocity& v, double dt_s) {
  const double dtheta = v.yaw_rate_rad_s * dt_s;
  const double c0 = heading.x;
  const double s0 = heading.y;
  double dx, dy;
  if (std::abs(dtheta) < 1e-9) {
    // straight line (second-order term keeps the error at O(dtheta^2) * distance)
    const double d = v.forward_m_s * dt_s;
    dx = d * (c0 - 0.5 * dtheta * s0);
    dy = d * (s0 + 0.5 * dtheta * c0);
    if (dtheta != 0.0) heading = {c0 - dtheta * s0, s0 + dtheta * c0};  // error O(dtheta^2)
  } else {
    const double r = v.forward_m_s / v.yaw_rate_rad_s;
    const double c1 = std::cos(p.yaw_rad + dtheta);
    const double s1 = std::sin(p.yaw_rad + dtheta);
    dx = r * (s1 - s0);
    dy = -r * (c1 - c0);
    heading = {c1, s1};
  }
  return {p.x_m + dx, p.y_m + dy, wrap_angle(p.yaw_rad + dtheta)};
}

}  // namespace swarm
