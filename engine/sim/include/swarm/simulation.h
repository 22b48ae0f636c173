// A swarm of e-pucks in an arena: built from a SimulationSpec and a seed, then only stepped.
//
// Reset = rebuild: build a fresh Simulation for every trial, in a SimulationModel that the
// trials of one arena share. The tick order (sense -> control -> actuate -> physics ->
// observers) lives in Simulation::tick().
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "swarm/arena.h"
#include "swarm/base.h"
#include "swarm/controller.h"
#include "swarm/epuck.h"
#include "swarm/geometry.h"
#include "swarm/localisation.h"

namespace swarm {

struct IrParams {
  double range_m = kIrRange_m;  // ray length from the sensor; the table ends at 0.07 m
  double noise_scale = 1.0;     // multiplies the table's relative noise; 0 turns noise off
  double gain = 1.0;            // multiplies every reading (a sensor reading high or low)
  IrTable table;                // distance -> reading; empty: Webots' (a robot model's re-fit)

  // what validate() accepts (the job file's schema and docs state the same ranges)
  static constexpr Range kRangeRange = left_open(0, 0.5);
  static constexpr Range kNoiseScaleRange = closed(0, 10);
  static constexpr Range kGainRange = closed(0.1, 10);
};

struct RabParams {
  bool enabled = false;
  double range_m = 0.8;            // maximum centre-to-centre range (hardware about 0.8 m)
  double range_noise_sd_m = 0.02;  // Gaussian, added to the true range
  // the board's range against the true one (a robot model's calibration): offset + scale x true
  double range_scale = 1.0;
  double range_offset_m = 0.0;
  double bearing_noise_rad = 0.15;  // uniform in [-b, b], as in the report's simulator
  double loss_probability = 0.0;    // each message independently lost
  bool occlusion = true;            // walls and obstacles block the line of sight

  static constexpr Range kRangeRange = left_open(0, 100);
  static constexpr Range kRangeNoiseRange = closed(0, 10);
  static constexpr Range kRangeScaleRange = closed(0.5, 2);
  static constexpr Range kRangeOffsetRange = closed(-0.5, 0.5);
  static constexpr Range kBearingNoiseRange = closed(0, kPi, "[0, pi]");
  static constexpr Range kLossProbabilityRange = closed(0, 1);
};

struct MotorParams {
  // Each wheel command is multiplied by U[1 - n, 1 + n) (Enki uses 0.05), then clipped.
  double wheel_noise_fraction = 0.0;
  double wheel_gain = 1.0;  // multiplies every wheel command (a wheel a little larger or smaller)

  // (a noise of 1 could stop a wheel dead or double it: below 1, and by a margin)
  static constexpr Range kWheelNoiseRange = closed(0, 0.999);
  static constexpr Range kWheelGainRange = closed(0.1, 10);
};

struct PhysicsOptions {
  double control_period_s = 0.1;      // one control step (10 Hz)
  double contact_tolerance_m = 2e-4;  // deepest overlap left after a step
  // cap on contact detection passes per substep; a jam that needs more has its robots stalled
  int max_projection_iterations = 256;
  // a substep moves a robot by at most this fraction of its radius, so nothing tunnels
  double max_substep_travel_fraction = 0.5;

  static constexpr Range kControlPeriodRange = left_open(0, 1);
  static constexpr Range kContactToleranceRange = closed(1e-6, 0.01);
  static constexpr Range kProjectionIterationsRange = closed(1, 1000);
  static constexpr Range kSubstepTravelRange = left_open(0, 1);
};

struct SimulationSpec {
  ArenaSpec arena;
  int robots = 4;
  EpuckParams epuck;
  IrParams ir;
  RabParams rab;
  MotorParams motors;
  PhysicsOptions physics;
  // where the robots believe they are (what the mapper and the frames' poses use); ground truth by
  // default
  LocalisationParams localisation;
  // explicit start poses (one per robot); empty = random, non-overlapping, in the spawn region
  std::vector<Pose2> start_poses;
  uint64_t seed = 0;
};

constexpr int kMaxRobots = 1000;
constexpr Range kRobotsRange = closed(1, kMaxRobots);  // a swarm's size

// Every problem in the spec (arena included, with an "arena." prefix).
Problems validate(const SimulationSpec& spec);

// Numerical health of the run; a trial with failed() should be discarded, not trusted.
struct StepHealth {
  int64_t invalid_commands = 0;     // NaN or infinite wheel commands (replaced by 0)
  int64_t unresolved_contacts = 0;  // substeps that hit the projection pass cap (dense jams)
  int64_t stalled_robots = 0;       // robot-substeps kept in place to resolve such a jam
  int64_t escaped_robots = 0;       // robot centres found outside the arena bounds
  double max_penetration_m = 0.0;   // deepest overlap left after any substep
  int max_projection_passes = 0;    // most contact detection passes one substep needed
  int64_t projection_passes = 0;    // contact detection passes in all (one per substep at best)
  bool failed() const { return invalid_commands > 0 || escaped_robots > 0; }
};

struct RobotStats {
  double distance_m = 0.0;    // path length actually travelled
  int64_t collisions = 0;     // contacts begun (with a wall, an obstacle or a robot)
  int64_t contact_steps = 0;  // control steps with at least one contact
};

// Everything a simulation changes as it steps, in arrays over robots: what a snapshot copies
// (Simulation::snapshot) and a simulation of the same spec resumes from (Simulation::restore).
// Copying it copies the controllers with their memory; state_hash() hashes every array.
struct SimulationState {
  int64_t step = 0;                 // control steps done
  std::vector<Pose2> poses;         // after the last step
  std::vector<Vec2> headings;       // (cos yaw, sin yaw), carried by the integrator
  std::vector<Pose2> sensed_poses;  // the poses the last frames were sensed at
  std::vector<Vec2> sensed_headings;
  std::vector<SensorFrame> frames;  // (their swarm pointers are the simulation's own)
  std::vector<std::array<IrHit, kNumIr>> ir_hits;
  std::vector<WheelCommand> commands;  // applied in the last step
  std::vector<uint64_t> payloads;      // Controller::broadcast() after the last control step
  std::vector<RobotStats> stats;
  StepHealth health;
  std::vector<std::vector<int>> touching;  // per robot, sorted ids in contact last step
  // one stream per robot and purpose, seeded from (seed, purpose, robot)
  std::vector<Rng> ir_rng, wheel_rng, rab_rng;
  std::vector<ControllerPtr> controllers;
  // localisation (empty under ground truth)
  std::vector<Odometry> odometry;
  std::vector<Rng> slip_rng;
  std::vector<PoseBelief> beliefs;
  std::vector<Pose2> believed;
  std::vector<Pose2> believed_sensed;
  std::vector<Vec2> believed_sensed_headings;
  double error_sum_m = 0.0;  // sum over steps of the mean position error
  int64_t error_steps = 0;
  int64_t corrections = 0, rejections = 0;
};

// FNV-1a over every array of the state but the controllers' memory and odometry's fractions
// of a step (which show in what they lead to): two states with one hash step alike.
uint64_t state_hash(const SimulationState& s);

// For a branch of a run from a snapshot: the noise streams (IR, wheels, R&B, odometry slip)
// seeded from `seed` as a simulation of that seed seeds them, so that from here on the noise is
// another draw (a robot's odometry calibration errors stay: they are its hardware).
void reseed_noise(SimulationState& s, uint64_t seed);
// ...and each robot's controller made anew by `controllers`, seeded as a simulation of `seed`
// seeds them (their memory starts empty; the robots are where the state has them).
void replace_controllers(SimulationState& s, const ControllerFactory& controllers, uint64_t seed);

class Simulation;
class BulletWorld;  // (engine/sim/src: Bullet stays private)
class RayCaster;
class ContactScene;
struct IrScene;

// What every simulation of one arena, robot body and IR range shares and only reads, as
// MuJoCo's mjModel beside its mjData (our SimulationState): the static boxes, the box indexes of
// the IR rays and of the contact pre-test, the line-of-sight boxes and Bullet's box shapes.
// Built once (an ExperimentModel builds one per arena), then shared by const pointer among any
// number of simulations on any threads; a simulation built without one builds its own.
class SimulationModel {
 public:
  // For simulations of `spec`'s arena, body radius and IR range (its other fields may differ
  // from one simulation to the next: robots, seed, noise, gains); the arena's problems if any.
  static Result<std::shared_ptr<const SimulationModel>> create(const SimulationSpec& spec);
  ~SimulationModel();
  SimulationModel(const SimulationModel&) = delete;
  SimulationModel& operator=(const SimulationModel&) = delete;

  // Whether a simulation of `spec` may use it: the same walls and obstacles, bit for bit, the
  // same body radius and IR range.
  bool fits(const SimulationSpec& spec) const;
  const std::vector<Box2>& statics() const { return statics_; }
  Aabb2 bounds() const { return bounds_; }

 private:
  friend class Simulation;
  SimulationModel() = default;
  // the model of a spec whose arena, body radius and IR range are valid
  static std::shared_ptr<const SimulationModel> build(const SimulationSpec& spec);
  ArenaSpec arena_;
  double body_radius_m_ = 0.0;
  double ir_range_m_ = 0.0;
  std::vector<Box2> statics_;
  Aabb2 bounds_{};
  std::shared_ptr<const ContactScene> contacts_;
  std::shared_ptr<const IrScene> ir_;
};

// Called after every step, in the order given.
class StepObserver {
 public:
  virtual ~StepObserver() = default;
  virtual void on_step(const Simulation& sim) = 0;
};

class Simulation {
 public:
  // Builds the world (placing robots unless start poses are given) and one controller per robot,
  // in `model` (which must fit the spec: a "model" problem otherwise) or, without one, in a
  // model of its own.
  static Result<std::unique_ptr<Simulation>> create(
      const SimulationSpec& spec, const ControllerFactory& controllers,
      std::shared_ptr<const SimulationModel> model = nullptr);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // One control step: sense -> control -> actuate -> physics -> observers.
  void step();
  // `steps` control steps.
  void run(int64_t steps);

  // One control step whose physics is another engine's (the Enki replay): sense; `inputs` may
  // replace what the frames hold (the other engine's IR); control and actuate as in step();
  // `physics` moves the robots by the applied commands and returns their poses after the step;
  // path lengths, the escape check and the observers as in step(). No contacts are counted.
  using FrameEdit = std::function<void(std::vector<SensorFrame>& frames)>;
  using ExternalPhysics = std::function<std::vector<Pose2>(const std::vector<WheelCommand>&)>;
  void step_with(const FrameEdit& inputs, const ExternalPhysics& physics);

  void add_observer(StepObserver* observer) { observers_.push_back(observer); }
  // How the control stage's robots are split: `split(n, body)` must call body(begin, end) over
  // ranges that cover robots 0..n-1 once each, in any order and on any threads, and return when
  // all are done. Controllers see only their own frames, so every split gives the same results
  // (tested). Empty (the default): one range, on the caller's thread.
  using ControlSplit = std::function<void(int n, const std::function<void(int, int)>& body)>;
  void set_control_split(ControlSplit split) { split_ = std::move(split); }
  // The shared map the frames' SwarmView shows (map inputs, planners); null for none.
  void set_shared_map(const SharedMapper* map) { view_.map = map; }
  const SharedMapper* shared_map() const { return view_.map; }

  const SimulationSpec& spec() const { return spec_; }
  int num_robots() const { return spec_.robots; }
  int64_t steps_done() const { return st_.step; }
  double time_s() const { return st_.step * spec_.physics.control_period_s; }
  const std::vector<Box2>& static_geometry() const { return model_->statics(); }
  const std::shared_ptr<const SimulationModel>& model() const { return model_; }

  // State after the last step (or the initial state before the first).
  const std::vector<Pose2>& poses() const { return st_.poses; }
  // The poses the last frames were sensed at (the poses before the last step moved).
  const std::vector<Pose2>& sensed_poses() const { return st_.sensed_poses; }
  // (cos yaw, sin yaw) of sensed_poses(), as the sensors used them
  const std::vector<Vec2>& sensed_headings() const { return st_.sensed_headings; }
  // The frames sensed at the start of the last step (what the controllers acted on).
  const std::vector<SensorFrame>& frames() const { return st_.frames; }
  const std::vector<std::array<IrHit, kNumIr>>& ir_hits() const { return st_.ir_hits; }
  // Wheel speeds applied in the last step (after noise and clipping).
  const std::vector<WheelCommand>& commands() const { return st_.commands; }
  const std::vector<RobotStats>& robot_stats() const { return st_.stats; }
  // robot i's controller (read-only: what a layer counted, e.g. the connectivity layer's
  // interventions)
  const Controller& controller(int i) const {
    SWARM_ASSERT(i >= 0 && i < static_cast<int>(st_.controllers.size()), "no such robot");
    return *st_.controllers[i];
  }
  const StepHealth& health() const { return st_.health; }

  // Localisation: the poses the robots believe in. Under ground truth these are poses(),
  // sensed_poses() and sensed_headings() themselves.
  Localisation localisation() const { return spec_.localisation.mode; }
  const std::vector<Pose2>& believed_poses() const { return localised_ ? st_.believed : st_.poses; }
  // the beliefs the last frames were sensed at (after that step's R&B corrections)
  const std::vector<Pose2>& believed_sensed_poses() const {
    return localised_ ? st_.believed_sensed : st_.sensed_poses;
  }
  const std::vector<Vec2>& believed_sensed_headings() const {
    return localised_ ? st_.believed_sensed_headings : st_.sensed_headings;
  }
  // each robot's belief with its covariance (odometry_rab; the others' covariances stay 0)
  const std::vector<PoseBelief>& beliefs() const { return st_.beliefs; }
  const std::vector<Odometry>& odometry() const { return st_.odometry; }
  // zeros under ground truth
  PoseError pose_error() const;
  int64_t rab_corrections() const { return st_.corrections; }  // messages the EKF took
  int64_t rab_rejections() const { return st_.rejections; }    // messages its gate refused

  // Senses without stepping (fills frames() and ir_hits() for the current poses).
  void sense();

  // The whole state after the last step, and a copy of it (controllers cloned).
  const SimulationState& state() const { return st_; }
  SimulationState snapshot() const { return st_; }
  // Resumes from a snapshot of a simulation of the same spec (the same robots and seed, any
  // step): stepping on gives, bit for bit, what the snapshotted simulation would have.
  void restore(const SimulationState& snapshot);

 private:
  Simulation(const SimulationSpec& spec);
  void actuate();
  // the tick order of step() and step_with(): null inputs and physics for step()
  void tick(const FrameEdit* inputs, const ExternalPhysics* physics);
  void move_with(const ExternalPhysics& physics);
  void move();
  double stall_jammed_robots();
  // localisation: this step's R&B corrections (before control), then the odometry of the
  // wheels' applied turns (after physics)
  void correct_beliefs();
  void dead_reckon();

  // the R&B grid and the physics' scratch (engine/sim/src/simulation_internals.h)
  struct Internals;

  SimulationSpec spec_;
  std::shared_ptr<const SimulationModel> model_;
  // (held directly, not in Internals: one load less per robot and step, 0.8% of a bench step)
  std::unique_ptr<BulletWorld> world_;
  std::unique_ptr<RayCaster> caster_;
  std::unique_ptr<Internals> in_;
  std::vector<StepObserver*> observers_;
  IrResponse no_hit_{};  // the reading of a ray that hits nothing
  bool table_ = false;   // a table of the robot's own (else Webots')
  bool localised_ = false;
  SwarmView view_;  // every frame points here
  ControlSplit split_;

  SimulationState st_;

  // scratch, reused every step
  std::vector<PoseBelief> broadcast_;  // the beliefs as sent this step
  std::vector<Vec2> positions_;
  std::vector<Vec2> start_positions_;
  std::vector<uint8_t> stalled_;
  std::vector<std::vector<int>> touching_now_;  // per robot, this step
};

}  // namespace swarm
