// What a controller sees and returns, the controller interface with the built-in controllers,
// the map inputs and the connectivity layer.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "swarm/base.h"
#include "swarm/epuck.h"
#include "swarm/geometry.h"
#include "swarm/rng.h"

namespace swarm {

// ---------------------------------------------------------------------------------------------
// What a controller sees each control step, and what it returns.

class SharedMapper;

// What the swarm shares beyond one robot's sensors: the shared map as it stood at the start of
// the control step (the mapper writes after the step), read-only, and the swarm's size (a
// parameter every robot is given). Nothing of a team-mate reaches a controller but its R&B
// messages, so the control stage does not depend on robot order.
struct SwarmView {
  const SharedMapper* map = nullptr;  // null when the trial builds no map
  int robots = 0;
};

// One message received over Range & Bearing from a team-mate in range and in line of sight.
struct RabMessage {
  int sender = 0;            // robot index of the emitter
  double range_m = 0.0;      // noisy centre-to-centre distance
  double bearing_rad = 0.0;  // noisy direction of the sender in the receiver's frame, [-pi, pi)
  // what the sender's controller broadcast after its last control step (Controller::broadcast;
  // 0 before its first): 64 bits, as a real board's message carries a few bytes. The low 32
  // are the connectivity layer's (kLayerPayloadBits), the high 32 the controller's own.
  uint64_t payload = 0;
};
constexpr uint64_t kLayerPayloadBits = 0xFFFFFFFFull;

struct SensorFrame {
  int robot = 0;
  int64_t step = 0;                     // the control step this frame is sensed at
  std::array<double, kNumIr> ir_raw{};  // ps0..ps7, raw 0..4095 (controller input = raw / 4095)
  std::vector<RabMessage> rab;          // sorted by sender; empty when R&B is off
  // where the robot believes it is (its localisation's pose: the truth under ground_truth), with
  // (cos yaw, sin yaw): what the map inputs and the planners place the robot by
  Pose2 pose;
  Vec2 heading{1.0, 0.0};
  const SwarmView* swarm = nullptr;  // set by the simulation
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

// ---------------------------------------------------------------------------------------------
// The controller interface and the built-in controllers (tests, baselines).
//
// A controller sees only its robot's SensorFrame (its IR, its R&B messages, its believed pose and
// the shared map as it stood at the step's start) and returns wheel speeds; what it tells its
// team-mates goes in its R&B payload (broadcast()), heard the next step. One instance per robot;
// instances hold no shared or static state, so any number run at once on any threads.

class Controller {
 public:
  virtual ~Controller() = default;
  virtual WheelCommand act(const SensorFrame& frame) = 0;
  // The data this robot's R&B board sends with its next message (after act(); team-mates that
  // hear it next step read it as RabMessage::payload). Most controllers send nothing.
  virtual uint64_t broadcast() const { return 0; }
  // A copy with this controller's memory (for a simulation's snapshot): stepped on the same
  // frames, the copy gives the same commands and broadcasts as the original would.
  virtual std::unique_ptr<Controller> clone() const = 0;
};

// An owned controller that copies by clone(): a value, so that what holds controllers (a
// simulation's state, a layer over its inner controller) copies as plain data does.
class ControllerPtr {
 public:
  ControllerPtr() = default;
  ControllerPtr(std::unique_ptr<Controller> c) : p_(std::move(c)) {}  // NOLINT: a conversion
  ControllerPtr(const ControllerPtr& o) : p_(o.p_ ? o.p_->clone() : nullptr) {}
  ControllerPtr& operator=(const ControllerPtr& o) {
    if (this != &o) p_ = o.p_ ? o.p_->clone() : nullptr;
    return *this;
  }
  ControllerPtr(ControllerPtr&&) noexcept = default;
  ControllerPtr& operator=(ControllerPtr&&) noexcept = default;
  Controller& operator*() const { return *p_; }
  Controller* operator->() const { return p_.get(); }
  explicit operator bool() const { return p_ != nullptr; }

 private:
  std::unique_ptr<Controller> p_;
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
  std::unique_ptr<Controller> clone() const override {
    return std::make_unique<ConstantController>(*this);
  }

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
  std::unique_ptr<Controller> clone() const override {
    return std::make_unique<BraitenbergController>(*this);
  }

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
  std::unique_ptr<Controller> clone() const override {
    return std::make_unique<RandomWalkController>(*this);
  }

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
  std::unique_ptr<Controller> clone() const override {
    return std::make_unique<CohesiveController>(*this);
  }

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
// (the frontier planners, frontier.h, are the upper anchor: they plan on the shared map, their
// team-mates' positions and goals from R&B messages; frontier_tethered is the frontier planner
// under the connectivity layer's tether mode)
constexpr const char* kBaselineNames[] = {
    "braitenberg", "random", "cohesive", "frontier", "frontier_connected", "frontier_tethered"};
bool is_baseline(const std::string& name);
// "braitenberg, random, ... or frontier_tethered" (`last` joins the last two), for messages
std::string baseline_names_text(const char* last = " or ");
// The baseline's controllers for a swarm of `robots` with these parameters (null for an unknown
// name).
ControllerFactory baseline_controllers(const std::string& name, const EpuckParams& epuck,
                                       double rab_range_m, int robots, double control_period_s);

// ---------------------------------------------------------------------------------------------
// Map-aware inputs: what a robot reads of the swarm's shared map near its own pose.
//
// Per bearing sector (S sectors, sector 0 centred straight ahead, counter-clockwise, as the R&B
// sectors), the share of still-unknown floor within radius_m: the mean over four sample points
// (at half the radius and at the radius, a quarter of a sector either side of its centre) of
// the unknown share of the map block each lies in (SharedMapper::unknown_share_at, blocks of
// 16 x 16 cells). The map is read as it stood at the start of the control step, from the pose
// the mapper uses. Without a map (a trial that builds none) every input is 0.

struct MapInputsSpec {
  int sectors = 0;        // 0: no map inputs
  double radius_m = 0.3;  // how far around the robot

  static constexpr Range kRadiusRange = closed(0.05, 2);
};

constexpr int kMaxMapSectors = 16;

Problems validate(const MapInputsSpec& spec);

class MapInputs {
 public:
  explicit MapInputs(const MapInputsSpec& spec);
  int count() const { return spec_.sectors; }
  // spec.sectors values into out
  void compute(const SensorFrame& frame, double* out) const;

 private:
  static constexpr int kSamplesPerSector = 4;
  MapInputsSpec spec_;
  std::vector<Vec2> offsets_;  // in the robot's frame, sector by sector
};

// ---------------------------------------------------------------------------------------------
// The connectivity layer: a filter between any controller and its wheels that keeps the swarm's
// communication graph connected (controller.connectivity). It knows only what a real e-puck
// knows: its own wheel commands and IR, and the R&B messages it hears (range, bearing, sender and
// the layer's 32 bits of the sender's payload), never the true poses or the shared map.
//
// Each step the inner controller proposes a command; the layer
// 1. remembers every team-mate it heard within memory_s (its relative position carried along by
//    the robot's own commands, as odometry would: a message lost now and then is not a loss);
// 2. picks the links the swarm needs (the design question, two modes):
//    - tether: a spanning tree rooted at robot 0, kept by what the boards broadcast (the root's
//      step counter, the hop count to the root and the parent's id). Each robot keeps the link to
//      its parent (the team-mate with the freshest counter, then the fewest hops) and to every
//      child (those that name it their parent). A counter that stops advancing for stale_s cuts
//      a subtree off from the root, whatever the hop counts say (no counting to infinity).
//    - k_nearest: the k = ceil((n - 1) / 2) nearest team-mates it remembers (when every robot
//      keeps k within range the graph is connected: two components would each need more than k
//      members), as the cohesive baseline's rule.
// 3. filters the proposed command as little as it can, as a control-barrier function on the
//    link ranges does (Capelli and Sabattini 2020): the asked velocity, (v, 0) in the robot's
//    frame, is projected into one half-plane per needed link (the robot's own speed away from
//    that team-mate at most gain_per_s x (safe range - range) / 2: each end takes half), by
//    cyclic projections that also give a compromise when the swarm is overstretched; the robot
//    then drives the corrected velocity's forward part and turns toward it. It never pushes the
//    robot into an obstacle its front (rear) IR sees faster than the controller did;
// 4. when a needed team-mate falls silent (for up to search_s) or it has lost the swarm (no
//    team-mate heard within memory_s, or, tethered, cut off from the root), it backs along its
//    own recent path (its last retrace_s of commands, reversed: what hid a team-mate behind a
//    wall is undone the way it was done), overshoot_s more once heard again; with that path
//    spent, it heads where it last heard the swarm, avoiding obstacles as the Braitenberg
//    baseline.
// Otherwise the controller drives freely. interventions() counts the steps the command changed.

enum class ConnectivityMode { kNone, kTether, kKNearest };
const char* connectivity_mode_name(ConnectivityMode m);
bool parse_connectivity_mode(const std::string& name, ConnectivityMode& out);

struct ConnectivityParams {
  ConnectivityMode mode = ConnectivityMode::kNone;
  double safe_fraction = 0.85;  // of the R&B range: a needed link is kept within it
  double gain_per_s = 8.0;      // how fast a needed link may approach the safe range
  double memory_s = 0.2;        // a team-mate not heard for longer is no longer known
  double stale_s = 1.0;         // tether: a root counter not advancing this long means cut off
  double retrace_s = 10.0;      // the length of own path remembered, to back along when lost
  double search_s = 3.0;        // how long it backs along it for a needed team-mate gone silent
  double overshoot_s = 1.0;     // and how much longer once heard again
  double turn_gain = 3.0;       // rad/s of turn per rad of bearing, toward a link beyond safe

  // what validate() accepts (the job file's schema and docs state the same ranges)
  static constexpr Range kSafeFractionRange = closed(0.1, 0.95);
  static constexpr Range kGainRange = closed(0.1, 100);
  static constexpr Range kMemoryRange = closed(0, 10);
  static constexpr Range kStaleRange = closed(0.1, 10);
  static constexpr Range kRetraceRange = closed(0, 60);
  static constexpr Range kSearchRange = closed(0, 60);
  static constexpr Range kOvershootRange = closed(0, 10);
  static constexpr Range kTurnGainRange = closed(0.1, 100);
};

Problems validate(const ConnectivityParams& p);

// The layer's durations in control steps, as it counts them (the e-puck2 export writes the same).
struct ConnectivitySteps {
  int64_t memory = 0;     // memory_s
  int64_t stale = 1;      // stale_s, at least 1
  int64_t retrace = 0;    // retrace_s: the commands it remembers
  int64_t search = 0;     // search_s
  int64_t overshoot = 0;  // overshoot_s
};
ConnectivitySteps connectivity_steps(const ConnectivityParams& p, double control_period_s);

class ConnectivityLayer final : public Controller {
 public:
  ConnectivityLayer(std::unique_ptr<Controller> inner, const ConnectivityParams& params,
                    const EpuckParams& epuck, double rab_range_m, double control_period_s);
  WheelCommand act(const SensorFrame& frame) override;
  uint64_t broadcast() const override;
  std::unique_ptr<Controller> clone() const override;

  int64_t steps() const { return steps_; }
  int64_t interventions() const { return interventions_; }  // steps whose command it changed
  // tether: the hops to the root as this robot knows them (kLostHops when cut off), its parent
  int hops() const { return hops_; }
  int parent() const { return parent_; }
  const Controller& inner() const { return *inner_; }

  static constexpr int kLostHops = 254;

 private:
  struct Mate {
    int64_t heard_step = -1;      // -1: never heard
    double x_m = 0.0, y_m = 0.0;  // where it was, in this robot's frame now
    uint32_t payload = 0;
  };
  struct Link {
    int mate;
    double range_m, bearing_rad;
  };
  void remember(const SensorFrame& f);
  bool known(int j, int64_t step) const;
  bool tether_links(const SensorFrame& f, int robots);
  bool nearest_links(const SensorFrame& f, int robots);
  WheelCommand filter(const WheelCommand& want, const SensorFrame& f) const;  // want if unchanged
  WheelCommand regroup(const SensorFrame& f);
  void moved(const WheelCommand& c);  // carries the remembered team-mates along
  void track_missing(int64_t step);

  ControllerPtr inner_;
  ConnectivityParams p_;
  EpuckParams epuck_;
  double range_m_;
  double dt_s_;
  ConnectivitySteps durations_;  // in control steps
  bool backing_ = false;         // backing along the path for a lost team-mate
  int overshoot_ = 0;            // steps it goes on backing once heard again
  BraitenbergController avoid_;

  std::vector<Mate> mates_;                       // by sender index
  std::vector<Link> links_;                       // this step's needed links
  std::vector<int> needed_;                       // their team-mates
  std::vector<std::pair<int, int64_t>> missing_;  // needed team-mates fallen silent, and when
  std::vector<WheelCommand> path_;  // the commands since the swarm was last lost (a ring)
  size_t path_head_ = 0, path_size_ = 0;
  Vec2 last_swarm_{0.0, 0.0};  // where the swarm was last heard, in this robot's frame
  bool heard_ever_ = false;

  // tether state, broadcast after every step
  uint8_t counter_ = 0;  // the root's step counter, as last heard
  int stale_ = 0;        // steps since it last advanced
  int hops_ = kLostHops;
  int parent_ = -1;

  int64_t steps_ = 0, interventions_ = 0;
};

// `inner`'s controllers under the layer (inner itself when the mode is none).
ControllerFactory with_connectivity(ControllerFactory inner, const ConnectivityParams& params,
                                    const EpuckParams& epuck, double rab_range_m,
                                    double control_period_s);

// The share of robot-steps in which the layers of a finished simulation's controllers changed
// the command (0 without a layer).
class Simulation;
double connectivity_intervention_share(const Simulation& sim);

}  // namespace swarm
