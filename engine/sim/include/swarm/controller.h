// The controller interface and the built-in controllers (tests, baselines).
//
// A controller sees only its robot's SensorFrame and returns wheel speeds. The frame's SwarmView
// shows what the swarm shares (the map, every pose, announced goals): the evolved network reads
// only its map inputs there, the frontier planners all of it. One instance per robot; instances
// hold no shared or static state, so many run at once on many threads.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "swarm/epuck.h"
#include "swarm/rng.h"
#include "swarm/sensor_frame.h"

namespace swarm {

class Controller {
 public:
  virtual ~Controller() = default;
  virtual WheelCommand act(const SensorFrame& frame) = 0;
  // The data this robot's R&B board sends with its next message (after act(); team-mates that
  // hear it next step read it as RabMessage::payload). Most controllers send nothing.
  virtual uint32_t broadcast() const { return 0; }
};

// The strongest of the four front sensors (ps0, ps1, ps6, ps7): what every obstacle avoidance
// here turns on.
inline double front_raw(const std::array<double, kNumIr>& ir) {
  return std::max({ir[0], ir[1], ir[6], ir[7]});
}

// Makes the controller of one robot. `seed` is derived from (simulation seed, robot index).
using ControllerFactory = std::function<std::unique_ptr<Controller>(int robot, uint64_t seed)>;

// Fixed wheel speeds, whatever the sensors say.
class ConstantController final : public Controller {
 public:
  explicit ConstantController(WheelCommand command) : command_(command) {}
  WheelCommand act(const SensorFrame&) override { return command_; }

 private:
  WheelCommand command_;
};

struct BraitenbergParams {
  double base_speed_fraction = 0.8;   // of the maximum wheel speed, when the way is clear
  double turn_threshold_raw = 300.0;  // front reading (ps0, ps1, ps6, ps7) that triggers a turn
  double steer_gain = 0.6;            // side-sensor steering while driving, fraction of max speed
};

// Obstacle avoidance: drives at 0.8 x max speed, steers away from side readings, and turns in
// place (away from the nearer side, keeping that direction until the front is clear) near
// obstacles.
class BraitenbergController final : public Controller {
 public:
  BraitenbergController(const EpuckParams& epuck, BraitenbergParams params = {})
      : max_rad_s_(epuck.max_wheel_speed_rad_s), p_(params) {}
  WheelCommand act(const SensorFrame& frame) override;

 private:
  double max_rad_s_;
  BraitenbergParams p_;
  int turning_ = 0;  // 0 straight, +1 turning left (counter-clockwise), -1 turning right
};

struct RandomWalkParams {
  double speed_fraction = 0.8;         // forward speed, fraction of max
  double mean_straight_s = 3.0;        // mean of the exponential straight-run duration
  double max_turn_s = 1.0;             // turn in place for U[0.1, max] s in a random direction
  double avoid_threshold_raw = 300.0;  // front reading that starts a turn early
};

// Random walk: straight runs of random length separated by turns of random angle. Turns also
// start when an obstacle is ahead. Its randomness comes from the seed it is built with.
class RandomWalkController final : public Controller {
 public:
  RandomWalkController(const EpuckParams& epuck, uint64_t seed, double control_period_s,
                       RandomWalkParams params = {});
  WheelCommand act(const SensorFrame& frame) override;

 private:
  void start_straight();
  void start_turn(int direction);

  double max_rad_s_;
  double dt_s_;
  RandomWalkParams p_;
  Rng rng_;
  int steps_left_ = 0;
  int turn_direction_ = 0;  // 0 while going straight
};

struct CohesiveParams {
  BraitenbergParams avoid;             // obstacle avoidance, as the Braitenberg baseline
  double weak_fraction = 0.7;          // of the R&B range: a link beyond it is weak
  double return_speed_fraction = 0.5;  // forward speed while steering back, fraction of max
  double steer_gain = 0.8;             // wheel difference at full steering, fraction of max
  double steer_full_rad = kPi / 2;     // a bearing this far off gives full steering
};

// The hand-written explorer that stays connected: Braitenberg obstacle avoidance, plus R&B
// cohesion. Each robot keeps at least k = ceil((n - 1) / 2) team-mates within weak_fraction x
// the R&B range (n robots): when every robot hears k or more, the comm graph is connected (two
// components would each need more than k members). With fewer heard, or the k-th nearest
// farther than that, it steers toward the centroid of those it hears, or, hearing none, toward
// where it last heard them (that bearing turned by its own rotation since, from its wheel
// commands). Otherwise it explores as Braitenberg does. Obstacles always come first.
class CohesiveController final : public Controller {
 public:
  CohesiveController(const EpuckParams& epuck, double rab_range_m, int robots,
                     double control_period_s, CohesiveParams params = {});
  WheelCommand act(const SensorFrame& frame) override;

 private:
  WheelCommand steer_to(double bearing_rad) const;
  void turned(const WheelCommand& c);

  EpuckParams epuck_;
  double range_m_;
  int needed_;  // k
  double dt_s_;
  CohesiveParams p_;
  BraitenbergController avoid_;
  bool heard_ever_ = false;
  double last_bearing_rad_ = 0.0;  // of the team-mates' centroid, in the robot's frame
  std::vector<double> ranges_;     // scratch
};

// Factories for the built-in controllers, one instance per robot.
ControllerFactory constant_controllers(WheelCommand command);
ControllerFactory braitenberg_controllers(const EpuckParams& epuck, BraitenbergParams params = {});
ControllerFactory random_walk_controllers(const EpuckParams& epuck, double control_period_s,
                                          RandomWalkParams params = {});
ControllerFactory cohesive_controllers(const EpuckParams& epuck, double rab_range_m, int robots,
                                       double control_period_s, CohesiveParams params = {});

// The hand-written baselines every benchmark compares with.
// (the frontier planners, frontier.h, are the upper anchor: they know every pose and the map;
// frontier_tethered is the frontier planner under the connectivity layer's tether mode)
constexpr const char* kBaselineNames[] = {
    "braitenberg", "random", "cohesive", "frontier", "frontier_connected", "frontier_tethered"};
bool is_baseline(const std::string& name);
// "braitenberg, random, ... or frontier_tethered" (`last` joins the last two), for messages
std::string baseline_names_text(const char* last = " or ");
// The baseline's controllers for a swarm of `robots` with these parameters (null for an unknown
// name).
ControllerFactory baseline_controllers(const std::string& name, const EpuckParams& epuck,
                                       double rab_range_m, int robots, double control_period_s);

}  // namespace swarm
