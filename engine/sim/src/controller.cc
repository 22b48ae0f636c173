#include "swarm/controller.h"

#include "frontier.h"

#include <algorithm>
#include <cmath>

namespace swarm {

WheelCommand BraitenbergController::act(const SensorFrame& f) {
  const auto& ir = f.ir_raw;
  // right side: ps0, ps1, ps2; left side: ps5, ps6, ps7
  const double front = front_raw(ir);
  const double right = ir[0] + ir[1] + 0.5 * ir[2];
  const double left = ir[7] + ir[6] + 0.5 * ir[5];
  if (front > p_.turn_threshold_raw) {
    // keep the turn direction once chosen, so that a robot facing a corner does not dither
    if (turning_ == 0) turning_ = left > right ? -1 : +1;
    const double w = max_rad_s_ * turning_;
    return {-w, w};
  }
  turning_ = 0;
  const double base = p_.base_speed_fraction * max_rad_s_;
  // steer away from the side that reads more; readings are normalised to [0, 1]
  const double steer = p_.steer_gain * max_rad_s_ * (left - right) / (2.5 * kIrMaxValue);
  const double l = std::clamp(base + steer, -max_rad_s_, max_rad_s_);
  const double r = std::clamp(base - steer, -max_rad_s_, max_rad_s_);
  return {l, r};
}

RandomWalkController::RandomWalkController(const EpuckParams& epuck, uint64_t seed,
                                           double control_period_s, RandomWalkParams params)
    : max_rad_s_(epuck.max_wheel_speed_rad_s), dt_s_(control_period_s), p_(params), rng_(seed) {
  start_straight();
}

void RandomWalkController::start_straight() {
  turn_direction_ = 0;
  // exponential duration by inversion; 1 - u lies in (0, 1]
  const double t_s = -p_.mean_straight_s * std::log(1.0 - rng_.uniform01());
  steps_left_ = std::max(1, static_cast<int>(std::lround(t_s / dt_s_)));
}

void RandomWalkController::start_turn(int direction) {
  turn_direction_ = direction;
  const double t_s = rng_.uniform(0.1, std::max(0.1, p_.max_turn_s));
  steps_left_ = std::max(1, static_cast<int>(std::lround(t_s / dt_s_)));
}

WheelCommand RandomWalkController::act(const SensorFrame& f) {
  const auto& ir = f.ir_raw;
  const double front = front_raw(ir);
  if (turn_direction_ == 0 && front > p_.avoid_threshold_raw) {
    start_turn(ir[0] + ir[1] > ir[6] + ir[7] ? +1 : -1);
  } else if (steps_left_ <= 0) {
    if (turn_direction_ == 0)
      start_turn(rng_.bernoulli(0.5) ? +1 : -1);
    else
      start_straight();
  }
  --steps_left_;
  if (turn_direction_ != 0) {
    const double w = max_rad_s_ * turn_direction_;
    return {-w, w};
  }
  const double v = p_.speed_fraction * max_rad_s_;
  return {v, v};
}

CohesiveController::CohesiveController(const EpuckParams& epuck, double rab_range_m, int robots,
                                       double control_period_s, CohesiveParams params)
    : epuck_(epuck),
      range_m_(rab_range_m),
      needed_(robots / 2),  // ceil((n - 1) / 2)
      dt_s_(control_period_s),
      p_(params),
      avoid_(epuck, params.avoid) {}

WheelCommand CohesiveController::steer_to(double bearing_rad) const {
  const double max = epuck_.max_wheel_speed_rad_s;
  const double turn = std::clamp(bearing_rad / p_.steer_full_rad, -1.0, 1.0);
  const double v = p_.return_speed_fraction;
  // a positive bearing is to the left: the right wheel runs faster
  return {max * std::clamp(v - p_.steer_gain * turn, -1.0, 1.0),
          max * std::clamp(v + p_.steer_gain * turn, -1.0, 1.0)};
}

void CohesiveController::turned(const WheelCommand& c) {
  // the robot's own rotation this step turns the remembered bearing the other way
  const double yaw_rate =
      (c.right_rad_s - c.left_rad_s) * epuck_.wheel_radius_m / epuck_.axle_length_m;
  last_bearing_rad_ = std::remainder(last_bearing_rad_ - yaw_rate * dt_s_, 2.0 * kPi);
}

WheelCommand CohesiveController::act(const SensorFrame& f) {
  const WheelCommand avoid = avoid_.act(f);  // (keeps its turn state up to date)
  const bool clear = front_raw(f.ir_raw) <= p_.avoid.turn_threshold_raw;
  WheelCommand out = avoid;
  if (!f.rab.empty()) {
    double cx = 0.0, cy = 0.0;
    ranges_.clear();
    for (const RabMessage& m : f.rab) {
      ranges_.push_back(m.range_m);
      cx += m.range_m * std::cos(m.bearing_rad);
      cy += m.range_m * std::sin(m.bearing_rad);
    }
    heard_ever_ = true;
    last_bearing_rad_ = std::atan2(cy, cx);
    bool weak = static_cast<int>(ranges_.size()) < needed_;
    if (!weak && needed_ > 0) {
      std::nth_element(ranges_.begin(), ranges_.begin() + (needed_ - 1), ranges_.end());
      weak = ranges_[needed_ - 1] > p_.weak_fraction * range_m_;
    }
    if (clear && weak) out = steer_to(last_bearing_rad_);
  } else if (heard_ever_ && clear && needed_ > 0) {
    out = steer_to(last_bearing_rad_);
  }
  turned(out);
  return out;
}

ControllerFactory constant_controllers(WheelCommand command) {
  return [command](int, uint64_t) { return std::make_unique<ConstantController>(command); };
}

ControllerFactory braitenberg_controllers(const EpuckParams& epuck, BraitenbergParams params) {
  return [epuck, params](int, uint64_t) {
    return std::make_unique<BraitenbergController>(epuck, params);
  };
}

ControllerFactory random_walk_controllers(const EpuckParams& epuck, double control_period_s,
                                          RandomWalkParams params) {
  return [epuck, control_period_s, params](int, uint64_t seed) {
    return std::make_unique<RandomWalkController>(epuck, seed, control_period_s, params);
  };
}

ControllerFactory cohesive_controllers(const EpuckParams& epuck, double rab_range_m, int robots,
                                       double control_period_s, CohesiveParams params) {
  return [=](int, uint64_t) {
    return std::make_unique<CohesiveController>(epuck, rab_range_m, robots, control_period_s,
                                                params);
  };
}

bool is_baseline(const std::string& name) {
  for (const char* b : kBaselineNames)
    if (name == b) return true;
  return false;
}

std::string baseline_names_text(const char* last) {
  std::string out;
  const size_t n = std::size(kBaselineNames);
  for (size_t k = 0; k < n; ++k) {
    if (k > 0) out += k + 1 == n ? last : ", ";
    out += kBaselineNames[k];
  }
  return out;
}

ControllerFactory baseline_controllers(const std::string& name, const EpuckParams& epuck,
                                       double rab_range_m, int robots, double control_period_s) {
  if (name == "braitenberg") return braitenberg_controllers(epuck);
  if (name == "random") return random_walk_controllers(epuck, control_period_s);
  if (name == "cohesive") return cohesive_controllers(epuck, rab_range_m, robots, control_period_s);
  if (name == "frontier") return frontier_controllers(epuck, rab_range_m, control_period_s, false);
  if (name == "frontier_connected")
    return frontier_controllers(epuck, rab_range_m, control_period_s, true);
  if (name == "frontier_tethered") {
    ConnectivityParams tether;
    tether.mode = ConnectivityMode::kTether;
    return with_connectivity(frontier_controllers(epuck, rab_range_m, control_period_s, false),
                             tether, epuck, rab_range_m, control_period_s);
  }
  return nullptr;
}

}  // namespace swarm
