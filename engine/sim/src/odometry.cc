#include "swarm/localisation.h"

#include <cmath>

namespace swarm {

Problems validate(const OdometryParams& p) {
  Problems out;
  using P = OdometryParams;
  check_in(out, "steps_per_turn", p.steps_per_turn, P::kStepsPerTurnRange);
  check_in(out, "wheel_radius_error_sd", p.wheel_radius_error_sd, P::kErrorSdRange);
  check_in(out, "axle_error_sd", p.axle_error_sd, P::kErrorSdRange);
  check_in(out, "slip_sd", p.slip_sd, P::kErrorSdRange);
  return out;
}

Odometry::Odometry(const Pose2& start, const EpuckParams& model, const OdometryParams& params,
                   Rng& errors)
    : p_(params), pose_(start) {
  // (drawn in a fixed order whatever the parameters, so that one robot's errors do not depend
  // on which of them are on)
  const double el = errors.normal(), er = errors.normal(), ea = errors.normal();
  left_radius_m_ = model.wheel_radius_m * (1.0 + p_.wheel_radius_error_sd * el);
  right_radius_m_ = model.wheel_radius_m * (1.0 + p_.wheel_radius_error_sd * er);
  axle_m_ = model.axle_length_m * (1.0 + p_.axle_error_sd * ea);
}

int64_t Odometry::count(double travel_rad, double& fraction) const {
  const double steps = fraction + travel_rad * p_.steps_per_turn / (2.0 * kPi);
  const double whole = std::trunc(steps);  // (toward zero: backwards counts as forwards does)
  fraction = steps - whole;
  return static_cast<int64_t>(whole);
}

void Odometry::step(double left_rad, double right_rad, Rng& slip) {
  // the turn counted: the one that moved the robot, off by this step's slip
  const double sl = slip.normal(), sr = slip.normal();
  const int64_t nl = count(left_rad * (1.0 + p_.slip_sd * sl), left_fraction_);
  const int64_t nr = count(right_rad * (1.0 + p_.slip_sd * sr), right_fraction_);
  left_steps_ += nl;
  right_steps_ += nr;
  // the counts integrated with the believed geometry, along the arc (exact for a step of
  // constant curvature)
  const double step_rad = 2.0 * kPi / p_.steps_per_turn;
  const double dl = nl * step_rad * left_radius_m_, dr = nr * step_rad * right_radius_m_;
  last_left_m_ = dl;
  last_right_m_ = dr;
  const double ds = 0.5 * (dl + dr);
  const double dth = (dr - dl) / axle_m_;
  const double chord = std::abs(dth) < 1e-9 ? ds : 2.0 * ds / dth * std::sin(0.5 * dth);
  const double heading = pose_.yaw_rad + 0.5 * dth;
  pose_.x_m += chord * std::cos(heading);
  pose_.y_m += chord * std::sin(heading);
  pose_.yaw_rad = wrap_angle(pose_.yaw_rad + dth);
}

}  // namespace swarm
